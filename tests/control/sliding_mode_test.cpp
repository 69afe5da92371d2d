// Sliding-mode control (paper eqs. 4–5): the sliding surface on SO(3), the boundary layer of
// sat(), each term of the wrench, then the closed loop on the paper's disturbance scenario.
#include "cdpr/control/sliding_mode.hpp"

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

struct StepOutput {
  Vector6 wrench, surface;
  VectorX tensions;
  ControlDiagnostics diagnostics;
};

StepOutput one_step(SlidingModeController& controller, const trajectory::Trajectory& reference,
                    double t, const model::PlatformPose& pose, const TwistVector& twist) {
  const PlatformState state = make_state(pose, twist);
  controller.reset(t, state, reference);
  StepOutput out;
  out.tensions = VectorX::Zero(8);
  controller.step(t, state, reference, out.tensions, out.diagnostics);
  out.wrench = controller.last_wrench();
  out.surface = controller.last_sliding_surface();
  return out;
}

TEST(SlidingMode, OnTheReferenceTheWrenchIsTheComputedTorqueFeedForward) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  SlidingModeController controller(model, test::paper_smc_gains(), 1e-3);
  const double t = 1.3;
  const trajectory::TrajectorySample desired = reference.sample(t);
  const model::PlatformPose pose{desired.pose.head<3>(), desired.rotation};
  const StepOutput out = one_step(controller, reference, t, pose, desired.velocity);
  EXPECT_TRUE(test::matrices_near(out.surface, Vector6::Zero(), 1e-12));
  model::DynamicsTerms terms;
  model::compute_dynamics(*model, pose, desired.velocity, terms);
  const Vector6 expected =
      terms.mass_matrix * desired.acceleration + terms.coriolis_wrench - terms.gravity_wrench;
  EXPECT_TRUE(test::matrices_near(out.wrench, expected, 1e-9, true));
  EXPECT_EQ(out.diagnostics.tension_case, tension::TensionCase::exact);
  EXPECT_FALSE(out.diagnostics.clipped);
}

TEST(SlidingMode, SurfaceUsesTheRotationVectorOfRdRt) {
  // R = exp(−φ₀)·R_d gives R_d·Rᵀ = exp(φ₀): the rotational error is φ₀ (world frame), even for
  // an error far outside the small-angle range, and at rest s = e.
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = test::static_paper_reference();
  SlidingModeController controller(model, test::paper_smc_gains(), 1e-3);
  const model::PlatformPose rest = model::PlatformPose::from_vector(test::paper_trajectory().start);
  const Vector3 phi0(0.3, -0.5, 0.8);
  const Vector3 dp(1e-3, -2e-3, 3e-3);
  const model::PlatformPose pose{rest.position_world - dp,
                                 rotation_from_vector(-phi0) * rest.rotation};
  const StepOutput out = one_step(controller, reference, 0.0, pose, TwistVector::Zero());
  EXPECT_TRUE(test::matrices_near(Vector3(out.surface.head<3>()), dp, 1e-12));
  EXPECT_TRUE(test::matrices_near(Vector3(out.surface.tail<3>()), phi0, 1e-12));
}

TEST(SlidingMode, WrenchTermsInsideAndOutsideTheBoundaryLayer) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = test::static_paper_reference();
  SlidingModeGains gains = test::paper_smc_gains();
  gains.ce << 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3;  // distinct per axis, so mix-ups show
  gains.cd << 30, 31, 32, 33, 34, 35;
  gains.q << 40, 41, 42, 43, 44, 45;
  gains.k << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  SlidingModeController controller(model, gains, 1e-3);
  const model::PlatformPose rest = model::PlatformPose::from_vector(test::paper_trajectory().start);
  model::DynamicsTerms terms;

  // Position error e inside Δ_t (and a rotation error inside Δ_r) plus a twist v:
  // ė = −v, s = e − C_e·v, f = M·(−C_d·v + K·s/Δ + Q·s) + C(x, v)·0 − g.
  Vector6 e;
  e << 2e-4, -1e-4, 1.5e-4, 0.1, -0.2, 0.05;
  TwistVector v;
  v << 0.01, 0.02, -0.01, 0.03, -0.02, 0.01;
  const model::PlatformPose pose{rest.position_world - e.head<3>(),
                                 rotation_from_vector(-e.tail<3>()) * rest.rotation};
  const StepOutput out = one_step(controller, reference, 0.0, pose, v);
  const Vector6 s = e - gains.ce.cwiseProduct(v);
  ASSERT_TRUE((s.head<3>().array().abs() <= gains.boundary_translation).all());
  ASSERT_TRUE((s.tail<3>().array().abs() <= gains.boundary_rotation).all());
  Vector6 width;
  width << Vector3::Constant(gains.boundary_translation),
      Vector3::Constant(gains.boundary_rotation);
  model::compute_dynamics(*model, pose, v, terms);
  const Vector6 accel = -gains.cd.cwiseProduct(v) + gains.k.cwiseProduct(s.cwiseQuotient(width)) +
                        gains.q.cwiseProduct(s);
  EXPECT_TRUE(test::matrices_near(out.surface, s, 1e-12));
  EXPECT_TRUE(test::matrices_near(
      out.wrench, Vector6(terms.mass_matrix * accel - terms.gravity_wrench), 1e-9, true));

  // Outside the layer sat() is the sign: K enters at full size with the sign of s.
  Vector6 big;
  big << 5e-3, -4e-3, 3e-3, 0.0, 0.0, 0.0;
  const model::PlatformPose far{rest.position_world - big.head<3>(), rest.rotation};
  const StepOutput out_far = one_step(controller, reference, 0.0, far, TwistVector::Zero());
  Vector6 sign;
  sign << 1.0, -1.0, 1.0, 0.0, 0.0, 0.0;
  model::compute_dynamics(*model, far, TwistVector::Zero(), terms);
  const Vector6 accel_far = gains.k.cwiseProduct(sign) + gains.q.cwiseProduct(big);
  EXPECT_TRUE(test::matrices_near(
      out_far.wrench, Vector6(terms.mass_matrix * accel_far - terms.gravity_wrench), 1e-9, true));
}

TEST(SlidingMode, RejectsNegativeGains) {
  SlidingModeGains gains = test::paper_smc_gains();
  gains.boundary_rotation = -1.0;
  EXPECT_THROW(SlidingModeController(test::standin_robot(), gains, 1e-3), ArgumentError);
  EXPECT_THROW(SlidingModeController(nullptr, test::paper_smc_gains(), 1e-3), ArgumentError);
}

TEST(SlidingMode, AnInitialPushDecays) {
  // Per axis ë + (C_d + Q·C_e)·ė + Q·e + K·sat(s) = 0: for rotation (s inside Δ_r) the slow pole
  // is ≈ −1.15 s⁻¹, so 6 s leave ≈ 0.1 % of the push; translation (K/Δ_t = 333 s⁻²) is faster.
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = test::static_paper_reference(6.0);
  SlidingModeController controller(model, test::paper_smc_gains(), 1e-3);
  const model::PlatformPose rest = model::PlatformPose::from_vector(test::paper_trajectory().start);
  Vector6 delta;
  delta << 5e-3, -3e-3, 4e-3, 3e-3, -2e-3, 4e-3;
  TwistVector push;
  push << 0.01, -0.006, 0.008, 0.006, -0.004, 0.008;
  const model::PlatformPose start{rest.position_world + delta.head<3>(),
                                  rotation_from_vector(delta.tail<3>()) * rest.rotation};
  const test::LoopErrors errors =
      test::run_loop_from(*model, controller, reference, start, push, test::loop_seconds(6.0, 1.0));
  if (!test::kShortLoops) {
    EXPECT_LT(errors.translation.back(), 0.01 * errors.translation.front());
    EXPECT_LT(errors.rotation.back(), 0.01 * errors.rotation.front());
  }
  for (const VectorX& tau : errors.tensions) {
    EXPECT_GE(tau.minCoeff(), 100.0);
    EXPECT_LE(tau.maxCoeff(), 14000.0);
  }
}

TEST(SlidingMode, PaperScenarioTracksAndRejectsTheGust) {
  const auto model = test::standin_robot();
  SlidingModeController controller(model, test::paper_smc_gains(), 1e-3);
  test::expect_tracks_and_rejects_the_paper_gust(*model, controller, "SMC");
}

}  // namespace
}  // namespace cdpr::control
