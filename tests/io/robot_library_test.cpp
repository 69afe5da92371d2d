// The robot library (robots/*.yaml from CASPR's numbers) with its scenarios: each passes the
// pre-flight check, and every controller completes it with small errors. The CAROCA waypoint
// task passes through every waypoint at rest; NIST RoboCrane follows its recorded CSV task.
#include <gtest/gtest.h>

#include <string>

#include "cdpr/analysis/preflight.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "support/paths.hpp"
#include "support/short_loops.hpp"

namespace cdpr::io {
namespace {

std::string scenario_path(const std::string& name) {
  return cdpr::test::source_dir() + "/scenarios/" + name + ".yaml";
}

struct LibraryCase {
  const char* scenario;
  double max_translation_error_m;  // bound for every controller (the worst measured, rounded up)
};

class RobotLibrary : public ::testing::TestWithParam<LibraryCase> {};

TEST_P(RobotLibrary, EveryControllerCompletesWithSmallErrors) {
  Scenario scenario = load_scenario(scenario_path(GetParam().scenario));
  // Under the sanitizers the same loops run for their first second only.
  scenario.simulation.duration = test::loop_seconds(-1.0, 1.0);
  const analysis::PreflightReport preflight =
      analysis::preflight(*scenario.robot, *scenario.make_reference(), scenario.tension);
  EXPECT_NE(preflight.verdict, analysis::PreflightVerdict::refused) << preflight.summary();
  ASSERT_EQ(scenario.controller_names().size(), 3U);
  for (const std::string& controller : scenario.controller_names()) {
    const RunOutput run = run_scenario(scenario, controller);
    EXPECT_EQ(run.result.status, sim::SimulationStatus::completed) << controller;
    EXPECT_LT(run.metrics.max_translation_error, GetParam().max_translation_error_m) << controller;
    EXPECT_LT(run.metrics.max_rotation_error, 0.01) << controller;
    EXPECT_GE(run.metrics.min_tension, scenario.robot->tension_min().minCoeff() - 1e-9);
    EXPECT_LE(run.metrics.max_tension, scenario.robot->tension_max().maxCoeff() + 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, RobotLibrary,
                         ::testing::Values(LibraryCase{"cogiro", 0.01},
                                           LibraryCase{"caroca", 0.005},
                                           LibraryCase{"nist_robocrane", 0.01}),
                         [](const auto& test_info) {
                           return std::string(test_info.param.scenario);
                         });

// At each waypoint's arrival time the platform is on the waypoint and at rest (to the MPC's
// tracking error), not only the reference.
TEST(RobotLibrary, CarocaPassesThroughEveryWaypointAtRest) {
  Scenario scenario = load_scenario(scenario_path("caroca"));
  ASSERT_EQ(scenario.waypoints.size(), 4U);
  const std::vector<double> arrivals = scenario.make_reference()->knot_times();
  ASSERT_EQ(arrivals.size(), 4U);
  // Under the sanitizers the run stops just after the second arrival (the first two are checked).
  const std::size_t checked = test::kShortLoops ? 2 : arrivals.size();
  if (test::kShortLoops) scenario.simulation.duration = arrivals[1] + 0.01;
  const RunOutput run = run_scenario(scenario, "mpc");
  ASSERT_EQ(run.result.status, sim::SimulationStatus::completed);
  const sim::Record& record = run.result.record;
  for (std::size_t k = 0; k < checked; ++k) {
    // The control sample nearest the arrival.
    std::size_t best = 0;
    for (std::size_t i = 0; i < record.time.size(); ++i)
      if (std::abs(record.time[i] - arrivals[k]) < std::abs(record.time[best] - arrivals[k]))
        best = i;
    ASSERT_LT(std::abs(record.time[best] - arrivals[k]), 1e-3);
    EXPECT_LT((record.pose[best].head<3>() - scenario.waypoints[k].head<3>()).norm(), 1e-3) << k;
    EXPECT_LT(std::abs(record.pose[best][5] - scenario.waypoints[k][5]), 1e-3) << k;
    EXPECT_LT(record.twist[best].norm(), 1e-3) << k;  // at rest: |ṗ| < 1 mm/s, |ω| < 1 mrad/s
  }
}

}  // namespace
}  // namespace cdpr::io
