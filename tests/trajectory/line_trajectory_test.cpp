// The straight-line reference: endpoints, the line itself, the held or slerped orientation, and
// velocities/accelerations against finite differences of the sampled poses.
#include "cdpr/trajectory/line_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::trajectory {
namespace {

using cdpr::test::matrices_near;

LineTrajectoryConfig paper_config() {
  LineTrajectoryConfig c;
  c.start << 2.0, -1.0, 4.0, 0.0, 0.0, 0.0;
  c.goal << 2.0, 0.0, 4.5, 0.0, 0.0, 0.0;
  c.limits = {0.3, 0.3, 1.0};
  c.hold = 1.0;
  return c;
}

// ω_world from R(t ± h): log(R(t+h)·R(t−h)ᵀ) / 2h.
Vector3 angular_velocity_by_difference(const LineTrajectory& traj, double t, double h) {
  return rotation_vector(traj.sample(t + h).rotation * traj.sample(t - h).rotation.transpose()) /
         (2.0 * h);
}

// Translational and rotational rates are the derivatives of the sampled path.
void check_derivatives(const LineTrajectory& traj) {
  const double T = traj.motion_duration();
  const double h = 1e-5;
  for (int i = 1; i < 200; ++i) {
    const double t = T * i / 200.0;
    const TrajectorySample s = traj.sample(t), p = traj.sample(t + h), m = traj.sample(t - h);
    const Vector3 v_fd = (p.pose.head<3>() - m.pose.head<3>()) / (2.0 * h);
    const Vector3 a_fd = (p.velocity.head<3>() - m.velocity.head<3>()) / (2.0 * h);
    EXPECT_TRUE(matrices_near(s.velocity.head<3>(), v_fd, 1e-8)) << "t " << t;
    EXPECT_TRUE(matrices_near(s.acceleration.head<3>(), a_fd, 1e-5)) << "t " << t;
    EXPECT_TRUE(
        matrices_near(s.velocity.tail<3>(), angular_velocity_by_difference(traj, t, h), 1e-8))
        << "t " << t;
    const Vector3 alpha_fd = (p.velocity.tail<3>() - m.velocity.tail<3>()) / (2.0 * h);
    EXPECT_TRUE(matrices_near(s.acceleration.tail<3>(), alpha_fd, 1e-5)) << "t " << t;
    // The Euler view is the same orientation as the matrix.
    EXPECT_TRUE(matrices_near(rotation_from_rpy(s.pose.tail<3>()), s.rotation, 1e-12)) << "t " << t;
  }
}

TEST(LineTrajectory, PaperMoveEndpointsLineAndHeldOrientation) {
  const LineTrajectoryConfig c = paper_config();
  const LineTrajectory traj(c);
  const double length = std::sqrt(1.25);
  EXPECT_NEAR(traj.motion_duration(), 1.3 + length / 0.3, 1e-12);
  EXPECT_NEAR(traj.duration(), traj.motion_duration() + 1.0, 1e-12);

  const TrajectorySample first = traj.sample(0.0);
  EXPECT_TRUE(matrices_near(first.pose, c.start, 0.0));
  EXPECT_TRUE(matrices_near(first.velocity, Vector6::Zero(), 0.0));
  EXPECT_TRUE(matrices_near(first.acceleration, Vector6::Zero(), 0.0));
  for (double t : {traj.motion_duration(), traj.motion_duration() + 0.5, traj.duration(), 1e3}) {
    const TrajectorySample s = traj.sample(t);
    EXPECT_TRUE(matrices_near(s.pose, c.goal, 0.0)) << "t " << t;
    EXPECT_TRUE(matrices_near(s.velocity, Vector6::Zero(), 0.0));
    EXPECT_TRUE(matrices_near(s.acceleration, Vector6::Zero(), 0.0));
  }

  const Vector3 p0 = c.start.head<3>(), dir = (c.goal.head<3>() - p0) / length;
  double peak_speed = 0.0, peak_accel = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const double t = traj.motion_duration() * i / 1000.0;
    const TrajectorySample s = traj.sample(t);
    const Vector3 offset = s.pose.head<3>() - p0;
    // On the segment: no component off the line, progress in [0, L].
    EXPECT_LT((offset - offset.dot(dir) * dir).norm(), 1e-14);
    EXPECT_GE(offset.dot(dir), -1e-15);
    EXPECT_LE(offset.dot(dir), length + 1e-15);
    // Along the line; the profile's limits hold as vector norms.
    EXPECT_LT((s.velocity.head<3>() - s.velocity.head<3>().dot(dir) * dir).norm(), 1e-15);
    peak_speed = std::max(peak_speed, s.velocity.head<3>().norm());
    peak_accel = std::max(peak_accel, s.acceleration.head<3>().norm());
    // The orientation is held: identity, ω = α = 0.
    EXPECT_TRUE(matrices_near(s.rotation, Matrix3::Identity(), 0.0));
    EXPECT_TRUE(matrices_near(s.pose.tail<3>(), Vector3::Zero(), 0.0));
    EXPECT_TRUE(matrices_near(s.velocity.tail<3>(), Vector3::Zero(), 0.0));
    EXPECT_TRUE(matrices_near(s.acceleration.tail<3>(), Vector3::Zero(), 0.0));
  }
  EXPECT_NEAR(peak_speed, 0.3, 1e-9);
  EXPECT_NEAR(peak_accel, 0.3, 1e-3);  // sampled on a grid; reached on [0.3, 1.0] s anyway
  EXPECT_LE(peak_accel, 0.3 + 1e-12);
  check_derivatives(traj);
}

TEST(LineTrajectory, HeldNonIdentityOrientation) {
  LineTrajectoryConfig c = paper_config();
  c.start.tail<3>() << 0.2, -0.1, 0.3;
  c.goal.tail<3>() = c.start.tail<3>();
  const LineTrajectory traj(c);
  const Matrix3 R = rotation_from_rpy(c.start.tail<3>());
  for (int i = 0; i <= 50; ++i) {
    const TrajectorySample s = traj.sample(traj.duration() * i / 50.0);
    EXPECT_TRUE(matrices_near(s.rotation, R, 0.0));
    EXPECT_TRUE(matrices_near(s.pose.tail<3>(), c.start.tail<3>(), 1e-14));
    EXPECT_TRUE(matrices_near(s.velocity.tail<3>(), Vector3::Zero(), 0.0));
  }
}

TEST(LineTrajectory, SlerpFollowsTheGeodesicWithMatchingAngularVelocity) {
  LineTrajectoryConfig c = paper_config();
  c.start.tail<3>() << 0.1, -0.2, 0.3;
  c.goal.tail<3>() << 0.5, 0.3, -0.4;
  const LineTrajectory traj(c);
  const Matrix3 R0 = rotation_from_rpy(c.start.tail<3>()), R1 = rotation_from_rpy(c.goal.tail<3>());
  const Vector3 phi = rotation_vector(R1 * R0.transpose());  // world-frame rotation start → goal
  const double length = std::sqrt(1.25);
  EXPECT_TRUE(matrices_near(traj.sample(0.0).rotation, R0, 1e-15));
  EXPECT_TRUE(matrices_near(traj.sample(traj.motion_duration()).rotation, R1, 1e-15));
  EXPECT_TRUE(matrices_near(traj.sample(traj.motion_duration() - 1e-9).rotation, R1, 1e-9));
  for (int i = 1; i < 100; ++i) {
    const double t = traj.motion_duration() * i / 100.0;
    const TrajectorySample s = traj.sample(t);
    // The same normalised progress as the position: R(t)·R0ᵀ = exp(σ·φ), σ = path fraction.
    const double sigma = (s.pose.head<3>() - c.start.head<3>()).norm() / length;
    EXPECT_TRUE(matrices_near(rotation_vector(s.rotation * R0.transpose()), sigma * phi, 1e-12));
    // ω is parallel to the fixed axis, and its magnitude is σ̇·|φ|.
    EXPECT_NEAR(s.velocity.tail<3>().norm(), s.velocity.head<3>().norm() / length * phi.norm(),
                1e-12);
  }
  check_derivatives(traj);
}

TEST(LineTrajectory, PureRotationRunsTheProfileOnTheAngle) {
  LineTrajectoryConfig c;
  c.start << 1.0, 2.0, 3.0, 0.0, 0.0, 0.0;
  c.goal << 1.0, 2.0, 3.0, 0.3, -0.2, 0.8;
  c.limits = {0.3, 0.3, 1.0};
  c.rotation_limits = {0.2, 0.5, 2.0};
  const double angle = rotation_angle(rotation_from_rpy(c.goal.tail<3>()));
  {
    const LineTrajectory traj(c);
    EXPECT_NEAR(traj.motion_duration(), JerkLimitedProfile(angle, c.rotation_limits).duration(),
                1e-12);
    double peak_rate = 0.0;
    for (int i = 0; i <= 500; ++i) {
      const TrajectorySample s = traj.sample(traj.motion_duration() * i / 500.0);
      EXPECT_TRUE(matrices_near(s.pose.head<3>(), c.start.head<3>(), 0.0));
      EXPECT_TRUE(matrices_near(s.velocity.head<3>(), Vector3::Zero(), 0.0));
      peak_rate = std::max(peak_rate, s.velocity.tail<3>().norm());
    }
    EXPECT_NEAR(peak_rate, 0.2, 1e-9);
    EXPECT_TRUE(matrices_near(traj.sample(traj.duration()).rotation,
                              rotation_from_rpy(c.goal.tail<3>()), 1e-15));
    check_derivatives(traj);
  }
  c.rotation_limits = {0.0, 0.0, 0.0};  // default: the linear limits' numbers
  const LineTrajectory traj(c);
  EXPECT_NEAR(traj.motion_duration(), JerkLimitedProfile(angle, c.limits).duration(), 1e-12);
}

TEST(LineTrajectory, StartEqualsGoalIsAHold) {
  LineTrajectoryConfig c = paper_config();
  c.goal = c.start;
  c.hold = 2.5;
  const LineTrajectory traj(c);
  EXPECT_EQ(traj.motion_duration(), 0.0);
  EXPECT_EQ(traj.duration(), 2.5);
  const TrajectorySample s = traj.sample(1.0);
  EXPECT_TRUE(matrices_near(s.pose, c.start, 0.0));
  EXPECT_TRUE(matrices_near(s.velocity, Vector6::Zero(), 0.0));
}

TEST(LineTrajectory, RejectsBadConfig) {
  LineTrajectoryConfig c = paper_config();
  c.limits.max_jerk = 0.0;
  EXPECT_THROW(LineTrajectory{c}, ArgumentError);
  c = paper_config();
  c.limits.max_velocity = -0.3;
  EXPECT_THROW(LineTrajectory{c}, ArgumentError);
  c = paper_config();
  c.hold = -1.0;
  EXPECT_THROW(LineTrajectory{c}, ArgumentError);
  c = paper_config();
  c.rotation_limits = {0.1, 0.0, 1.0};  // partly set
  EXPECT_THROW(LineTrajectory{c}, ArgumentError);
  c = paper_config();
  c.goal[0] = std::nan("");
  EXPECT_THROW(LineTrajectory{c}, ArgumentError);
}

}  // namespace
}  // namespace cdpr::trajectory
