// `controllers.mpc.profile: as_built` end to end (docs/mpc.md, "The MPC as built"): the profile
// read from a scenario, explicit keys beside it winning, and the closed loop on the ladder's winch
// rung of the stand-in (elastic cables on winches, 1 ms delay, 10 µm noise), where the paper's MPC
// falls apart: the as-built MPC completes and tracks within a fraction of a millimetre.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "cdpr/core/error.hpp"
#include "cdpr/io/controller_registry.hpp"
#include "cdpr/io/ladder.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/sim/robot_as_built.hpp"
#include "cdpr/sim/simulation.hpp"
#include "support/paths.hpp"

namespace cdpr::io {
namespace {

std::string scenario_text() {
  std::ifstream in(test::example_scenario());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Scenario with_mpc(const std::string& mpc_line) {
  std::string text = scenario_text();
  const std::size_t at = text.find("  mpc:");
  const std::size_t end = text.find('\n', at);
  text.replace(at, end - at, "  mpc: " + mpc_line);
  const std::string folder =
      test::example_scenario().substr(0, test::example_scenario().rfind('/'));
  return parse_scenario(text, test::example_scenario(), folder);
}

double run_max_error(const Scenario& scenario, double duration, sim::SimulationStatus& status) {
  const auto controller = make_controller(scenario, "mpc");
  sim::RobotAsBuilt robot(*scenario.plant, scenario.robot, scenario.simulation.control_period);
  sim::SimulationConfig config = scenario.simulation;
  config.duration = duration;
  const sim::SimulationResult r =
      sim::simulate(robot.loop(), *scenario.make_reference(), *controller, config);
  status = r.status;
  return *std::max_element(r.record.error_translation.begin(), r.record.error_translation.end());
}

TEST(AsBuiltMpc, ExplicitKeysBesideTheProfileWin) {
  const Scenario s = with_mpc("{profile: as_built, horizon: 12, kalman: {force_rate: 33.0}}");
  ASSERT_TRUE(s.mpc_as_built);
  const control::MpcSettings settings = as_built_mpc_settings(s);
  EXPECT_EQ(settings.horizon, 12);
  EXPECT_EQ(settings.observer.force_rate, 33.0);
  EXPECT_EQ(settings.tension_reference, control::MpcTensionReference::dynamic);
  EXPECT_TRUE(settings.offset_free);
  // No plant: no winches to drive, no delay.
  EXPECT_FALSE(settings.drive.enabled);
  EXPECT_EQ(settings.observer.delay_steps, 0);
  EXPECT_THROW(with_mpc("{profile: fast}"), cdpr::InputError);
}

TEST(AsBuiltMpc, CompletesTheWinchRungWhereThePapersMpcDoesNot) {
  const Scenario as_built = with_mpc("{profile: as_built}");
  const Scenario paper = load_scenario(test::example_scenario());
  const Scenario winch_as_built = ladder_rungs(as_built, 5).at(3).scenario;
  const Scenario winch_paper = ladder_rungs(paper, 5).at(3).scenario;
  ASSERT_TRUE(winch_as_built.plant && winch_as_built.plant->winches);
  const control::MpcSettings settings = as_built_mpc_settings(winch_as_built);
  EXPECT_TRUE(settings.drive.enabled);
  EXPECT_EQ(settings.observer.delay_steps, 1);
  // Through the start of the motion and the gust at t = 2 s.
  sim::SimulationStatus status_as_built{}, status_paper{};
  const double ours = run_max_error(winch_as_built, 2.3, status_as_built);
  const double theirs = run_max_error(winch_paper, 2.3, status_paper);
  EXPECT_EQ(status_as_built, sim::SimulationStatus::completed);
  EXPECT_LT(ours, 0.8e-3);  // the SMC on this rung: 1.6 mm (docs/ladder.md)
  EXPECT_GT(theirs, 5.0 * ours);
  std::printf("winch rung to 2.3 s: as built %.3g mm, paper's MPC %.3g mm\n", 1e3 * ours,
              1e3 * theirs);
}

}  // namespace
}  // namespace cdpr::io
