// MpcController::step allocates nothing after reset(): the counting allocator of
// support/allocation_counter.hpp sees every heap allocation.
#include <gtest/gtest.h>

#include "cdpr/control/mpc.hpp"
#include "cdpr/control/mpc_as_built.hpp"
#include "cdpr/control/mpc_prediction.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/rate_limited_solver.hpp"
#include "control/mpc_test_support.hpp"
#include "support/allocation_counter.hpp"

namespace cdpr::control {
namespace {

using MpcAllocation = test::AllocationTest;

TEST_F(MpcAllocation, CountingSeesEigenAllocations) {
  EXPECT_GE(test::allocations_during([] {
              volatile double sink = 0.0;
              VectorX v = VectorX::Constant(1000, 1.0);
              sink = v.sum();  // keeps the allocation
              (void)sink;
            }),
            1);
}

TEST_F(MpcAllocation, StepAllocatesNothingAfterReset) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcController mpc(robot, MpcSettings{}, 1e-3);
  test::RigidState plant;
  plant.position = ref.sample(0.0).pose.head<3>();
  plant.position.z() -= 0.01;  // off the reference: constraints become active on the way
  mpc.reset(0.0, test::to_platform_state(plant), ref);
  VectorX tau(8);
  ControlDiagnostics diag;
  long total = 0;
  for (int k = 0; k < 100; ++k) {
    const PlatformState s = test::to_platform_state(plant);
    total += test::allocations_during([&] { mpc.step(k * 1e-3, s, ref, tau, diag); });
    test::rk4_step(*robot, plant, tau, Vector6::Zero(), 1e-3);
  }
  // qp::DenseSolver::solve() is part of step(); the test below tells the two apart.
  EXPECT_EQ(total, 0);
  // The failure paths too: infeasible rate rows (no plan, then with a plan).
  VectorX far = VectorX::Constant(8, 20000.0);
  mpc.set_previous_tensions(far);
  const PlatformState s = test::to_platform_state(plant);
  EXPECT_EQ(test::allocations_during([&] { mpc.step(0.1, s, ref, tau, diag); }), 0);
  EXPECT_NE(diag.qp_status, qp::Status::solved);
}

TEST_F(MpcAllocation, TheAsBuiltStepAllocatesNothingAfterReset) {
  // profile: as_built on winches with two periods of delay: the dynamic tension reference, the
  // offset-free delay-aware Kalman filter (its command ring and carried estimate) and the winch
  // drive stage (its encoders, l̈ along the reference, friction, damper).
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  AsBuiltKnowledge knowledge;
  knowledge.has_winches = true;
  knowledge.winch.cable_stiffness = VectorX::Constant(8, 2e6);
  knowledge.winch.viscous_friction = 0.05;
  knowledge.winch.coulomb_friction = 0.5;
  knowledge.position_noise = knowledge.orientation_noise = 1e-5;
  knowledge.delay_steps = 2;
  MpcController mpc(robot, as_built_mpc_settings(*robot, ref.sample(0.0).pose, knowledge, 1e-3),
                    1e-3);
  test::RigidState plant;
  plant.position = ref.sample(1.0).pose.head<3>();
  plant.twist = ref.sample(1.0).velocity;
  PlatformState s = test::to_platform_state(plant);
  s.cable_length_changes = VectorX::Zero(8);
  s.cable_length_change_rates = VectorX::Constant(8, 0.01);
  mpc.reset(1.0, s, ref);
  VectorX tau(8);
  ControlDiagnostics diag;
  long total = 0;
  for (int k = 0; k < 100; ++k) {
    const PlatformState p = test::to_platform_state(plant);
    s.pose = p.pose;
    s.pose_vector = p.pose_vector;
    s.twist = p.twist;
    total += test::allocations_during([&] { mpc.step(1.0 + k * 1e-3, s, ref, tau, diag); });
    test::rk4_step(*robot, plant, tau, Vector6::Zero(), 1e-3);
  }
  EXPECT_EQ(total, 0);
  EXPECT_EQ(diag.qp_status, qp::Status::solved);
}

TEST_F(MpcAllocation, TheVariantsStepAllocatesNothingAfterReset) {
  // LTV prediction, the static tension reference, the rate weight and a disturbance wrench: the
  // per-stage cache, the time-varying condensing and the extra cost terms, on a moving reference
  // (a stage enters the horizon every step) and after a jump in time (all stages recomputed).
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcSettings settings;
  settings.prediction_model = MpcPredictionModel::ltv;
  settings.tension_reference = MpcTensionReference::static_pose;
  settings.weight_tension_rate = 1e-8;
  MpcController mpc(robot, settings, 1e-3);
  test::RigidState plant;
  plant.position = ref.sample(1.0).pose.head<3>();
  plant.position.z() -= 0.01;
  plant.twist = ref.sample(1.0).velocity;
  mpc.reset(1.0, test::to_platform_state(plant), ref);
  mpc.set_disturbance_wrench((Vector6() << 55, 55, 550, 0, 0, 0).finished());
  VectorX tau(8);
  ControlDiagnostics diag;
  long total = 0;
  for (int k = 0; k < 100; ++k) {
    const PlatformState s = test::to_platform_state(plant);
    total += test::allocations_during([&] { mpc.step(1.0 + k * 1e-3, s, ref, tau, diag); });
    test::rk4_step(*robot, plant, tau, Vector6::Zero(), 1e-3);
  }
  EXPECT_EQ(total, 0);
  EXPECT_EQ(mpc.last_timing().stages_computed, 1);
  const PlatformState s = test::to_platform_state(plant);
  EXPECT_EQ(test::allocations_during([&] { mpc.step(3.0, s, ref, tau, diag); }), 0);
  EXPECT_EQ(mpc.last_timing().stages_computed, settings.horizon);
}

// The offset-free MPC with its Kalman filter (pose and twist measured, so both correction paths
// run), with the static tension reference that holds the estimated wrench (its re-solved
// distributions): the observer's tick allocates nothing either.
TEST_F(MpcAllocation, OffsetFreeStepWithTheObserverAllocatesNothing) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  for (const double velocity_noise : {0.0, 1e-3}) {
    MpcSettings settings;
    settings.estimator = MpcEstimator::kalman;
    settings.offset_free = true;
    settings.tension_reference = MpcTensionReference::static_pose;
    settings.observer.velocity_noise = velocity_noise;
    MpcController mpc(robot, settings, 1e-3);
    test::RigidState plant;
    plant.position = ref.sample(0.0).pose.head<3>();
    mpc.reset(0.0, test::to_platform_state(plant), ref);
    Vector6 push;
    push << 100.0, 0.0, -200.0, 0.0, 0.0, 0.0;
    VectorX tau(8);
    ControlDiagnostics diag;
    long total = 0;
    for (int k = 0; k < 50; ++k) {
      const PlatformState s = test::to_platform_state(plant);
      total += test::allocations_during([&] { mpc.step(k * 1e-3, s, ref, tau, diag); });
      test::rk4_step(*robot, plant, tau, push, 1e-3);
    }
    EXPECT_EQ(total, 0) << "velocity_noise " << velocity_noise;
  }
}

TEST_F(MpcAllocation, BuildingTheQpAllocatesNothing) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  Discretizer discretizer(*robot, 1e-3);
  DiscreteModel dm = discretizer.make_model();
  CondensedPrediction prediction(8, 20);
  const PlatformState s = test::state_at(ref.sample(1.0).pose, ref.sample(1.0).velocity);
  MatrixX H(160, 160);
  VectorX g(160), free(240), forced(240), U = VectorX::Constant(160, 1000.0);
  const MpcState weights = MpcState::Ones();
  EXPECT_EQ(test::allocations_during([&] { discretizer.discretize(s, dm); }), 0);
  EXPECT_EQ(test::allocations_during([&] { prediction.update(dm); }), 0);
  EXPECT_EQ(test::allocations_during([&] { prediction.free_response(mpc_state(s), free); }), 0);
  EXPECT_EQ(test::allocations_during([&] { prediction.forced_response(U, forced); }), 0);
  EXPECT_EQ(test::allocations_during([&] { prediction.hessian(weights, 1.0, H); }), 0);
  EXPECT_EQ(test::allocations_during([&] { prediction.gradient(weights, free, g); }), 0);
}

TEST_F(MpcAllocation, TheQpSolveAllocatesNothing) {
  // Isolates the solver inside step(): the MPC's own QP, solved again cold and warm.
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcController mpc(robot, MpcSettings{}, 1e-3);
  const PlatformState s = test::state_at(ref.sample(1.0).pose, ref.sample(1.0).velocity);
  mpc.reset(1.0, s, ref);
  VectorX tau(8);
  ControlDiagnostics diag;
  mpc.step(1.0, s, ref, tau, diag);
  const qp::Problem problem = mpc.last_problem();
  qp::DenseSolver solver(160, 160, 0);
  qp::Result result;
  solver.solve(problem, result);
  const qp::ActiveSet guess = solver.active_set();
  EXPECT_EQ(test::allocations_during([&] { solver.solve(problem, result); }), 0)
      << "qp::DenseSolver::solve";
  EXPECT_EQ(test::allocations_during([&] { solver.solve(problem, guess, result); }), 0)
      << "qp::DenseSolver::solve (warm)";
}

TEST_F(MpcAllocation, TheRateLimitedSolveAllocatesNothing) {
  // The default solver of step(), alone: cold, hot (shifted), from a guess, at the iteration
  // cap, and on an infeasible problem. (This program is the one that counts malloc, so the QP
  // layer's solver is checked here too.)
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcController mpc(robot, MpcSettings{}, 1e-3);
  PoseVector pose = ref.sample(1.0).pose;
  pose[2] -= 0.01;  // off the reference: bounds and rate rows bind
  const PlatformState s = test::state_at(pose, TwistVector::Zero());
  mpc.reset(1.0, s, ref);
  VectorX tau(8);
  ControlDiagnostics diag;
  mpc.step(1.0, s, ref, tau, diag);
  const qp::Problem problem = mpc.last_problem();
  qp::RateLimitedSolver solver(20, 8);
  qp::Result result;
  solver.solve(problem, result);
  ASSERT_EQ(result.status, qp::Status::solved);
  ASSERT_GT(result.iterations, 3);
  const qp::ActiveSet guess = solver.active_set();
  const VectorX x = result.x;
  EXPECT_EQ(test::allocations_during([&] { solver.solve(problem, result); }), 0) << "cold";
  EXPECT_EQ(test::allocations_during([&] { solver.solve_shifted(problem, result); }), 0)
      << "shifted";
  EXPECT_EQ(test::allocations_during([&] { solver.solve(problem, x, guess, result); }), 0)
      << "guess";
  solver.settings().max_iterations = 2;
  EXPECT_EQ(test::allocations_during([&] { solver.solve(problem, result); }), 0) << "capped";
  EXPECT_EQ(result.status, qp::Status::iteration_limit);
  qp::Problem infeasible = problem;
  infeasible.lA(0) = 20000.0;
  infeasible.uA(0) = 20001.0;
  EXPECT_EQ(test::allocations_during([&] { solver.solve(infeasible, result); }), 0) << "infeasible";
  EXPECT_EQ(result.status, qp::Status::infeasible);
}

}  // namespace
}  // namespace cdpr::control
