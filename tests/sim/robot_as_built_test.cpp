// The closed loop on the robot as built, one rung of the ladder at a time (ideal, + delay,
// + noise, + elastic cables on winches, + model error): each completes and tracks; the tensions
// of a 10 % heavier true robot hold up its weight, not the model's; cables never push; a run is
// a function of its seed.
#include "cdpr/sim/robot_as_built.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "cdpr/control/pid_plus.hpp"
#include "cdpr/model/kinematics.hpp"
#include "sim/paper_setup.hpp"

namespace cdpr::sim {
namespace {

CableSettings steel_cables() { return {VectorX::Constant(8, 2e6), 2e3}; }

WinchSettings contract_winch() {
  WinchSettings w;
  w.drum_radius = 0.05;
  w.inertia = 0.01;
  w.viscous_friction = 0.05;
  w.coulomb_friction = 0.5;
  w.max_torque = 1000.0;
  return w;
}

PlantSettings rung(int level) {
  PlantSettings p;
  p.seed = 5;
  if (level >= 1) p.delay_steps = 1;
  if (level >= 2) p.sensing = SensingSettings{1e-5, 1e-5, 50.0};
  if (level >= 3) {
    p.cables = steel_cables();
    p.winches = contract_winch();
  }
  if (level >= 4) p.perturb = RobotPerturbation{1.1, Vector3(0.0, 0.02, 0.0), 1.2, 0.005};
  return p;
}

SimulationResult run(const PlantSettings& plant, double duration,
                     const trajectory::Trajectory& reference) {
  const auto model = test::hephaestus_standin();
  control::PidPlusController pid(model, test::paper_pid_plus_gains(8), 1e-3);
  RobotAsBuilt robot(plant, model, 1e-3);
  SimulationConfig config = test::paper_simulation();
  config.duration = duration;
  return simulate(robot.loop(), reference, pid, config);
}

TEST(RobotAsBuilt, EveryRungCompletesAndTracks) {
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  // m: the ideal loop's error on this stretch is sub-millimetre; each rung may add to it.
  const double bounds[5] = {2e-3, 2e-3, 5e-3, 2e-2, 4e-2};
  for (int level = 0; level < 5; ++level) {
    const SimulationResult r = run(rung(level), 2.5, reference);
    ASSERT_EQ(r.status, SimulationStatus::completed) << "rung " << level << ": " << r.message;
    const double max_error =
        *std::max_element(r.record.error_translation.begin(), r.record.error_translation.end());
    EXPECT_LT(max_error, bounds[level]) << "rung " << level;
    EXPECT_EQ(r.record.has_cable_tensions, level >= 3) << "rung " << level;
    for (const VectorX& t : r.record.cable_tensions)
      ASSERT_GE(t.minCoeff(), 0.0) << "rung " << level << ": a cable pushed";
    std::printf("rung %d: max e_trans %.3g mm\n", level, 1e3 * max_error);
  }
}

TEST(RobotAsBuilt, TheTensionsHoldUpTheTrueRobotsWeight) {
  // At rest on a hold, the PID+'s integral finds the weight of a 10 % heavier true robot; the
  // cable tensions at the platform then balance 1.1·m·g, not the model's m·g.
  trajectory::LineTrajectoryConfig hold = test::paper_trajectory();
  hold.goal = hold.start;
  hold.hold = 6.0;
  const trajectory::LineTrajectory reference(hold);
  PlantSettings plant = rung(3);
  plant.sensing.reset();
  plant.delay_steps = 0;
  plant.perturb = RobotPerturbation{1.1, Vector3::Zero(), 1.0, 0.0};
  const SimulationResult r = run(plant, 6.0, reference);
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
