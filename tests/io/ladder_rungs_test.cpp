// The closed loop on the robot as built, one rung of the ladder (io::ladder_rungs) at a time
// (ideal, + delay,
// + noise, + elastic cables on winches, + model error): each completes and tracks; the tensions
// of a 10 % heavier true robot hold up its weight, not the model's; cables never push; a run is
// a function of its seed.
#include <gtest/gtest.h>

#include <algorithm>

#include "cdpr/control/pid_plus.hpp"
#include "cdpr/control/sliding_mode.hpp"
#include "cdpr/io/ladder.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/robot_as_built.hpp"
#include "sim/paper_setup.hpp"
#include "support/paths.hpp"

namespace cdpr::sim {
namespace {

// The ladder's own rungs (io::ladder_rungs) on the paper scenario: ideal, + delay, + noise,
// + elastic cables on winches, + model error.
PlantSettings rung(int level) {
  static const std::vector<io::LadderRung> rungs =
      io::ladder_rungs(io::load_scenario(test::example_scenario()), 5);
  return *rungs.at(static_cast<std::size_t>(level)).scenario.plant;
}

SimulationResult run(const PlantSettings& plant, double duration,
                     const trajectory::Trajectory& reference, bool sliding_mode = false) {
  const auto model = test::hephaestus_standin();
  control::PidPlusController pid(model, test::paper_pid_plus_gains(8), 1e-3);
  control::SlidingModeController smc(model, test::paper_smc_gains(), 1e-3);
  RobotAsBuilt robot(plant, model, 1e-3);
  SimulationConfig config = test::paper_simulation();
  config.duration = duration;
  if (sliding_mode) return simulate(robot.loop(), reference, smc, config);
  return simulate(robot.loop(), reference, pid, config);
}

TEST(RobotAsBuilt, EveryRungCompletesAndTracks) {
  // The sliding-mode controller, the one that keeps tracking up the whole ladder (docs/plant.md):
  // through the motion and the gust (t = 2 s), each rung stays within a few millimetres, the
  // model error adds the offset a wrong weight leaves.
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  const double bounds[5] = {3e-3, 3e-3, 3e-3, 3e-3, 2e-2};  // m
  for (int level = 0; level < 5; ++level) {
    const SimulationResult r = run(rung(level), 2.5, reference, true);
    ASSERT_EQ(r.status, SimulationStatus::completed) << "rung " << level << ": " << r.message;
    const double max_error =
        *std::max_element(r.record.error_translation.begin(), r.record.error_translation.end());
    EXPECT_LT(max_error, bounds[level]) << "rung " << level;
    EXPECT_EQ(r.record.has_cable_tensions, level >= 3) << "rung " << level;
    EXPECT_EQ(rung(level).delay_steps, level >= 1 ? 1 : 0);
    for (const VectorX& t : r.record.cable_tensions)
      ASSERT_GE(t.minCoeff(), 0.0) << "rung " << level << ": a cable pushed";
    std::printf("rung %d: max e_trans %.3g mm\n", level, 1e3 * max_error);
  }
}

TEST(RobotAsBuilt, TheTensionsHoldUpTheTrueRobotsWeight) {
  // At rest on a hold under the SMC (whose model says m), the elastic cables of a 10 % heavier
  // true robot balance 1.1·m·g, not the model's m·g: the platform sags until they do.
  trajectory::LineTrajectoryConfig hold = test::paper_trajectory();
  hold.goal = hold.start;
  hold.hold = 6.0;
  const trajectory::LineTrajectory reference(hold);
  PlantSettings plant = rung(3);
  plant.sensing.reset();
  plant.delay_steps = 0;
  plant.perturb = RobotPerturbation{1.1, Vector3::Zero(), 1.0, 0.0};
  const SimulationResult r = run(plant, 6.0, reference, true);
  ASSERT_EQ(r.status, SimulationStatus::completed) << r.message;
  const auto model = test::hephaestus_standin();
  const model::RobotModel heavier = perturbed_robot(*model, *plant.perturb, plant.seed);
  const std::size_t last = r.record.size() - 1;
  const model::PlatformPose pose = model::PlatformPose::from_vector(r.record.pose[last]);
  const Vector6 wrench =
      model::cable_state(heavier, pose).wrench_matrix * r.record.cable_tensions[last];
  const double weight = heavier.mass() * heavier.gravity();
  EXPECT_NEAR(wrench[2], weight, 0.01 * weight);
  EXPECT_GT(std::abs(wrench[2] - model->mass() * model->gravity()), 0.05 * weight);
}

TEST(RobotAsBuilt, SameSeedSameRunOtherSeedOtherRun) {
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  PlantSettings a = rung(4), b = rung(4), c = rung(4);
  c.seed = 6;
  const SimulationResult ra = run(a, 0.3, reference), rb = run(b, 0.3, reference),
                         rc = run(c, 0.3, reference);
  ASSERT_EQ(ra.record.size(), rb.record.size());
  bool differs = false;
  for (std::size_t k = 0; k < ra.record.size(); ++k) {
    ASSERT_EQ(ra.record.pose[k], rb.record.pose[k]) << "sample " << k;
    ASSERT_EQ(ra.record.tensions[k], rb.record.tensions[k]) << "sample " << k;
    differs = differs || ra.record.tensions[k] != rc.record.tensions[k];
  }
  EXPECT_TRUE(differs);
}

TEST(RobotAsBuilt, TheIdealRungIsTheIdealLoopBitForBit) {
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  const auto model = test::hephaestus_standin();
  control::PidPlusController pid(model, test::paper_pid_plus_gains(8), 1e-3);
  SimulationConfig config = test::paper_simulation();
  config.duration = 0.5;
  const SimulationResult ideal = simulate(*model, reference, pid, config);
  const SimulationResult rung0 = run(PlantSettings{}, 0.5, reference);
  ASSERT_EQ(ideal.record.size(), rung0.record.size());
  for (std::size_t k = 0; k < ideal.record.size(); ++k) {
    ASSERT_EQ(ideal.record.pose[k], rung0.record.pose[k]);
    ASSERT_EQ(ideal.record.tensions[k], rung0.record.tensions[k]);
  }
}

}  // namespace
}  // namespace cdpr::sim
