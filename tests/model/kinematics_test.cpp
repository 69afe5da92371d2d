// Cable kinematics against independent truths: central finite differences of the cable lengths
// (translation, world-frame rotation, Euler angles) and of the lengths along a motion.
#include "cdpr/model/kinematics.hpp"

#include <gtest/gtest.h>

#include "cdpr/core/error.hpp"
#include "random_robot.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::model {
namespace {

using test::matrices_near;

constexpr double kStep = 1e-6;   // m or rad: central differences, truncation error ~1e-12
constexpr double kFdTol = 1e-7;  // rounding error ~ eps·l/h ≈ 1e-9, with margin

VectorX lengths_at(const RobotModel& model, const PlatformPose& pose) {
  return cable_state(model, pose).lengths;
}

struct Case {
  RobotModel model;
  PlatformPose pose;
};

// Seeded random robots (6–12 cables) at random poses.
std::vector<Case> random_cases(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::vector<Case> cases;
  for (int k = 0; k < count; ++k) {
    RobotModel model(test::random_robot_description(rng, test::random_cable_count(rng)));
    cases.push_back({std::move(model), PlatformPose::from_vector(test::random_pose_vector(rng))});
  }
  return cases;
}

TEST(Kinematics, LengthsVectorsAndUnitVectorsAreConsistent) {
  for (const Case& c : random_cases(11, 20)) {
    const CableState s = cable_state(c.model, c.pose);
    for (int i = 0; i < c.model.num_cables(); ++i) {
      const Vector3 b_world =
          c.pose.position_world + c.pose.rotation * c.model.attachments_platform().col(i);
      const Vector3 a = c.model.anchors_world().col(i);
      EXPECT_NEAR(s.lengths[i], (a - b_world).norm(), 1e-12);
      EXPECT_NEAR(s.unit_vectors.col(i).norm(), 1.0, 1e-14);
      // u points from the attachment B_i to the drawing point A_i.
      EXPECT_TRUE(matrices_near(b_world + s.lengths[i] * s.unit_vectors.col(i), a, 1e-12));
      EXPECT_TRUE(matrices_near(s.attachments_world.col(i),
                                c.pose.rotation * c.model.attachments_platform().col(i), 1e-14));
    }
  }
}

TEST(Kinematics, TranslationColumnsAreMinusLengthGradient) {
  for (const Case& c : random_cases(21, 25)) {
    const CableState s = cable_state(c.model, c.pose);
    for (int j = 0; j < 3; ++j) {
      PlatformPose plus = c.pose, minus = c.pose;
      plus.position_world[j] += kStep;
      minus.position_world[j] -= kStep;
      const VectorX dl = (lengths_at(c.model, plus) - lengths_at(c.model, minus)) / (2 * kStep);
      EXPECT_TRUE(matrices_near(dl, (-s.wrench_matrix.row(j)).transpose(), kFdTol)) << "axis " << j;
    }
  }
}

TEST(Kinematics, RotationRowsAreMinusLengthGradientForWorldFrameRotation) {
  for (const Case& c : random_cases(31, 25)) {
    const CableState s = cable_state(c.model, c.pose);
    for (int j = 0; j < 3; ++j) {
      PlatformPose plus = c.pose, minus = c.pose;
      const Vector3 dphi = kStep * Vector3::Unit(j);
      plus.rotation = rotation_from_vector(dphi) * c.pose.rotation;  // R → exp(δφ)·R
      minus.rotation = rotation_from_vector(-dphi) * c.pose.rotation;
      const VectorX dl = (lengths_at(c.model, plus) - lengths_at(c.model, minus)) / (2 * kStep);
      EXPECT_TRUE(matrices_near(dl, (-s.wrench_matrix.row(3 + j)).transpose(), kFdTol))
          << "axis " << j;
    }
  }
}

TEST(Kinematics, EulerAngleGradientIsMinusWrotTransposeTimesT) {
  std::mt19937 rng(41);
  for (int k = 0; k < 25; ++k) {
    const RobotModel model(test::random_robot_description(rng, test::random_cable_count(rng)));
    const PoseVector x = test::random_pose_vector(rng);
    const CableState s = cable_state(model, PlatformPose::from_vector(x));
    const MatrixX expected =
        -s.wrench_matrix.bottomRows<3>().transpose() * angular_velocity_from_rpy_rates(x.tail<3>());
    for (int j = 0; j < 3; ++j) {
      PoseVector plus = x, minus = x;
      plus[3 + j] += kStep;
      minus[3 + j] -= kStep;
      const VectorX dl = (lengths_at(model, PlatformPose::from_vector(plus)) -
                          lengths_at(model, PlatformPose::from_vector(minus))) /
                         (2 * kStep);
      EXPECT_TRUE(matrices_near(dl, expected.col(j), kFdTol)) << "angle " << j;
    }
  }
}

TEST(Kinematics, LengthRatesMatchFiniteDifferencesAlongAMotion) {
  std::mt19937 rng(51);
  for (const Case& c : random_cases(52, 20)) {
    TwistVector twist;
    twist << test::uniform_vector(rng, -0.5, 0.5), test::uniform_vector(rng, -0.5, 0.5);
    const CableState s = cable_state(c.model, c.pose);
    VectorX rates;
    cable_length_rates(s, twist, rates);
    auto moved = [&](double t) {
      PlatformPose p = c.pose;
      p.position_world += t * twist.head<3>();
      p.rotation = rotation_from_vector(t * twist.tail<3>()) * c.pose.rotation;
      return p;
    };
    const VectorX dl =
        (lengths_at(c.model, moved(kStep)) - lengths_at(c.model, moved(-kStep))) / (2 * kStep);
    EXPECT_TRUE(matrices_near(rates, dl, kFdTol));
  }
}

TEST(Kinematics, WrenchIsSumOfCableForcesAndPowerBalances) {
  std::mt19937 rng(61);
  for (const Case& c : random_cases(62, 10)) {
    const CableState s = cable_state(c.model, c.pose);
    const VectorX tau = VectorX::Random(c.model.num_cables()).cwiseAbs() * 1000.0;
    Vector6 expected = Vector6::Zero();
    for (int i = 0; i < c.model.num_cables(); ++i) {
      // Cable i pulls B_i towards A_i with force τ_i; moment about the reference point.
      const Vector3 b =
          c.pose.position_world + c.pose.rotation * c.model.attachments_platform().col(i);
      const Vector3 force = tau[i] * (c.model.anchors_world().col(i) - b).normalized();
      expected.head<3>() += force;
      expected.tail<3>() += (b - c.pose.position_world).cross(force);
    }
    EXPECT_TRUE(matrices_near(Vector6(s.wrench_matrix * tau), expected, 1e-9, true));
    // Power of the cables on the platform equals −Σ τ_i·l̇_i (cables shorten to do work).
    TwistVector twist;
    twist << test::uniform_vector(rng, -1, 1), test::uniform_vector(rng, -1, 1);
    VectorX rates;
    cable_length_rates(s, twist, rates);
    EXPECT_NEAR((s.wrench_matrix * tau).dot(twist), -tau.dot(rates), 1e-8 * tau.sum());
  }
}

TEST(Kinematics, RefillInPlaceKeepsBuffersAndMatchesFreshState) {
  const std::vector<Case> cases = random_cases(71, 2);
  const RobotModel& model = cases[0].model;
  CableState state = make_cable_state(model);
  const double* w_data = state.wrench_matrix.data();
  const double* l_data = state.lengths.data();
  std::mt19937 rng(72);
  for (int k = 0; k < 5; ++k) {
    const PlatformPose pose = PlatformPose::from_vector(test::random_pose_vector(rng));
    compute_cable_state(model, pose, state);
    EXPECT_EQ(state.wrench_matrix.data(), w_data);
    EXPECT_EQ(state.lengths.data(), l_data);
    EXPECT_TRUE(matrices_near(state.wrench_matrix, cable_state(model, pose).wrench_matrix, 0.0));
  }
}

TEST(Kinematics, ZeroLengthCableAndWrongStateAreArgumentErrors) {
  std::mt19937 rng(81);
  const RobotModel model(test::random_robot_description(rng, 8));
  PlatformPose pose;  // put B_2 exactly on A_2
  pose.position_world = model.anchors_world().col(2) - model.attachments_platform().col(2);
  CableState state = make_cable_state(model);
  EXPECT_THROW(compute_cable_state(model, pose, state), ArgumentError);
  PlatformPose nan_pose;
  nan_pose.position_world.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(compute_cable_state(model, nan_pose, state), ArgumentError);

  const RobotModel other(test::random_robot_description(rng, 7));
  CableState wrong = make_cable_state(other);
  EXPECT_THROW(compute_cable_state(model, PlatformPose{}, wrong), ArgumentError);
}

}  // namespace
}  // namespace cdpr::model
