// The pieces of the as-built MPC (docs/mpc.md, "The MPC as built"): the delay-aware Kalman filter
// against an explicit d-step propagation, the dynamic tension reference against the inverse
// dynamics computed here, the winch drive stage against the winch model written out, and the
// cable–drum modes against the analytic drum-on-a-spring frequency.
#include "cdpr/control/mpc_as_built.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "cdpr/analysis/cable_drum_modes.hpp"
#include "cdpr/control/mpc.hpp"
#include "cdpr/control/mpc_observer.hpp"
#include "cdpr/control/winch_drive_stage.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "control/mpc_test_support.hpp"
#include "sim/paper_setup.hpp"

namespace cdpr::control {
namespace {

constexpr double kPeriod = 1e-3;

VectorX static_tensions(const model::RobotModel& robot, const PlatformState& state) {
  const model::CableState cables = model::cable_state(robot, state.pose);
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(robot, state.pose, terms);
  tension::TensionDistributor distributor(robot);
  VectorX tau(robot.num_cables());
  distributor.solve(cables.wrench_matrix, -terms.gravity_wrench, tau);
  return tau;
}

MpcState next_state(const model::RobotModel& robot, const MpcState& y, const Vector6& d,
                    const VectorX& tau) {
  Discretizer discretizer(robot, kPeriod, EulerPropagation::rate_map);
  DiscreteModel model = discretizer.make_model();
  PlatformState s = test::state_at(y.head<6>(), y.tail<6>());
  discretizer.discretize(s, model);
  MpcState next = model.A * y + model.B * tau + model.v + model.Bd * d;
  for (int a = 3; a < 6; ++a) next(a) = wrap_angle(next(a));
  return next;
}

// With delay_steps = d the filter's own state is the estimate at the measurement's instant, and
// the estimate it hands the MPC is that state carried over the d periods since with the tensions
// sent in them (here: written out, one discretised step after the other).
TEST(MpcAsBuilt, TheDelayAwareFilterCarriesItsStateOverTheDelayWithTheTensionsSent) {
  const auto robot = test::standin_robot();
  const PlatformState start = test::state_at(test::paper_trajectory().start, TwistVector::Zero());
  const VectorX holding = static_tensions(*robot, start);
  for (int delay : {1, 3}) {
    MpcObserverSettings settings;
    settings.delay_steps = delay;
    MpcObserver observer(*robot, settings, kPeriod);
    observer.reset(start);
    std::mt19937_64 generator(7);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<VectorX> sent;
    MpcState truth = mpc_state(start);
    for (int k = 0; k < 30; ++k) {
      VectorX tau = holding;
      for (Eigen::Index i = 0; i < tau.size(); ++i) tau[i] += 50.0 * normal(generator);
      sent.push_back(tau);
      truth = next_state(*robot, truth, Vector6::Zero(), tau);
      observer.update(test::state_at(truth.head<6>(), TwistVector::Zero()), tau);
      if (static_cast<int>(sent.size()) <= delay) continue;
      MpcState carried = observer.state();
      for (int j = delay; j >= 1; --j)
        carried = next_state(*robot, carried, observer.disturbance(),
                             sent[sent.size() - static_cast<std::size_t>(j)]);
      const PlatformState& estimate = observer.estimated_state();
      EXPECT_LT((estimate.pose_vector - carried.head<6>()).cwiseAbs().maxCoeff(), 1e-12)
          << "delay " << delay << ", step " << k;
      EXPECT_LT((estimate.twist - carried.tail<6>()).cwiseAbs().maxCoeff(), 1e-9)
          << "delay " << delay << ", step " << k;
    }
  }
}

// Under one period of delay the carried estimate is closer to the state of now than the filter's
// own (the measurement's instant) — what the Smith step is for.
TEST(MpcAsBuilt, UnderDelayTheCarriedEstimateTracksTheStateOfNow) {
  const auto robot = test::standin_robot();
  const PlatformState start = test::state_at(test::paper_trajectory().start, TwistVector::Zero());
  const VectorX holding = static_tensions(*robot, start);
  const int delay = 2;
  MpcObserverSettings settings;
  settings.delay_steps = delay;
  settings.velocity_noise = 1e-4;
  MpcObserver observer(*robot, settings, kPeriod);
  observer.reset(start);
  std::vector<MpcState> history{mpc_state(start)};
  double carried_error = 0.0, stale_error = 0.0;
  for (int k = 0; k < 200; ++k) {
    VectorX tau = holding;
    tau[0] += 400.0 * std::sin(0.05 * k);  // a push that accelerates the platform
    history.push_back(next_state(*robot, history.back(), Vector6::Zero(), tau));
    const MpcState& measured =
        history[history.size() - 1 - std::min<std::size_t>(delay, history.size() - 1)];
    observer.update(test::state_at(measured.head<6>(), measured.tail<6>()), tau);
    if (k < 50) continue;
    carried_error = std::max(
        carried_error, (observer.estimated_state().pose_vector - history.back().head<6>()).norm());
    stale_error =
        std::max(stale_error, (observer.state().head<6>() - history.back().head<6>()).norm());
  }
  EXPECT_LT(carried_error, 0.2 * stale_error);
}

// tension_reference: dynamic. With K_U·‖τ − τ_ref‖² the gradient g moves by −2·K_U·τ_ref against
// the paper's K_U·‖τ‖²: recover τ_ref per stage and check that it makes the inverse dynamics
// along the reference, W·τ_ref = M·ẍ_d + C·ẋ_d − g at t + (k+1)·Δt (computed here from the model).
TEST(MpcAsBuilt, TheDynamicReferenceTensionsMakeTheInverseDynamicsAlongTheReference) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  const double t = 0.7;  // accelerating
  const trajectory::TrajectorySample now = reference.sample(t);
  const PlatformState state = test::state_at(now.pose, now.velocity);
  MpcSettings base;
  base.horizon = 10;
  MpcSettings dynamic = base;
  dynamic.tension_reference = MpcTensionReference::dynamic;
  MpcController paper(robot, base, kPeriod), with_reference(robot, dynamic, kPeriod);
  VectorX out;
  ControlDiagnostics diagnostics;
  paper.reset(t - kPeriod, state, reference);
  with_reference.reset(t - kPeriod, state, reference);
  paper.step(t, state, reference, out, diagnostics);
  with_reference.step(t, state, reference, out, diagnostics);
  const int m = robot->num_cables();
  const VectorX tau_ref =
      (paper.last_problem().g - with_reference.last_problem().g) / (2.0 * base.weight_tension);
  double largest_acceleration_share = 0.0;
  for (int k = 0; k < base.horizon; ++k) {
    const trajectory::TrajectorySample s = reference.sample(t + (k + 1) * kPeriod);
    const model::PlatformPose pose{s.pose.head<3>(), s.rotation};
    model::DynamicsTerms terms;
    model::compute_dynamics(*robot, pose, s.velocity, terms);
    const Vector6 needed =
        terms.mass_matrix * s.acceleration + terms.coriolis_wrench - terms.gravity_wrench;
    const model::CableState cables = model::cable_state(*robot, pose);
    const Vector6 made = cables.wrench_matrix * tau_ref.segment(k * m, m);
    EXPECT_LT((made - needed).norm(), 1e-6 * needed.norm()) << "stage " << k;
    largest_acceleration_share = std::max(
        largest_acceleration_share, (terms.mass_matrix * s.acceleration).norm() / needed.norm());
  }
  EXPECT_GT(largest_acceleration_share, 1e-3);  // the reference accelerates: not the static case
}

// The drive stage is the winch model's inverse: on a drum turning at a known rate, along a
// reference that accelerates the cables, command − τ = −(J/r²)·l̈_ref + f(θ̇)/r − b·ė, each term
// written out here (l̈_ref by central differences of the cable lengths).
TEST(MpcAsBuilt, TheDriveStageIsTheWinchModelsInverse) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  WinchDriveSettings settings;
  settings.winch.cable_stiffness = VectorX::Constant(robot->num_cables(), 2e6);
  settings.winch.viscous_friction = 0.05;
  settings.winch.coulomb_friction = 0.5;
  WinchDriveStage stage(*robot, settings, kPeriod);
  const double t = 0.7;
  const trajectory::TrajectorySample now = reference.sample(t);
  PlatformState measured = test::state_at(now.pose, now.velocity);
  const int m = robot->num_cables();
  measured.cable_length_changes = VectorX::Zero(m);
  measured.cable_length_change_rates = VectorX::LinSpaced(m, -0.2, 0.2);
  const VectorX tau = VectorX::Constant(m, 3000.0);
  VectorX command;
  stage.command(t, measured, measured, reference, tau, command);
  const auto lengths = [&](double time) {
    const trajectory::TrajectorySample s = reference.sample(time);
    return model::cable_state(*robot, {s.pose.head<3>(), s.rotation}).lengths;
  };
  const double h = 1e-4;
  const WinchDriveModel& w = settings.winch;
  const double r = w.drum_radius, reflected = w.inertia / (r * r);
  const model::CableState cables = model::cable_state(*robot, measured.pose);
  VectorX length_rates;
  model::cable_length_rates(cables, measured.twist, length_rates);
  for (int i = 0; i < m; ++i) {
    const double t_mid = t + 0.5 * kPeriod;
    const double accel =
        (lengths(t_mid + h)[i] - 2.0 * lengths(t_mid)[i] + lengths(t_mid - h)[i]) / (h * h);
    const double rate = -measured.cable_length_change_rates[i] / r;
    const double friction = w.viscous_friction * rate +
                            w.coulomb_friction * std::tanh(rate / stage.coulomb_smoothing());
    const double stretch_rate = length_rates[i] - measured.cable_length_change_rates[i];
    const double expected =
        tau[i] - reflected * accel + friction / r - stage.damper()[i] * stretch_rate;
    EXPECT_NEAR(command[i], expected, 1e-3 * std::abs(reflected * accel) + 1e-6) << "cable " << i;
  }
  // The damper targets ζ = 0.5 on the drum's reflected mass against its cable, b = 2ζ·√(k·J/r²).
  const double k0 = 2e6 / cables.lengths[0];
  EXPECT_NEAR(stage.damper()[0], std::min(std::sqrt(k0 * reflected), 0.5 * reflected / kPeriod),
              1e-9 * stage.damper()[0]);
}

// A platform far heavier than the drums leaves each drum bouncing on its own cable:
// ω_i → √(EA/l_i / (J/r²)).
TEST(MpcAsBuilt, OnAHeavyPlatformTheCableDrumModesAreTheDrumsOnTheirCables) {
  const auto robot = test::standin_robot();  // 1000 kg against 4 kg drums
  const model::PlatformPose pose = model::PlatformPose::from_vector(test::paper_trajectory().start);
  analysis::WinchCableModel winches{VectorX::Constant(robot->num_cables(), 2e6), 0.05, 0.01};
  const analysis::CableDrumModes modes = analysis::cable_drum_modes(*robot, pose, winches);
  ASSERT_EQ(modes.frequencies_hz.size(), 6 + robot->num_cables());
  ASSERT_EQ(modes.cable_drum_hz.size(), robot->num_cables());
  std::vector<double> alone;
  const VectorX lengths = model::cable_state(*robot, pose).lengths;
  for (int i = 0; i < robot->num_cables(); ++i)
    alone.push_back(std::sqrt(2e6 / lengths[i] / 4.0) / (2.0 * std::numbers::pi));
  std::sort(alone.begin(), alone.end());
  for (int i = 0; i < robot->num_cables(); ++i)
    EXPECT_NEAR(modes.cable_drum_hz[i], alone[static_cast<std::size_t>(i)],
                0.35 * alone[static_cast<std::size_t>(i)]);
  // The platform coupling only stiffens them (the platform moves against the drum).
  EXPECT_GE(modes.lowest_cable_drum_hz, alone.front() * (1.0 - 1e-9));
  EXPECT_NEAR(modes.lowest_cable_drum_hz, 32.9, 1.0);  // the value docs/mpc.md quotes
}

// The profile's rule: the bandwidth stays below the cable–drum mode (÷ 6), the weights are the
// LQR back-computation of Kp = ω_c² for the mass, and no winches / no delay leave the 25 Hz cap.
TEST(MpcAsBuilt, TheProfileDerivesTheBandwidthFromTheModeAndTheWeightsFromTheBandwidth) {
  const auto robot = test::standin_robot();
  const PoseVector start = test::paper_trajectory().start;
  AsBuiltDerivation ideal, winch;
  const MpcSettings s0 = as_built_mpc_settings(*robot, start, AsBuiltKnowledge{}, kPeriod, &ideal);
  EXPECT_NEAR(ideal.bandwidth_hz, 25.0, 1e-9);
  EXPECT_FALSE(s0.drive.enabled);
  AsBuiltKnowledge knowledge;
  knowledge.has_winches = true;
  knowledge.winch =
      WinchDriveModel{VectorX::Constant(robot->num_cables(), 2e6), 0.05, 0.01, 0.05, 0.5, 0.01};
  knowledge.delay_steps = 1;
  const MpcSettings s1 = as_built_mpc_settings(*robot, start, knowledge, kPeriod, &winch);
  EXPECT_NEAR(winch.bandwidth_hz, winch.cable_drum_mode_hz / 6.0, 1e-9);
  EXPECT_TRUE(s1.drive.enabled);
  EXPECT_EQ(s1.observer.delay_steps, 1);
  EXPECT_EQ(s1.tension_reference, MpcTensionReference::dynamic);
  // q/ρ = (Kp·M)²/λ-scaled: the ratio of the two profiles' pose weights is (Kp ratio)².
  EXPECT_NEAR(s0.weight_pose[0] / s1.weight_pose[0],
              std::pow(ideal.kp_translation / winch.kp_translation, 2),
              1e-9 * s0.weight_pose[0] / s1.weight_pose[0]);
  EXPECT_NEAR(winch.kp_translation, std::pow(2.0 * std::numbers::pi * winch.bandwidth_hz, 2), 1e-9);
  // A sensor 10× noisier gets a slower filter: its disturbance estimate's noise, ≈ 2·M·ω_o²·σ,
  // stays at the same share of the weight (ω_o ∝ σ^(-1/2)).
  AsBuiltKnowledge noisy = knowledge;
  noisy.position_noise = noisy.orientation_noise = 1e-4;
  knowledge.position_noise = knowledge.orientation_noise = 1e-5;
  AsBuiltDerivation quiet_rule, noisy_rule;
  (void)as_built_mpc_settings(*robot, start, knowledge, kPeriod, &quiet_rule);
  (void)as_built_mpc_settings(*robot, start, noisy, kPeriod, &noisy_rule);
  EXPECT_LT(noisy_rule.observer_bandwidth_hz, 0.5 * quiet_rule.observer_bandwidth_hz);
  const double omega = 2.0 * std::numbers::pi * noisy_rule.observer_bandwidth_hz;
  EXPECT_NEAR(2.0 * omega * omega * 1e-4, 2.0 * 0.0138 * robot->gravity(), 1e-6);
}

}  // namespace
}  // namespace cdpr::control
