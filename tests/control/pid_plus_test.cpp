// PID+ (paper eq. 3): each term of the wrench checked on its own against the formula with an
// independent derivative (dl/dx = −Wᵀ by finite differences), then the closed loop on the paper's
// disturbance scenario.
#include "cdpr/control/pid_plus.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/record.hpp"
#include "cdpr/sim/simulation.hpp"
#include "control/paper_gust_check.hpp"
#include "sim/paper_setup.hpp"
#include "support/matrix_compare.hpp"
#include "support/short_loops.hpp"

namespace cdpr::control {
namespace {

constexpr double kPeriod = 1e-3;

// Displaces a pose by δ = [δp; δφ] (δφ a world-frame rotation vector, like ω).
model::PlatformPose displaced(const model::PlatformPose& pose, const Vector6& delta) {
  return {pose.position_world + delta.head<3>(),
          rotation_from_vector(delta.tail<3>()) * pose.rotation};
}

Vector6 first_step_wrench(PidPlusController& controller, const trajectory::Trajectory& reference,
                          double t, const model::PlatformPose& pose, const TwistVector& twist,
                          VectorX& tensions) {
  const PlatformState state = make_state(pose, twist);
  controller.reset(t, state, reference);
  ControlDiagnostics diagnostics;
  controller.step(t, state, reference, tensions, diagnostics);
  return controller.last_wrench();
}

TEST(PidPlus, OnTheReferenceTheWrenchIsTheComputedTorqueFeedForward) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  PidPlusController controller(model, test::paper_pid_plus_gains(8), kPeriod);
  const double t = 0.5;  // accelerating and moving
  const trajectory::TrajectorySample desired = reference.sample(t);
  ASSERT_GT(desired.acceleration.head<3>().norm(), 0.05);
  const model::PlatformPose pose{desired.pose.head<3>(), desired.rotation};
  VectorX tensions(8);
  const Vector6 wrench =
      first_step_wrench(controller, reference, t, pose, desired.velocity, tensions);

  model::DynamicsTerms terms;
  model::compute_dynamics(*model, pose, desired.velocity, terms);
  const Vector6 expected =
      terms.mass_matrix * desired.acceleration + terms.coriolis_wrench - terms.gravity_wrench;
  EXPECT_TRUE(test::matrices_near(wrench, expected, 1e-9, true));
  // The tensions realise it (exact case) within the limits.
  const model::CableState cables = model::cable_state(*model, pose);
  EXPECT_TRUE(test::matrices_near(cables.wrench_matrix * tensions, expected, 1e-6, true));
  EXPECT_GE(tensions.minCoeff(), 100.0);
  EXPECT_LE(tensions.maxCoeff(), 14000.0);
}

TEST(PidPlus, ProportionalTermRestoresAndMatchesTheLengthJacobian) {
  // f + g(x) = W·K_p·(l(x) − l_d) ≈ −W·K_p·Wᵀ·δx for a small displacement δx from a static
  // reference, and δxᵀ(f + g) < 0: the pose error is pushed back, whatever its direction.
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = test::static_paper_reference();
  PidPlusGains gains = test::paper_pid_plus_gains(8);
  gains.kp << 70000, 72000, 69000, 75000, 71000, 68000, 73000, 74000;  // distinct per cable
  gains.kd.setZero();
  PidPlusController controller(model, gains, kPeriod);
  const model::PlatformPose rest = model::PlatformPose::from_vector(test::paper_trajectory().start);
  const Matrix6X W = model::cable_state(*model, rest).wrench_matrix;
  const Matrix6 stiffness = W * gains.kp.asDiagonal() * W.transpose();
  VectorX tensions(8);
  for (int axis = 0; axis < 6; ++axis) {
    const double size = 1e-5;
    const Vector6 delta = size * Vector6::Unit(axis);
    const model::PlatformPose pose = displaced(rest, delta);
    const Vector6 wrench =
        first_step_wrench(controller, reference, 0.0, pose, TwistVector::Zero(), tensions);
    model::DynamicsTerms terms;
    model::compute_mass_and_gravity(*model, pose, terms);
    const Vector6 feedback = wrench + terms.gravity_wrench;
    const Vector6 linear = -stiffness * delta;
    EXPECT_TRUE(test::matrices_near(feedback, linear, 1e-4 * linear.norm())) << "axis " << axis;
    EXPECT_LT(delta.dot(feedback), 0.0) << "axis " << axis;
  }
}

TEST(PidPlus, DerivativeTermDampsTheLengthRates) {
  // At the reference pose with a twist v and a static reference: f = −g + W·K_d·(−Wᵀ·v) exactly.
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = test::static_paper_reference();
  PidPlusGains gains = test::paper_pid_plus_gains(8);
  gains.kd << 1000, 2000, 3000, 4000, 5000, 6000, 7000, 8000;
  PidPlusController controller(model, gains, kPeriod);
  const model::PlatformPose rest = model::PlatformPose::from_vector(test::paper_trajectory().start);
  TwistVector twist;
  twist << 0.01, -0.02, 0.015, 0.003, -0.004, 0.002;
  VectorX tensions(8);
  const Vector6 wrench = first_step_wrench(controller, reference, 0.0, rest, twist, tensions);
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(*model, rest, terms);
  const Matrix6X W = model::cable_state(*model, rest).wrench_matrix;
  const Vector6 expected =
      -terms.gravity_wrench - W * gains.kd.asDiagonal() * W.transpose() * twist;
  EXPECT_TRUE(test::matrices_near(wrench, expected, 1e-9, true));
  EXPECT_LT(twist.dot(wrench + terms.gravity_wrench), 0.0);  // it opposes the motion
}

TEST(PidPlus, IntegralIsTheRectangleRuleOverPreviousPeriods) {
  // Held at one displaced pose, step n sees ∫e = n·T·e (the first step sees 0), so
  // f_n − f_0 = n·T·W·K_i·e; reset() clears it.
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = test::static_paper_reference();
  PidPlusController controller(model, test::paper_pid_plus_gains(8), kPeriod);
  const model::PlatformPose rest = model::PlatformPose::from_vector(test::paper_trajectory().start);
  Vector6 delta;
  delta << 2e-3, -1e-3, 1.5e-3, 1e-3, 0.0, -2e-3;
  const model::PlatformPose pose = displaced(rest, delta);
  const PlatformState state = make_state(pose, TwistVector::Zero());
  const model::CableState cables = model::cable_state(*model, pose);
  const model::CableState cables_ref = model::cable_state(*model, rest);
  const VectorX error = cables.lengths - cables_ref.lengths;

  VectorX tensions(8);
  ControlDiagnostics diagnostics;
  controller.reset(0.0, state, reference);
  controller.step(0.0, state, reference, tensions, diagnostics);
  const Vector6 f0 = controller.last_wrench();
  for (int n = 1; n <= 5; ++n) {
    controller.step(n * kPeriod, state, reference, tensions, diagnostics);
    const Vector6 expected = n * kPeriod * cables.wrench_matrix * (71400.0 * error);
    EXPECT_TRUE(test::matrices_near(Vector6(controller.last_wrench() - f0), expected,
                                    1e-6 * expected.norm()));
  }
  controller.reset(0.0, state, reference);
  controller.step(0.0, state, reference, tensions, diagnostics);
  EXPECT_TRUE(test::matrices_near(controller.last_wrench(), f0, 1e-9, true));
}

TEST(PidPlus, RejectsGainsOfTheWrongSize) {
  const auto model = test::standin_robot();
  PidPlusGains gains = test::paper_pid_plus_gains(7);
  EXPECT_THROW(PidPlusController(model, gains, kPeriod), ArgumentError);
  EXPECT_THROW(PidPlusController(model, test::paper_pid_plus_gains(8), 0.0), ArgumentError);
  EXPECT_THROW(PidPlusController(nullptr, test::paper_pid_plus_gains(8), kPeriod), ArgumentError);
}

TEST(PidPlus, AnInitialPushDecays) {
  // Start 5 mm and 5 mrad off a static reference, moving away from it: the error must fall.
  // With K_p = K_i = K_d = k·I the Cartesian loop is M·s³ + k·WWᵀ·(s² + s + 1) = 0: for large k
  // two poles sit near s² + s + 1 = 0 (time constant 2 s, lightly oscillatory — the slow,
  // oscillatory settling the paper reports), so 12 s leave e^−6 ≈ 0.25 % of the push.
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = test::static_paper_reference(12.0);
  PidPlusController controller(model, test::paper_pid_plus_gains(8), kPeriod);
  const model::PlatformPose rest = model::PlatformPose::from_vector(test::paper_trajectory().start);
  Vector6 delta;
  delta << 5e-3, -3e-3, 4e-3, 3e-3, -2e-3, 4e-3;
  TwistVector push;
  push << 0.01, -0.006, 0.008, 0.006, -0.004, 0.008;  // along δ: moving further away
  const test::LoopErrors errors = test::run_loop_from(
      *model, controller, reference, displaced(rest, delta), push, test::loop_seconds(12.0, 1.0));
  const double initial = errors.translation.front();
  EXPECT_NEAR(initial, delta.head<3>().norm(), 1e-12);
  if (!test::kShortLoops) {
    EXPECT_LT(errors.translation.back(), 0.01 * initial);
    EXPECT_LT(errors.rotation.back(), 0.01 * errors.rotation.front());
  }
  for (const VectorX& tau : errors.tensions) {
    EXPECT_GE(tau.minCoeff(), 100.0);
    EXPECT_LE(tau.maxCoeff(), 14000.0);
  }
}

TEST(PidPlus, PaperScenarioTracksAndRejectsTheGust) {
  const auto model = test::standin_robot();
  PidPlusController controller(model, test::paper_pid_plus_gains(8), kPeriod);
  const test::PaperGustRun run =
      test::expect_tracks_and_rejects_the_paper_gust(*model, controller, "PID+");
  // With the paper's gains on the 1000 kg platform the distribution never falls back.
  for (const ControlDiagnostics& d : run.result.record.diagnostics)
    EXPECT_EQ(d.tension_case, tension::TensionCase::exact);
}

}  // namespace
}  // namespace cdpr::control
