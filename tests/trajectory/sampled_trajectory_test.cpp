// Recorded trajectories: the clamped cubic spline through timed poses, against its analytic
// two-sample case, its interpolation property and finite differences of the sampled path.
#include "cdpr/trajectory/sampled_trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::trajectory {
namespace {

using cdpr::test::matrices_near;

std::vector<TimedPose> random_samples(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> step(0.3, 1.2), position(-1.0, 1.0), angle(-0.4, 0.4);
  std::vector<TimedPose> out;
  double t = 2.0;  // not 0: the times are shifted
  for (int i = 0; i < count; ++i) {
    TimedPose p;
    p.time = t;
    p.pose << position(rng), position(rng), 3.0 + position(rng), angle(rng), angle(rng), angle(rng);
    out.push_back(p);
    t += step(rng);
  }
  return out;
}

// Two samples: the clamped cubic with zero end slopes is p0 + (p1 − p0)·(3s² − 2s³), s = t/T.
TEST(SampledTrajectory, TwoSamplesGiveTheCubicBlend) {
  TimedPose a, b;
  a.time = 1.0;
  b.time = 3.0;
  a.pose << 0, 0, 1, 0, 0, 0;
  b.pose << 1, 2, 3, 0, 0, 0;
  const SampledTrajectory traj({a, b}, 0.5);
  EXPECT_DOUBLE_EQ(traj.duration(), 2.5);
  for (int i = 0; i <= 20; ++i) {
    const double t = 2.0 * i / 20.0, s = t / 2.0;
    const Vector3 delta = (b.pose - a.pose).head<3>();
    const TrajectorySample out = traj.sample(t);
    EXPECT_TRUE(matrices_near(out.pose.head<3>(),
                              a.pose.head<3>() + delta * (3 * s * s - 2 * s * s * s), 1e-12));
    EXPECT_TRUE(matrices_near(out.velocity.head<3>(), delta * (6 * s - 6 * s * s) / 2.0, 1e-12));
    EXPECT_TRUE(matrices_near(out.acceleration.head<3>(), delta * (6 - 12 * s) / 4.0, 1e-12));
  }
}

TEST(SampledTrajectory, PassesThroughEverySampleAndRestsAtBothEnds) {
  const std::vector<TimedPose> samples = random_samples(7, 9);
  const SampledTrajectory traj(samples, 1.0);
  const std::vector<double> knots = traj.knot_times();
  ASSERT_EQ(knots.size(), samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_NEAR(knots[i], samples[i].time - samples[0].time, 1e-12);
    const TrajectorySample s = traj.sample(knots[i]);
    EXPECT_TRUE(matrices_near(s.pose.head<3>(), samples[i].pose.head<3>(), 1e-12)) << i;
    EXPECT_TRUE(matrices_near(s.rotation, rotation_from_rpy(samples[i].pose.tail<3>()), 1e-12))
        << i;
  }
  EXPECT_LT(traj.sample(0.0).velocity.norm(), 1e-12);
  EXPECT_LT(traj.sample(traj.motion_duration()).velocity.norm(), 1e-12);
  const TrajectorySample held = traj.sample(traj.duration());
  EXPECT_EQ(held.velocity.norm(), 0.0);
  EXPECT_TRUE(matrices_near(held.pose.head<3>(), samples.back().pose.head<3>(), 1e-12));
}

TEST(SampledTrajectory, RatesAreTheDerivativesOfThePath) {
  const SampledTrajectory traj(random_samples(11, 8));
  const double h = 1e-5;
  for (int i = 1; i < 300; ++i) {
    const double t = traj.motion_duration() * (i + 0.37) / 301.0;
    const TrajectorySample s = traj.sample(t), p = traj.sample(t + h), m = traj.sample(t - h);
    const Vector3 v_fd = (p.pose.head<3>() - m.pose.head<3>()) / (2.0 * h);
    const Vector3 a_fd = (p.velocity.head<3>() - m.velocity.head<3>()) / (2.0 * h);
    const Vector3 w_fd = rotation_vector(p.rotation * m.rotation.transpose()) / (2.0 * h);
    const Vector3 dw_fd = (p.velocity.tail<3>() - m.velocity.tail<3>()) / (2.0 * h);
    EXPECT_TRUE(matrices_near(s.velocity.head<3>(), v_fd, 1e-7)) << "t " << t;
    EXPECT_TRUE(matrices_near(s.acceleration.head<3>(), a_fd, 1e-5)) << "t " << t;
    EXPECT_TRUE(matrices_near(s.velocity.tail<3>(), w_fd, 1e-7)) << "t " << t;
    EXPECT_TRUE(matrices_near(s.acceleration.tail<3>(), dw_fd, 1e-5)) << "t " << t;
  }
}

// Accelerations are continuous at the knots (C² spline): no jump in the controllers' feedforward.
TEST(SampledTrajectory, AccelerationIsContinuousAtTheKnots) {
  const SampledTrajectory traj(random_samples(3, 6));
  const std::vector<double> knots = traj.knot_times();
  for (std::size_t i = 1; i + 1 < knots.size(); ++i) {
    const Vector6 before = traj.sample(knots[i] - 1e-9).acceleration;
    const Vector6 after = traj.sample(knots[i] + 1e-9).acceleration;
    EXPECT_TRUE(matrices_near(before, after, 1e-6)) << "knot " << i;
  }
}

TEST(SampledTrajectory, UnwrapsYawAcrossPi) {
  TimedPose a, b, c;
  a.time = 0.0, b.time = 1.0, c.time = 2.0;
  a.pose << 0, 0, 1, 0, 0, 3.0;
  b.pose << 0, 0, 1, 0, 0, -3.1;  // 0.18 rad further, across ±π
  c.pose << 0, 0, 1, 0, 0, -2.9;
  const SampledTrajectory traj({a, b, c});
  EXPECT_LT(traj.peak_rates().angular_velocity, 1.0);  // not a 6 rad swing back
}

// The peaks agree with a dense sampling of the motion.
TEST(SampledTrajectory, PeakRatesMatchADenseSampling) {
  const SampledTrajectory traj(random_samples(5, 7));
  const PeakRates peak = traj.peak_rates(64);
  double v = 0, a = 0, w = 0;
  for (int i = 0; i <= 20000; ++i) {
    const TrajectorySample s = traj.sample(traj.motion_duration() * i / 20000.0);
    v = std::max(v, s.velocity.head<3>().norm());
    a = std::max(a, s.acceleration.head<3>().norm());
    w = std::max(w, s.velocity.tail<3>().norm());
  }
  EXPECT_NEAR(peak.linear_velocity, v, 1e-3 * v);
  EXPECT_NEAR(peak.linear_acceleration, a, 1e-3 * a);
  EXPECT_NEAR(peak.angular_velocity, w, 1e-3 * w);
}

TEST(SampledTrajectory, RejectsBadSamples) {
  std::vector<TimedPose> s = random_samples(1, 4);
  EXPECT_THROW(SampledTrajectory({s[0]}), ArgumentError);
  std::vector<TimedPose> unsorted = s;
  unsorted[2].time = unsorted[1].time;
  EXPECT_THROW(SampledTrajectory{unsorted}, ArgumentError);
  std::vector<TimedPose> nan = s;
  nan[3].pose[4] = std::nan("");
  EXPECT_THROW(SampledTrajectory{nan}, ArgumentError);
}

}  // namespace
}  // namespace cdpr::trajectory
