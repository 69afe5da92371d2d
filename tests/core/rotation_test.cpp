#include "cdpr/core/rotation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <random>

#include "cdpr/core/error.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr {
namespace {

using test::matrices_near;

Vector3 random_rpy(std::mt19937& rng, double max_pitch = 1.5) {
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> pitch(-max_pitch, max_pitch);
  return {angle(rng), pitch(rng), angle(rng)};
}

TEST(Rotation, RpyMatchesElementaryRotationsInContractOrder) {
  std::mt19937 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Vector3 rpy = random_rpy(rng);
    const Matrix3 expected = (Eigen::AngleAxisd(rpy[2], Vector3::UnitZ()) *
                              Eigen::AngleAxisd(rpy[1], Vector3::UnitY()) *
                              Eigen::AngleAxisd(rpy[0], Vector3::UnitX()))
                                 .toRotationMatrix();
    EXPECT_TRUE(matrices_near(rotation_from_rpy(rpy), expected, 1e-14));
  }
}

TEST(Rotation, RpyRoundTrip) {
  std::mt19937 rng(2);
  for (int i = 0; i < 200; ++i) {
    const Vector3 rpy = random_rpy(rng);
    EXPECT_TRUE(matrices_near(rpy_from_rotation(rotation_from_rpy(rpy)), rpy, 1e-12));
  }
}

TEST(Rotation, AngularVelocityMapMatchesFiniteDifferenceOfR) {
  // ω̂ = Ṙ Rᵀ, with Ṙ by central differences along a random Euler-rate direction.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Vector3 rpy = random_rpy(rng);
    const Vector3 rate(n(rng), n(rng), n(rng));
    const double h = 1e-6;
    const Matrix3 Rdot =
        (rotation_from_rpy(rpy + h * rate) - rotation_from_rpy(rpy - h * rate)) / (2 * h);
    const Matrix3 omega_hat = Rdot * rotation_from_rpy(rpy).transpose();
    const Vector3 omega(omega_hat(2, 1), omega_hat(0, 2), omega_hat(1, 0));
    EXPECT_TRUE(matrices_near(angular_velocity_from_rpy_rates(rpy) * rate, omega, 1e-8));
  }
}

TEST(Rotation, InverseRateMapInvertsAndReportsSingularity) {
  std::mt19937 rng(4);
  for (int i = 0; i < 50; ++i) {
    const Vector3 rpy = random_rpy(rng, 1.4);
    const RpyRateMap inv = rpy_rates_from_angular_velocity(rpy);
    ASSERT_FALSE(inv.singular);
    EXPECT_TRUE(matrices_near(inv.matrix * angular_velocity_from_rpy_rates(rpy),
                              Matrix3::Identity(), 1e-10));
  }
  const RpyRateMap s = rpy_rates_from_angular_velocity({0.3, std::numbers::pi / 2, -0.2});
  EXPECT_TRUE(s.singular);
  EXPECT_NEAR(s.cos_pitch, 0.0, 1e-12);
  EXPECT_NEAR(angular_velocity_from_rpy_rates({0.3, 1.0, -0.2}).determinant(), std::cos(1.0), 1e-12);
}

TEST(Rotation, ExpLogRoundTripIncludingNearPi) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    Vector3 axis(n(rng), n(rng), n(rng));
    axis.normalize();
    const double angle = (i == 0) ? 0.0 : (i == 1 ? std::numbers::pi - 1e-9 : 3.1 * (i % 97) / 97.0);
    const Vector3 phi = axis * angle;
    const Matrix3 R = rotation_from_vector(phi);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_NEAR(rotation_angle(R), angle, 1e-9);
    EXPECT_TRUE(matrices_near(rotation_from_vector(rotation_vector(R)), R, 1e-9));
  }
}

TEST(Rotation, OrthonormalizeProjectsBackOntoSO3) {
  const Matrix3 R = rotation_from_rpy({0.1, -0.4, 2.0});
  Matrix3 drifted = R;
  drifted(0, 1) += 1e-4;
  const Matrix3 Q = orthonormalize(drifted);
  EXPECT_TRUE(matrices_near(Q * Q.transpose(), Matrix3::Identity(), 1e-14));
  EXPECT_NEAR(Q.determinant(), 1.0, 1e-14);
  EXPECT_LT((Q - R).norm(), 1e-4);
}

TEST(Rotation, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-15);
}

TEST(Error, InputErrorIsOneLineAndNamesEverything) {
  const InputError e = InputError("mass", "-1", "a number > 0").under("platform").in_file("r.yaml", 7);
  EXPECT_EQ(std::string(e.what()), "r.yaml:7: platform.mass: got -1; expected a number > 0");
  const InputError idx = InputError("anchor", "x", "3 numbers").under("[3]").under("cables");
  EXPECT_EQ(idx.field(), "cables[3].anchor");
  EXPECT_EQ(std::string(InputError("f", "a\nb", "c").what()).find('\n'), std::string::npos);
  EXPECT_EQ(format_number(0.1), "0.1");
}

}  // namespace
}  // namespace cdpr
