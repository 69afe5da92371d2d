// The run warnings fire exactly from their documented thresholds on.
#include "cdpr/sim/run_warnings.hpp"

#include <gtest/gtest.h>

namespace cdpr::sim {
namespace {

SaturationCounts counts(std::size_t samples, std::size_t fallback, std::size_t clipped,
                        std::size_t saturated) {
  SaturationCounts c;
  c.samples = samples;
  c.tension_fallback = fallback;
  c.clipped = clipped;
  c.saturated = saturated;
  return c;
}

TEST(RunWarnings, SaturationFromTheThresholdShareOn) {
  EXPECT_EQ(saturation_warning(counts(0, 0, 0, 0)), "");
  EXPECT_EQ(saturation_warning(counts(1000, 99, 0, 99)), "");  // 9.9 % < 10 %
  const std::string at = saturation_warning(counts(1000, 100, 0, 100));
  EXPECT_NE(at.find("100 of 1000 steps (10.0 %"), std::string::npos) << at;
  // The case: PID+ with the paper's gains on a 91 kg robot.
  const std::string pid = saturation_warning(counts(6993, 6985, 12, 6985));
  EXPECT_NE(pid.find("6985 of 6993 steps (99.9 %"), std::string::npos) << pid;
  EXPECT_NE(pid.find("fell back in 6985"), std::string::npos) << pid;
  EXPECT_NE(pid.find("clipped 12"), std::string::npos) << pid;
  EXPECT_EQ(pid.find('\n'), std::string::npos);
}

TEST(RunWarnings, StepTimeOnlyWhenTheMedianExceedsThePeriod) {
  TimeStatistics t;
  t.median = 999.0;
  t.p99 = 5000.0;  // a slow tail alone is not a real-time failure
  EXPECT_EQ(step_time_warning(t, 1e-3), "");
  t.median = 1000.0;
  EXPECT_EQ(step_time_warning(t, 1e-3), "");
  t.median = 5012.0;
  const std::string slow = step_time_warning(t, 1e-3);
  EXPECT_NE(slow.find("5012 us"), std::string::npos) << slow;
  EXPECT_NE(slow.find("1000 us"), std::string::npos) << slow;
}

TEST(RunWarnings, RunWarningsCollectsBoth) {
  Metrics m;
  EXPECT_TRUE(run_warnings(m, 1e-3).empty());
  m.saturation = counts(10, 5, 0, 5);
  m.control_time_us.median = 2000.0;
  const std::vector<std::string> both = run_warnings(m, 1e-3);
  ASSERT_EQ(both.size(), 2u);
  EXPECT_NE(both[0].find("saturated"), std::string::npos);
  EXPECT_NE(both[1].find("real time"), std::string::npos);
}

}  // namespace
}  // namespace cdpr::sim

namespace cdpr::sim {
namespace {

TEST(RunWarnings, StepsOnTauMaxOrTheRateCapFromOnePercentOn) {
  Metrics m;
  m.saturation.samples = 1000;
  m.bound_steps = 1000;     // on τmin all the time: what a minimum-tension distribution does
  m.tension_max_steps = 9;  // 0.9 %
  m.rate_limited_steps = 9;
  m.has_rate_cap = true;
  EXPECT_EQ(bound_warning(m), "");
  EXPECT_EQ(rate_limit_warning(m), "");
  m.tension_max_steps = 10;
  m.rate_limited_steps = 10;
  const std::string bound = bound_warning(m);
  EXPECT_NE(bound.find("tau_max in 10 of 1000 steps (1.0 %"), std::string::npos) << bound;
  EXPECT_NE(bound.find("tau_min or tau_max in 1000 (bound_steps"), std::string::npos) << bound;
  const std::string rate = rate_limit_warning(m);
  EXPECT_NE(rate.find("rate cap"), std::string::npos) << rate;
  EXPECT_NE(rate.find("10 of 1000 steps"), std::string::npos) << rate;
  m.has_rate_cap = false;  // PID+ and SMC have none: never a rate warning
  EXPECT_EQ(rate_limit_warning(m), "");
}

TEST(RunWarnings, TrackingLostFromATenthOfTheGuardOn) {
  Metrics m;
  SimulationConfig config;
  config.divergence_translation = 0.4;
  config.divergence_rotation = 1.0;
  m.max_translation_error = 0.039;
  m.max_rotation_error = 0.099;
  EXPECT_EQ(tracking_lost_warning(m, config), "");
  m.max_translation_error = 0.365;  // the MPC on elastic cables, "completed"
  const std::string lost = tracking_lost_warning(m, config);
  EXPECT_NE(lost.find("tracking lost"), std::string::npos) << lost;
  EXPECT_NE(lost.find("0.365 m"), std::string::npos) << lost;
  m.max_translation_error = 0.0;
  m.max_rotation_error = 0.473;
  EXPECT_NE(tracking_lost_warning(m, config), "");
  m.max_translation_error = 0.41;  // past the guard: the run diverged and says so itself
  EXPECT_EQ(tracking_lost_warning(m, config), "");
}

TEST(RunWarnings, CablesBeyondTauMax) {
  Metrics m;
  m.saturation.samples = 6834;
  EXPECT_EQ(cable_over_max_warning(m), "");
  m.has_cable_tensions = true;
  m.max_cable_tension = 1652.0;
  EXPECT_EQ(cable_over_max_warning(m), "");
  m.cable_over_max_steps = 12;
  const std::string over = cable_over_max_warning(m);
  EXPECT_NE(over.find("12 of 6834 steps"), std::string::npos) << over;
  EXPECT_NE(over.find("1652 N"), std::string::npos) << over;
  SimulationConfig config;
  config.control_period = 1e-3;
  EXPECT_EQ(run_warnings(m, config).size(), 1u);
}

}  // namespace
}  // namespace cdpr::sim
