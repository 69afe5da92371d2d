// Waypoints: rest-to-rest legs, each the time-optimal line under the bounds, at rest at every
// waypoint; two waypoints are exactly the LineTrajectory.
#include "cdpr/trajectory/waypoint_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::trajectory {
namespace {

using cdpr::test::matrices_near;

PoseVector pose(double x, double y, double z, double roll, double pitch, double yaw) {
  PoseVector p;
  p << x, y, z, roll, pitch, yaw;
  return p;
}

WaypointTrajectoryConfig three_legs() {
  WaypointTrajectoryConfig c;
  c.waypoints = {pose(2.0, -1.0, 4.0, 0, 0, 0), pose(2.0, 0.0, 4.5, 0.1, 0, 0),
                 pose(2.0, 0.0, 4.5, 0.1, 0.2, -0.1), pose(1.0, 0.5, 4.0, 0, 0, 0)};
  c.limits = {0.3, 0.3, 1.0};
  c.rotation_limits = {0.2, 0.4, 1.5};
  c.hold = 0.5;
  return c;
}

void expect_same_sample(const TrajectorySample& a, const TrajectorySample& b, double t) {
  // Bit for bit: operator== on Eigen compares every coefficient exactly.
  EXPECT_TRUE(a.pose == b.pose) << "t " << t;
  EXPECT_TRUE(a.rotation == b.rotation) << "t " << t;
  EXPECT_TRUE(a.velocity == b.velocity) << "t " << t;
  EXPECT_TRUE(a.acceleration == b.acceleration) << "t " << t;
}

TEST(WaypointTrajectory, TwoWaypointsAreExactlyTheLine) {
  LineTrajectoryConfig line;
  line.start = pose(2.0, -1.0, 4.0, 0, 0, 0);
  line.goal = pose(2.0, 0.0, 4.5, 0.05, -0.1, 0.2);
  line.limits = {0.3, 0.3, 1.0};
  line.hold = 1.0;
  WaypointTrajectoryConfig c;
  c.waypoints = {line.start, line.goal};
  c.limits = line.limits;
  c.hold = line.hold;
  const LineTrajectory expected(line);
  const WaypointTrajectory traj(c);
  EXPECT_EQ(traj.duration(), expected.duration());
  for (int i = -10; i <= 1200; ++i) {
    const double t = expected.duration() * i / 1000.0;
    expect_same_sample(traj.sample(t), expected.sample(t), t);
  }
}

TEST(WaypointTrajectory, EachLegIsTheTimeOptimalLineAndEndsAtRestOnItsWaypoint) {
  const WaypointTrajectoryConfig c = three_legs();
  const WaypointTrajectory traj(c);
  ASSERT_EQ(traj.num_legs(), 3);
  const std::vector<double> arrivals = traj.knot_times();
  ASSERT_EQ(arrivals.size(), 4U);
  double expected_arrival = 0.0;
  for (int k = 0; k < 3; ++k) {
    LineTrajectoryConfig leg;
    leg.start = c.waypoints[static_cast<std::size_t>(k)];
    leg.goal = c.waypoints[static_cast<std::size_t>(k) + 1];
    leg.limits = c.limits;
    leg.rotation_limits = c.rotation_limits;
    expected_arrival += LineTrajectory(leg).motion_duration();
    EXPECT_NEAR(arrivals[static_cast<std::size_t>(k) + 1], expected_arrival, 1e-12);
  }
  EXPECT_NEAR(traj.duration(), expected_arrival + c.hold, 1e-12);
  for (std::size_t k = 0; k < c.waypoints.size(); ++k) {
    const TrajectorySample s = traj.sample(arrivals[k]);
    EXPECT_TRUE(matrices_near(s.pose.head<3>(), c.waypoints[k].head<3>(), 1e-12)) << k;
    EXPECT_TRUE(matrices_near(s.rotation, rotation_from_rpy(c.waypoints[k].tail<3>()), 1e-12)) << k;
    EXPECT_EQ(s.velocity.norm(), 0.0) << k;
    EXPECT_EQ(s.acceleration.norm(), 0.0) << k;
    // Just before and after the arrival the platform is (nearly) at rest: continuity.
    EXPECT_LT(traj.sample(arrivals[k] - 1e-6).velocity.norm(), 1e-6) << k;
    EXPECT_LT(traj.sample(arrivals[k] + 1e-6).velocity.norm(), 1e-6) << k;
  }
  expect_same_sample(traj.sample(traj.duration() + 3.0), traj.sample(arrivals.back()), 99.0);
}

TEST(WaypointTrajectory, RatesAreTheDerivativesOfThePathAcrossLegs) {
  const WaypointTrajectory traj(three_legs());
  const double h = 1e-5;
  for (int i = 1; i < 400; ++i) {
    const double t = traj.duration() * i / 400.0;
    const TrajectorySample s = traj.sample(t), p = traj.sample(t + h), m = traj.sample(t - h);
    const Vector3 v_fd = (p.pose.head<3>() - m.pose.head<3>()) / (2.0 * h);
    EXPECT_TRUE(matrices_near(s.velocity.head<3>(), v_fd, 1e-7)) << "t " << t;
    const Vector3 w_fd = rotation_vector(p.rotation * m.rotation.transpose()) / (2.0 * h);
    EXPECT_TRUE(matrices_near(s.velocity.tail<3>(), w_fd, 1e-7)) << "t " << t;
  }
}

TEST(WaypointTrajectory, RejectsTooFewWaypointsAndBadLegs) {
  WaypointTrajectoryConfig c = three_legs();
  c.waypoints.resize(1);
  EXPECT_THROW(WaypointTrajectory{c}, ArgumentError);
  c = three_legs();
  c.waypoints[2][1] = std::nan("");
  EXPECT_THROW(WaypointTrajectory{c}, ArgumentError);
}

}  // namespace
}  // namespace cdpr::trajectory
