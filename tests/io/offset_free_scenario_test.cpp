// scenarios/paper_offset_free.yaml: the paper's study on a 5 % heavier platform under a constant
// push, with the offset-free MPC. Its disturbance estimate must end at the wrench the model misses
// (the push plus the extra weight, computed here from the scenario's numbers), and the push and
// weight must leave no trace in its steady error. With the static tension reference (the
// scenario's) nothing is left: ≤ 10 µm and ≤ 1/10 of the paper's MPC on the same robot. With the
// paper's tension penalty on τ what remains is exactly the steady error the paper's MPC has on
// the ideal robot (K_U·τ²), while the paper's MPC on the same robot is moved by them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cdpr/control/mpc.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "support/paths.hpp"
#include "support/short_loops.hpp"

namespace cdpr::io {
namespace {

std::string scenario_path(const std::string& name) {
  return cdpr::test::source_dir() + "/scenarios/" + name + ".yaml";
}

//! The MPC's disturbance estimate at the last tick.
struct LastDisturbance final : sim::TickObserver {
  Vector6 wrench = Vector6::Zero();
  void on_tick(const sim::Tick& tick) override {
    if (const auto* mpc = dynamic_cast<const control::MpcController*>(tick.controller))
      wrench = mpc->disturbance_wrench();
  }
};

struct SteadyError {
  double translation = 0.0, rotation = 0.0;  //!< m, rad: at the end of the hold
};

SteadyError steady(const RunOutput& run) {
  return {run.result.record.error_translation.back(), run.result.record.error_rotation.back()};
}

TEST(OffsetFreeScenario, TheEstimateIsThePushPlusTheExtraWeightAndLeavesNoSteadyError) {
  Scenario scenario = load_scenario(scenario_path("paper_offset_free"));
  ASSERT_TRUE(scenario.mpc && scenario.mpc->offset_free);
  ASSERT_TRUE(scenario.plant && scenario.plant->perturb);
  // Under the sanitizers the loop runs its first second only: the same code, no steady state.
  scenario.simulation.duration = test::loop_seconds(-1.0, 1.0);
  LastDisturbance last;
  RunOptions options;
  options.observers.push_back(&last);
  const RunOutput offset_free = run_scenario(scenario, "mpc", options);
  ASSERT_EQ(offset_free.result.status, sim::SimulationStatus::completed);
  EXPECT_GE(offset_free.metrics.min_tension, scenario.robot->tension_min().minCoeff() - 1e-6);
  EXPECT_LE(offset_free.metrics.max_tension, scenario.robot->tension_max().maxCoeff() + 1e-6);
  if (test::kShortLoops) return;

  // The wrench the nominal model misses at rest at the goal: the push, and the extra weight
  // m_extra·g acting at the CoM (a force down and its moment about the reference point).
  const double extra_mass = (scenario.plant->perturb->mass_scale - 1.0) * scenario.robot->mass();
  const Vector3 weight(0.0, 0.0, -extra_mass * scenario.robot->gravity());
  const Vector3 com_world =
      rotation_from_rpy(scenario.trajectory.goal.tail<3>()) * scenario.robot->com_platform();
  const Vector6 push = scenario.simulation.disturbances.at(0).wrench;
  Vector6 expected;
  expected << push.head<3>() + weight, com_world.cross(weight);
  EXPECT_LT((last.wrench - expected).cwiseAbs().maxCoeff(), 1.0)
      << "estimate " << last.wrench.transpose() << ", expected " << expected.transpose();

  Scenario paper_mpc = scenario;
  paper_mpc.mpc->offset_free = false;
  paper_mpc.mpc->estimator = control::MpcEstimator::none;
  paper_mpc.mpc->tension_reference = control::MpcTensionReference::zero;
  const SteadyError moved = steady(run_scenario(paper_mpc, "mpc"));
  const SteadyError kept = steady(offset_free);
  EXPECT_LE(kept.translation, 10e-6);
  EXPECT_LE(kept.translation, 0.1 * moved.translation);
  EXPECT_LE(kept.rotation, 0.1 * moved.rotation);

  Scenario penalty_on_tau = scenario;
  penalty_on_tau.mpc->tension_reference = control::MpcTensionReference::zero;
  const SteadyError ideal =
      steady(run_scenario(load_scenario(scenario_path("paper_disturbance")), "mpc"));
  const SteadyError offset_only = steady(run_scenario(penalty_on_tau, "mpc"));
  // Measured: ideal 63.7 µm / 42.8 µrad; offset-free with the penalty on τ 68.3 / 45.9 (the K_U
  // offset grows with the 7 % larger wrench the cables hold); the paper's MPC 43.2 / 31.8.
  std::printf(
      "steady e_trans: paper's MPC %.3g m, offset-free %.3g m (penalty on tau: %.3g m, "
      "ideal robot %.3g m)\n",
      moved.translation, kept.translation, offset_only.translation, ideal.translation);
  EXPECT_NEAR(offset_only.translation, ideal.translation, 0.12 * ideal.translation);
  EXPECT_NEAR(offset_only.rotation, ideal.rotation, 0.12 * ideal.rotation);
  EXPECT_GT(std::abs(moved.translation - ideal.translation), 0.2 * ideal.translation);
  EXPECT_GT(std::abs(moved.rotation - ideal.rotation), 0.2 * ideal.rotation);
}

}  // namespace
}  // namespace cdpr::io
