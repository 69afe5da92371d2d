// The in-code paper setup (sim/paper_setup.hpp, used by the control and sim tests) is the same as
// the example files it stands for, and a run built from the files gives the same record.
#include "sim/paper_setup.hpp"

#include <gtest/gtest.h>

#include "cdpr/io/scenario_file.hpp"
#include "support/matrix_compare.hpp"
#include "support/paths.hpp"

namespace cdpr::test {
namespace {

TEST(PaperSetup, MatchesTheExampleFiles) {
  const io::Scenario scenario = io::load_scenario(example_scenario());
  const model::RobotDescription& file = scenario.robot->description();
  const model::RobotDescription code = standin_description();
  EXPECT_EQ(file.gravity, code.gravity);
  EXPECT_EQ(file.mass, code.mass);
  EXPECT_TRUE(matrices_near(file.com_platform, code.com_platform, 0.0));
  EXPECT_TRUE(matrices_near(file.inertia_com_platform, code.inertia_com_platform, 0.0));
  ASSERT_EQ(file.cables.size(), code.cables.size());
  for (std::size_t i = 0; i < code.cables.size(); ++i) {
    EXPECT_TRUE(matrices_near(file.cables[i].anchor_world, code.cables[i].anchor_world, 0.0)) << i;
    EXPECT_TRUE(
        matrices_near(file.cables[i].attachment_platform, code.cables[i].attachment_platform, 0.0))
        << i;
    EXPECT_EQ(file.cables[i].tension_min, code.cables[i].tension_min);
    EXPECT_EQ(file.cables[i].tension_max, code.cables[i].tension_max);
  }
  const trajectory::LineTrajectoryConfig trajectory = paper_trajectory();
  EXPECT_TRUE(matrices_near(scenario.trajectory.start, trajectory.start, 0.0));
  EXPECT_TRUE(matrices_near(scenario.trajectory.goal, trajectory.goal, 0.0));
  EXPECT_EQ(scenario.trajectory.limits.max_velocity, trajectory.limits.max_velocity);
  EXPECT_EQ(scenario.trajectory.limits.max_acceleration, trajectory.limits.max_acceleration);
  EXPECT_EQ(scenario.trajectory.limits.max_jerk, trajectory.limits.max_jerk);
  EXPECT_EQ(scenario.trajectory.hold, trajectory.hold);
  const sim::SimulationConfig simulation = paper_simulation();
  EXPECT_EQ(scenario.simulation.control_period, simulation.control_period);
  ASSERT_EQ(scenario.simulation.disturbances.size(), 1u);
  EXPECT_EQ(scenario.simulation.disturbances[0].start, simulation.disturbances[0].start);
  EXPECT_EQ(scenario.simulation.disturbances[0].duration, simulation.disturbances[0].duration);
  EXPECT_TRUE(matrices_near(scenario.simulation.disturbances[0].wrench,
                            simulation.disturbances[0].wrench, 0.0));
  ASSERT_TRUE(scenario.pid_plus && scenario.smc);
  const control::PidPlusGains pid = paper_pid_plus_gains(8);
  EXPECT_TRUE(matrices_near(scenario.pid_plus->kp, pid.kp, 0.0));
  EXPECT_TRUE(matrices_near(scenario.pid_plus->ki, pid.ki, 0.0));
  EXPECT_TRUE(matrices_near(scenario.pid_plus->kd, pid.kd, 0.0));
  const control::SlidingModeGains smc = paper_smc_gains();
  EXPECT_TRUE(matrices_near(scenario.smc->ce, smc.ce, 0.0));
  EXPECT_TRUE(matrices_near(scenario.smc->cd, smc.cd, 0.0));
  EXPECT_TRUE(matrices_near(scenario.smc->q, smc.q, 0.0));
  EXPECT_TRUE(matrices_near(scenario.smc->k, smc.k, 0.0));
  EXPECT_EQ(scenario.smc->boundary_translation, smc.boundary_translation);
  EXPECT_EQ(scenario.smc->boundary_rotation, smc.boundary_rotation);
}

TEST(PaperSetup, ARunFromTheFilesEqualsTheRunFromTheCode) {
  const io::Scenario scenario = io::load_scenario(example_scenario());
  const trajectory::LineTrajectory reference_file(scenario.trajectory);
  const trajectory::LineTrajectory reference_code(paper_trajectory());
  const auto robot = standin_robot();
  for (const char* name : {"pid_plus", "smc"}) {
    sim::SimulationConfig config = scenario.simulation;
    config.duration = 2.5;  // through the gust
    const auto from_file = io::make_controller(scenario, name);
    const sim::SimulationResult a =
        sim::simulate(*scenario.robot, reference_file, *from_file, config);
    std::unique_ptr<control::Controller> from_code;
    if (std::string(name) == "pid_plus")
      from_code =
          std::make_unique<control::PidPlusController>(robot, paper_pid_plus_gains(8), 1e-3);
    else
      from_code = std::make_unique<control::SlidingModeController>(robot, paper_smc_gains(), 1e-3);
    sim::SimulationConfig code_config = paper_simulation();
    code_config.duration = 2.5;
    const sim::SimulationResult b = sim::simulate(*robot, reference_code, *from_code, code_config);
    ASSERT_EQ(a.record.size(), b.record.size());
    for (std::size_t k = 0; k < a.record.size(); k += 100) {
      EXPECT_TRUE(matrices_near(a.record.pose[k], b.record.pose[k], 1e-12))
          << name << " sample " << k;
      EXPECT_TRUE(matrices_near(a.record.tensions[k], b.record.tensions[k], 1e-6))
          << name << " sample " << k;
    }
  }
}

}  // namespace
}  // namespace cdpr::test
