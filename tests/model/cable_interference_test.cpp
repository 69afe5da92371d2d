// Segment–segment distance against analytic cases (parallel, crossing, skew, degenerate) and a
// brute-force sampling of both segments; the cable clearance of a robot against the same.
#include "cdpr/model/cable_interference.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "random_robot.hpp"

namespace cdpr::model {
namespace {

double sampled_distance(const Vector3& p0, const Vector3& p1, const Vector3& q0, const Vector3& q1,
                        int n) {
  double best = INFINITY;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const Vector3 p = p0 + (p1 - p0) * (static_cast<double>(i) / n);
      const Vector3 q = q0 + (q1 - q0) * (static_cast<double>(j) / n);
      best = std::min(best, (p - q).norm());
    }
  return best;
}

TEST(SegmentDistance, AnalyticCases) {
  // Skew, closest points inside: the x axis and a line along y at height 2.
  EXPECT_NEAR(segment_distance({-1, 0, 0}, {1, 0, 0}, {0.3, -1, 2}, {0.3, 1, 2}).distance, 2.0,
              1e-15);
  // Crossing: they intersect.
  EXPECT_NEAR(segment_distance({-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}).distance, 0.0, 1e-15);
  // The lines cross but the segments do not: closest is an end point, distance to the corner.
  EXPECT_NEAR(segment_distance({1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 2, 0}).distance, std::sqrt(2.0),
              1e-15);
  // Parallel, overlapping: the lines' distance.
  EXPECT_NEAR(segment_distance({0, 0, 0}, {2, 0, 0}, {1, 0.5, 0}, {3, 0.5, 0}).distance, 0.5,
              1e-15);
  // Parallel (antiparallel), not overlapping: end to end.
  EXPECT_NEAR(segment_distance({0, 0, 0}, {1, 0, 0}, {4, 0, 3}, {2, 0, 3}).distance,
              std::hypot(1.0, 3.0), 1e-15);
  // Collinear overlapping: 0.
  EXPECT_NEAR(segment_distance({0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {3, 0, 0}).distance, 0.0, 1e-15);
  // A degenerate segment (a point) against a segment.
  EXPECT_NEAR(segment_distance({0.5, 1, 0}, {0.5, 1, 0}, {0, 0, 0}, {1, 0, 0}).distance, 1.0,
              1e-15);
  EXPECT_NEAR(segment_distance({0, 0, 0}, {0, 0, 0}, {3, 4, 0}, {3, 4, 0}).distance, 5.0, 1e-15);
}

TEST(SegmentDistance, MatchesBruteForceSamplingOnRandomSegments) {
  std::mt19937 rng(7);
  const int n = 400;
  for (int k = 0; k < 200; ++k) {
    const Vector3 p0 = test::uniform_vector(rng, -1, 1), p1 = test::uniform_vector(rng, -1, 1);
    Vector3 q0 = test::uniform_vector(rng, -1, 1), q1 = test::uniform_vector(rng, -1, 1);
    if (k % 4 == 0) {  // nearly parallel pairs too
      q0 = p0 + Vector3(0.1, 0.2, -0.1);
      q1 = p1 + Vector3(0.1, 0.2, -0.1) + 1e-9 * test::uniform_vector(rng, -1, 1);
    }
    const SegmentDistance exact = segment_distance(p0, p1, q0, q1);
    const double sampled = sampled_distance(p0, p1, q0, q1, n);
    // Exact is a lower bound of any sample, and the grid's spacing bounds the gap.
    EXPECT_LE(exact.distance, sampled + 1e-12);
    const double spacing = ((p1 - p0).norm() + (q1 - q0).norm()) / n;
    EXPECT_GE(exact.distance, sampled - spacing);
    // The reported closest points are at that distance.
    const Vector3 p = p0 + exact.s * (p1 - p0), q = q0 + exact.t * (q1 - q0);
    EXPECT_NEAR((p - q).norm(), exact.distance, 1e-12);
  }
}

TEST(CableClearance, IsTheLeastPairDistanceAndSkipsSharedPoints) {
  std::mt19937 rng(9);
  RobotDescription d = test::random_robot_description(rng, 8);
  d.cables[5].anchor_world = d.cables[4].anchor_world;  // one drawing point for two cables
  const RobotModel model(d);
  const PlatformPose pose = PlatformPose::from_vector(test::random_pose_vector(rng));
  const CableState s = cable_state(model, pose);
  const CableClearance c = min_cable_clearance(s, pose);
  double best = INFINITY;
  for (int i = 0; i < 8; ++i)
    for (int j = i + 1; j < 8; ++j) {
      if (i == 4 && j == 5) continue;
      const Vector3 bi = pose.position_world + pose.rotation * d.cables[i].attachment_platform;
      const Vector3 bj = pose.position_world + pose.rotation * d.cables[j].attachment_platform;
      best = std::min(
          best, sampled_distance(bi, d.cables[i].anchor_world, bj, d.cables[j].anchor_world, 300));
    }
  EXPECT_LE(c.distance, best + 1e-12);
  EXPECT_GE(c.distance, best - 0.05);
  EXPECT_TRUE(cables_share_end(s, pose, 4, 5));
  EXPECT_FALSE(c.first == 4 && c.second == 5);
}

}  // namespace
}  // namespace cdpr::model
