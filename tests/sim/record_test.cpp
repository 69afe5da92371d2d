// Metrics of hand-made time series against values computed by hand (the arithmetic is in the
// comments), and the time statistics' definitions.
#include "cdpr/sim/record.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cdpr/core/error.hpp"

namespace cdpr::sim {
namespace {

// Three samples, two cables, T = 0.5 s.
Record hand_made_record() {
  Record r;
  r.num_cables = 2;
  r.resize(3);
  r.time = {0.0, 0.5, 1.0};
  r.error_translation = {0.0, 3.0, 4.0};
  r.error_rotation = {0.1, 0.0, 0.2};
  r.tensions[0] = Eigen::Vector2d(100.0, 200.0);
  r.tensions[1] = Eigen::Vector2d(150.0, 180.0);
  r.tensions[2] = Eigen::Vector2d(120.0, 260.0);
  r.length_rates[0] = Eigen::Vector2d(0.0, 0.0);
  r.length_rates[1] = Eigen::Vector2d(0.1, -0.2);
  r.length_rates[2] = Eigen::Vector2d(-0.5, 0.1);
  r.control_time_us = {5.0, 1.0, 3.0};
  return r;
}

TEST(Metrics, HandMadeSeries) {
  const Metrics m = compute_metrics(hand_made_record(), 0.5);
  EXPECT_DOUBLE_EQ(m.max_translation_error, 4.0);
  EXPECT_DOUBLE_EQ(m.rms_translation_error, std::sqrt((0.0 + 9.0 + 16.0) / 3.0));
  EXPECT_DOUBLE_EQ(m.max_rotation_error, 0.2);
  EXPECT_DOUBLE_EQ(m.rms_rotation_error, std::sqrt((0.01 + 0.0 + 0.04) / 3.0));
  EXPECT_DOUBLE_EQ(m.max_tension, 260.0);
  EXPECT_DOUBLE_EQ(m.min_tension, 100.0);
  // Rates (N/s): cable 1: |150−100|/0.5 = 100, |120−150|/0.5 = 60; cable 2: 40, 160.
  EXPECT_DOUBLE_EQ(m.max_tension_rate, 160.0);
  // RMS over k = 1, 2: cable 1 √((100² + 60²)/2) = √6800, cable 2 √((40² + 160²)/2) = √13600.
  EXPECT_DOUBLE_EQ(m.max_rms_tension_rate, std::sqrt(13600.0));
  // Power |l̇ᵀτ| (W): 0; |15 − 36| = 21; |−60 + 26| = 34; energy = (0 + 21 + 34)·0.5 = 27.5 J.
  EXPECT_DOUBLE_EQ(m.energy, 27.5);
  EXPECT_DOUBLE_EQ(m.control_time_us.median, 3.0);
  EXPECT_DOUBLE_EQ(m.control_time_us.p99, 5.0);
  EXPECT_DOUBLE_EQ(m.control_time_us.max, 5.0);
}

TEST(Metrics, CountsTheStepsWhereTheTensionsSaturated) {
  Record r = hand_made_record();
  r.resize(5);
  // Step 0 exact; 1 fallback; 2 clipped; 3 failed and clipped; 4 exact.
  r.diagnostics[1].tension_case = tension::TensionCase::fallback;
  r.diagnostics[2].clipped = true;
  r.diagnostics[3].tension_case = tension::TensionCase::failed;
  r.diagnostics[3].clipped = true;
  const Metrics m = compute_metrics(r, 0.5);
  EXPECT_EQ(m.saturation.samples, 5u);
  EXPECT_EQ(m.saturation.tension_fallback, 2u);
  EXPECT_EQ(m.saturation.clipped, 2u);
  EXPECT_EQ(m.saturation.saturated, 3u);  // steps 1, 2 and 3
  EXPECT_DOUBLE_EQ(m.saturation.saturated_fraction(), 0.6);
  // The hand-made series has no saturation at all.
  EXPECT_EQ(compute_metrics(hand_made_record(), 0.5).saturation.saturated, 0u);
}

TEST(Metrics, SingleSampleHasNoRates) {
  Record r = hand_made_record();
  r.resize(1);
  const Metrics m = compute_metrics(r, 0.5);
  EXPECT_EQ(m.max_tension_rate, 0.0);
  EXPECT_EQ(m.max_rms_tension_rate, 0.0);
  EXPECT_EQ(m.max_tension, 200.0);
  EXPECT_EQ(m.min_tension, 100.0);
}

TEST(Metrics, RejectsABadPeriodAndRaggedSeries) {
  EXPECT_THROW(compute_metrics(hand_made_record(), 0.0), ArgumentError);
  Record r = hand_made_record();
  r.error_rotation.pop_back();
  EXPECT_THROW(compute_metrics(r, 0.5), ArgumentError);
  r = hand_made_record();
  r.tensions[1] = Eigen::Vector3d(1.0, 2.0, 3.0);
  EXPECT_THROW(compute_metrics(r, 0.5), ArgumentError);
  r = hand_made_record();
  r.diagnostics.pop_back();
  EXPECT_THROW(compute_metrics(r, 0.5), ArgumentError);
}

TEST(TimeStatistics, MedianAndNearestRankPercentile) {
  EXPECT_DOUBLE_EQ(time_statistics({}).max, 0.0);
  // Even count: the median is the mean of the two middle values.
  const TimeStatistics even = time_statistics({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(even.median, 2.5);
  EXPECT_DOUBLE_EQ(even.p99, 4.0);  // rank ⌈3.96⌉ = 4
  // 1 … 100: p99 is the 99th smallest (rank exactly 99), 1 … 200: the 198th.
  std::vector<double> hundred, two_hundred;
  for (int i = 1; i <= 100; ++i) hundred.push_back(i);
  for (int i = 200; i >= 1; --i) two_hundred.push_back(i);
  EXPECT_DOUBLE_EQ(time_statistics(hundred).p99, 99.0);
  EXPECT_DOUBLE_EQ(time_statistics(hundred).median, 50.5);
  EXPECT_DOUBLE_EQ(time_statistics(two_hundred).p99, 198.0);
  EXPECT_DOUBLE_EQ(time_statistics(two_hundred).max, 200.0);
  // 101 samples: rank ⌈99.99⌉ = 100.
  hundred.push_back(101.0);
  EXPECT_DOUBLE_EQ(time_statistics(hundred).p99, 100.0);
  EXPECT_DOUBLE_EQ(time_statistics(hundred).median, 51.0);
}

TEST(Record, ResizeSizesEveryCableVector) {
  Record r;
  r.num_cables = 8;
  r.resize(5);
  EXPECT_EQ(r.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(r.tensions[k].size(), 8);
    EXPECT_EQ(r.length_rates[k].size(), 8);
  }
  EXPECT_EQ(r.control_time_us.size(), 5u);
  EXPECT_EQ(r.diagnostics.size(), 5u);
}

}  // namespace
}  // namespace cdpr::sim

namespace cdpr::sim {
namespace {

// Four samples of two cables in [10, 100] N, rate cap 40 N/s at T = 0.5 s (20 N per step).
// Step by step, by hand: k = 0 (10, 50) on τmin; k = 1 (30, 50): Δ = (20, 0) on the cap;
// k = 2 (30, 60): Δ = (0, 10), free; k = 3 (50, 100 − 1e-8): on τmax (within 1e-9·100 = 1e-7 N),
// Δ = (20, 40 − 1e-8) on the cap (and beyond it: the cap counts reaching it).
TEST(Metrics, StepsOnTheBoundsAndOnTheRateCapAreCounted) {
  Record r;
  r.num_cables = 2;
  r.resize(4);
  r.time = {0.0, 0.5, 1.0, 1.5};
  r.tensions[0] = Eigen::Vector2d(10.0, 50.0);
  r.tensions[1] = Eigen::Vector2d(30.0, 50.0);
  r.tensions[2] = Eigen::Vector2d(30.0, 60.0);
  r.tensions[3] = Eigen::Vector2d(50.0, 100.0 - 1e-8);
  CommandLimits limits{Eigen::Vector2d(10.0, 10.0), Eigen::Vector2d(100.0, 100.0), 40.0};
  const Metrics m = compute_metrics(r, 0.5, limits);
  EXPECT_EQ(m.bound_steps, 2u);         // k = 0 and k = 3
  EXPECT_EQ(m.tension_max_steps, 1u);   // k = 3
  EXPECT_EQ(m.rate_limited_steps, 2u);  // k = 1 and k = 3
  EXPECT_TRUE(m.has_rate_cap);
  // 1e-6 N away from a bound (ten times the band) is not on it; no cap, nothing counted.
  r.tensions[0] = Eigen::Vector2d(10.0 + 1e-6, 50.0);
  r.tensions[3] = Eigen::Vector2d(50.0, 100.0 - 1e-6);
  const Metrics off = compute_metrics(r, 0.5, {limits.tension_min, limits.tension_max, 0.0});
  EXPECT_EQ(off.bound_steps, 0u);
  EXPECT_EQ(off.rate_limited_steps, 0u);
  EXPECT_FALSE(off.has_rate_cap);
  // Without limits (the old call), nothing is counted.
  EXPECT_EQ(compute_metrics(r, 0.5).bound_steps, 0u);
}

TEST(Metrics, CableTensionsBeyondTauMaxAndSlackCablesAreCounted) {
  Record r;
  r.num_cables = 2;
  r.has_cable_tensions = true;
  r.resize(3);
  r.time = {0.0, 0.5, 1.0};
  for (VectorX& t : r.tensions) t = Eigen::Vector2d(50.0, 50.0);  // commands well inside
  r.cable_tensions[0] = Eigen::Vector2d(50.0, 50.0);
  r.cable_tensions[1] = Eigen::Vector2d(0.0, 150.0);  // one slack, one beyond 100 N
  r.cable_tensions[2] = Eigen::Vector2d(101.0, 20.0);
  const Metrics m =
      compute_metrics(r, 0.5, {Eigen::Vector2d(10.0, 10.0), Eigen::Vector2d(100.0, 100.0), 0.0});
  EXPECT_EQ(m.slack_cable_steps, 1u);
  EXPECT_EQ(m.cable_over_max_steps, 2u);
  EXPECT_EQ(m.bound_steps, 0u);
  EXPECT_DOUBLE_EQ(m.max_cable_tension, 150.0);
}

}  // namespace
}  // namespace cdpr::sim
