// Platform dynamics against independent truths: Newton–Euler about the CoM (inverse and forward),
// the potential energy gradient, kinetic energy conservation and the Ṁ − 2C skew property.
#include "cdpr/model/dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "random_robot.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::model {
namespace {

using test::matrices_near;

struct Sample {
  RobotModel model;
  PlatformPose pose;
  TwistVector twist;
};

std::vector<Sample> random_samples(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::vector<Sample> samples;
  for (int k = 0; k < count; ++k) {
    RobotModel model(test::random_robot_description(rng, test::random_cable_count(rng)));
    PlatformPose pose;
    pose.position_world = test::uniform_vector(rng, -2.0, 2.0);
    pose.rotation = test::random_rotation(rng);
    TwistVector twist;
    twist << test::uniform_vector(rng, -1.0, 1.0), test::uniform_vector(rng, -2.0, 2.0);
    samples.push_back({std::move(model), pose, twist});
  }
  return samples;
}

// Newton–Euler written about the CoM, then moved to the reference point (no shared code).
Vector6 newton_euler_wrench(const RobotModel& model, const PlatformPose& pose,
                            const TwistVector& twist, const Vector6& accel) {
  const double m = model.mass();
  const Vector3 c = pose.rotation * model.com_platform();
  const Matrix3 I_w = pose.rotation * model.inertia_com_platform() * pose.rotation.transpose();
  const Vector3 w = twist.tail<3>(), w_dot = accel.tail<3>();
  const Vector3 a_com = accel.head<3>() + w_dot.cross(c) + w.cross(w.cross(c));
  const Vector3 F = m * a_com;
  const Vector3 tau_P = I_w * w_dot + w.cross(I_w * w) + c.cross(F);
  Vector6 wrench;
  wrench << F, tau_P;
  return wrench;
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  for (const Sample& s : random_samples(101, 40)) {
    DynamicsTerms terms;
    compute_mass_and_gravity(s.model, s.pose, terms);
    EXPECT_TRUE(matrices_near(terms.mass_matrix, terms.mass_matrix.transpose(), 1e-12, true));
    const Eigen::SelfAdjointEigenSolver<Matrix6> eig(terms.mass_matrix);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // Kinetic energy equals ½ m |v_com|² + ½ ωᵀ I_w ω, computed about the CoM.
    const Vector3 c = s.pose.rotation * s.model.com_platform();
    const Vector3 w = s.twist.tail<3>();
    const Matrix3 I_w =
        s.pose.rotation * s.model.inertia_com_platform() * s.pose.rotation.transpose();
    const double energy_com =
        0.5 * s.model.mass() * (s.twist.head<3>() + w.cross(c)).squaredNorm() +
        0.5 * w.dot(I_w * w);
    EXPECT_NEAR(0.5 * s.twist.dot(terms.mass_matrix * s.twist), energy_com, 1e-10 * energy_com);
  }
}

TEST(Dynamics, InverseDynamicsMatchesNewtonEulerAboutTheCom) {
  std::mt19937 rng(111);
  for (const Sample& s : random_samples(112, 40)) {
    Vector6 accel;
    accel << test::uniform_vector(rng, -3, 3), test::uniform_vector(rng, -3, 3);
    DynamicsTerms terms;
    compute_dynamics(s.model, s.pose, s.twist, terms);
    const Vector6 expected = newton_euler_wrench(s.model, s.pose, s.twist, accel);
    const Vector6 model_wrench = terms.mass_matrix * accel + terms.coriolis_wrench;
    EXPECT_TRUE(matrices_near(model_wrench, expected, 1e-10 * expected.norm()));
    // The velocity terms alone: Newton–Euler with zero acceleration.
    const Vector6 velocity_terms = newton_euler_wrench(s.model, s.pose, s.twist, Vector6::Zero());
    EXPECT_TRUE(matrices_near(terms.coriolis_wrench, velocity_terms,
                              1e-10 * (1.0 + velocity_terms.norm())));
    EXPECT_TRUE(matrices_near(Vector6(terms.coriolis_matrix * s.twist), terms.coriolis_wrench,
                              1e-10 * (1.0 + velocity_terms.norm())));
  }
}

TEST(Dynamics, CoriolisWrenchIsIndependentOfTranslationalVelocity) {
  for (const Sample& s : random_samples(121, 10)) {
    DynamicsTerms a, b;
    TwistVector other = s.twist;
    other.head<3>() = Vector3(5.0, -3.0, 2.0);
    compute_dynamics(s.model, s.pose, s.twist, a);
    compute_dynamics(s.model, s.pose, other, b);
    EXPECT_TRUE(matrices_near(a.coriolis_wrench, b.coriolis_wrench, 1e-12, true));
  }
}

TEST(Dynamics, ForwardDynamicsMatchesNewtonEulerSolvedAboutTheCom) {
  std::mt19937 rng(131);
  for (const Sample& s : random_samples(132, 40)) {
    Vector6 f;
    f << test::uniform_vector(rng, -5000, 5000), test::uniform_vector(rng, -2000, 2000);
    DynamicsTerms terms;
    compute_dynamics(s.model, s.pose, s.twist, terms);
    const Vector6 accel = forward_dynamics(terms, f);

    // Independent: total force and moment about the CoM, Euler's equation, then back to P.
    const double m = s.model.mass();
    const Vector3 c = s.pose.rotation * s.model.com_platform();
    const Matrix3 I_w =
        s.pose.rotation * s.model.inertia_com_platform() * s.pose.rotation.transpose();
    const Vector3 w = s.twist.tail<3>();
    const Vector3 force = f.head<3>() + Vector3(0, 0, -m * s.model.gravity());
    const Vector3 moment_com = f.tail<3>() - c.cross(f.head<3>());  // gravity acts at the CoM
    const Vector3 w_dot = I_w.ldlt().solve(moment_com - w.cross(I_w * w));
    const Vector3 p_ddot = force / m - w_dot.cross(c) - w.cross(w.cross(c));
    Vector6 expected;
    expected << p_ddot, w_dot;
    EXPECT_TRUE(matrices_near(accel, expected, 1e-9 * (1.0 + expected.norm())));
  }
}

TEST(Dynamics, GravityWrenchIsMinusPotentialGradient) {
  constexpr double h = 1e-6;
  for (const Sample& s : random_samples(141, 30)) {
    DynamicsTerms terms;
    compute_mass_and_gravity(s.model, s.pose, terms);
    const double m = s.model.mass(), g = s.model.gravity();
    // U = m·g·z_com.
    auto potential = [&](const PlatformPose& p) {
      return m * g * (p.position_world + p.rotation * s.model.com_platform()).z();
    };
    Vector6 minus_gradient;
    for (int j = 0; j < 3; ++j) {
      PlatformPose a = s.pose, b = s.pose;
      a.position_world[j] += h;
      b.position_world[j] -= h;
      minus_gradient[j] = -(potential(a) - potential(b)) / (2 * h);
      a = s.pose;
      b = s.pose;
      a.rotation = rotation_from_vector(h * Vector3::Unit(j)) * s.pose.rotation;
      b.rotation = rotation_from_vector(-h * Vector3::Unit(j)) * s.pose.rotation;
      minus_gradient[3 + j] = -(potential(a) - potential(b)) / (2 * h);
    }
    EXPECT_TRUE(matrices_near(terms.gravity_wrench, minus_gradient, 1e-6 * m * g));
    // The paper's form m·g·[0 0 −1 −c_y c_x 0] with c in the world frame.
    const Vector3 c = s.pose.rotation * s.model.com_platform();
    Vector6 paper;
    paper << 0, 0, -1, -c.y(), c.x(), 0;
    EXPECT_TRUE(matrices_near(terms.gravity_wrench, Vector6(m * g * paper), 1e-12 * m * g));
  }
}

// Ṁ along the motion R(t) = exp(tω)·R, by central differences.
Matrix6 mass_matrix_rate(const Sample& s, double h = 1e-6) {
  DynamicsTerms plus, minus;
  PlatformPose a = s.pose, b = s.pose;
  a.rotation = rotation_from_vector(h * s.twist.tail<3>()) * s.pose.rotation;
  b.rotation = rotation_from_vector(-h * s.twist.tail<3>()) * s.pose.rotation;
  compute_mass_and_gravity(s.model, a, plus);
  compute_mass_and_gravity(s.model, b, minus);
  return (plus.mass_matrix - minus.mass_matrix) / (2 * h);
}

TEST(Dynamics, FreeBodyKineticEnergyIsConserved) {
  for (Sample s : random_samples(151, 40)) {
    RobotDescription d = s.model.description();
    d.gravity = 0.0;
    const RobotModel weightless(d);
    const Sample free{weightless, s.pose, s.twist};
    DynamicsTerms terms;
    compute_dynamics(weightless, s.pose, s.twist, terms);
    const Vector6 accel = forward_dynamics(terms, Vector6::Zero());
    const Matrix6 M_dot = mass_matrix_rate(free);
    // d/dt(½ẋᵀMẋ) = ẋᵀMẍ + ½ẋᵀṀẋ = 0 for a free body.
    const double power =
        s.twist.dot(terms.mass_matrix * accel) + 0.5 * s.twist.dot(M_dot * s.twist);
    const double scale = s.twist.dot(terms.mass_matrix * s.twist);  // ~ 2·energy per second
    EXPECT_NEAR(power, 0.0, 1e-7 * scale);
  }
}

TEST(Dynamics, MdotMinusTwoCIsSkewSymmetric) {
  for (const Sample& s : random_samples(161, 40)) {
    DynamicsTerms terms;
    compute_dynamics(s.model, s.pose, s.twist, terms);
    const Matrix6 N = mass_matrix_rate(s) - 2.0 * terms.coriolis_matrix;
    EXPECT_TRUE(matrices_near(N, Matrix6(-N.transpose()), 1e-6 * terms.mass_matrix.norm()));
  }
}

TEST(Dynamics, TermsAreIndependentOfPosition) {
  for (const Sample& s : random_samples(171, 5)) {
    DynamicsTerms a, b;
    PlatformPose moved = s.pose;
    moved.position_world += Vector3(3.0, -4.0, 7.0);
    compute_dynamics(s.model, s.pose, s.twist, a);
    compute_dynamics(s.model, moved, s.twist, b);
    EXPECT_TRUE(matrices_near(a.mass_matrix, b.mass_matrix, 0.0));
    EXPECT_TRUE(matrices_near(a.gravity_wrench, b.gravity_wrench, 0.0));
    EXPECT_TRUE(matrices_near(a.coriolis_matrix, b.coriolis_matrix, 0.0));
  }
}

}  // namespace
}  // namespace cdpr::model
