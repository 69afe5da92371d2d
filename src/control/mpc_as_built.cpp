#include "cdpr/control/mpc_as_built.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cdpr/analysis/cable_drum_modes.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"

namespace cdpr::control {

namespace {

// The rule's constants (docs/gains.md, "The as-built MPC", says where each comes from).
constexpr double kModeSeparation = 6.0;       // ω_c ≤ ω_mode / this
constexpr double kSamplingSeparation = 20.0;  // ω_c ≤ ω_sample / this (ω_sample = 2π/Δt)
constexpr double kDelaySeparation = 0.15;  // ω_c·(d + ½)·Δt ≤ this (phase lost to the delay)
constexpr double kMaxBandwidth_hz = 25.0;  // the paper's world does not need more
constexpr double kTensionRatePerMax = 60.0;  // max_tension_rate = this·τmax (the paper's 8e5/14e3)
constexpr double kForceRateOfWeight = 5.0e-2;      // force_rate = this·m·g  N/√s
constexpr double kObserverModeSeparation = 1.8;    // ω_o ≤ ω_mode / this
constexpr double kEstimateNoiseOfWeight = 0.0138;  // κ: ω_o ≤ √(κ·g/σ)
constexpr int kMaxHorizon = 20;                    // steps: the cost of a step grows as N²·m
constexpr double kExactSensorSigma = 1.0e-6;       // m, rad: an exact sensor still gets a σ

}  // namespace

MpcSettings as_built_mpc_settings(const model::RobotModel& robot, const PoseVector& start,
                                  const AsBuiltKnowledge& knowledge, double control_period,
                                  AsBuiltDerivation* derivation) {
  if (!(control_period > 0.0) || !std::isfinite(control_period))
    throw ArgumentError("as_built_mpc_settings: control period must be > 0");
  if (knowledge.delay_steps < 0)
    throw ArgumentError("as_built_mpc_settings: delay_steps must be >= 0");
  const model::PlatformPose pose = model::PlatformPose::from_vector(start);
  AsBuiltDerivation d;
  d.cable_drum_mode_hz = std::numeric_limits<double>::infinity();
  if (knowledge.has_winches) {
    analysis::WinchCableModel w{knowledge.winch.cable_stiffness, knowledge.winch.drum_radius,
                                knowledge.winch.inertia};
    d.cable_drum_mode_hz = analysis::cable_drum_modes(robot, pose, w).lowest_cable_drum_hz;
  }
  // Bandwidth: below the cable–drum mode, the sampling rate and the delay's phase.
  const double dt = control_period;
  const double omega_mode = 2.0 * std::numbers::pi * d.cable_drum_mode_hz;
  double omega = 2.0 * std::numbers::pi * kMaxBandwidth_hz;
  omega = std::min(omega, 2.0 * std::numbers::pi / dt / kSamplingSeparation);
  omega = std::min(omega, kDelaySeparation / ((knowledge.delay_steps + 0.5) * dt));
  omega = std::min(omega, omega_mode / kModeSeparation);
  d.bandwidth_hz = omega / (2.0 * std::numbers::pi);
  d.kp_translation = omega * omega;
  d.kd_translation = std::sqrt(2.0) * omega;

  MpcSettings s;
  // Weights: an LQR on the double integrator M·ë = f with cost q·e² + ρ·f² gives Kp = √(q/ρ)/M
  // (per unit mass), Kd = √(2·Kp). The cost on f is the tension penalty seen through the min-norm
  // tensions, ‖τ‖² = fᵀ(W·Wᵀ)⁻¹f: ρ = K_U/λ with λ the mean eigenvalue of W·Wᵀ's block. So
  // q = (Kp·M)²·K_U/λ per axis, with M the mass (translation) or the principal inertias (rotation).
  const model::CableState cables = model::cable_state(robot, pose);
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(robot, pose, terms);
  const Matrix6 gram = cables.wrench_matrix * cables.wrench_matrix.transpose();
  const double lambda_t = gram.topLeftCorner<3, 3>().trace() / 3.0;
  const double lambda_r = gram.bottomRightCorner<3, 3>().trace() / 3.0;
  const double inertia = terms.mass_matrix.bottomRightCorner<3, 3>().trace() / 3.0;
  s.weight_tension = 2.0e-5;
  const double kp = d.kp_translation;
  const double qt = std::pow(kp * robot.mass(), 2) * s.weight_tension / lambda_t;
  const double qr = std::pow(kp * inertia, 2) * s.weight_tension / lambda_r;
  s.weight_pose << qt, qt, qt, qr, qr, qr;
  s.weight_velocity.setZero();
  s.max_tension_rate = kTensionRatePerMax * robot.tension_max().maxCoeff();
  // Horizon: a quarter of the closed loop's period, at least 10 steps, at most kMaxHorizon.
  const double quarter = 0.25 * 2.0 * std::numbers::pi / omega;
  s.horizon = std::clamp(static_cast<int>(std::ceil(quarter / dt)), 10, kMaxHorizon);
  s.prediction_model = MpcPredictionModel::ltv;
  s.tension_reference = MpcTensionReference::dynamic;
  s.offset_free = true;
  s.estimator = MpcEstimator::kalman;
  MpcObserverSettings& o = s.observer;
  const bool exact = !(knowledge.position_noise > 0.0) && !(knowledge.orientation_noise > 0.0);
  o.position_noise = knowledge.position_noise > 0.0 ? knowledge.position_noise : kExactSensorSigma;
  o.orientation_noise =
      knowledge.orientation_noise > 0.0 ? knowledge.orientation_noise : kExactSensorSigma;
  // The disturbance's random walk: a gust of a few % of the weight within ~0.1 s, whatever the
  // robot (force_rate ∝ m·g); the sensor's σ then sets how fast the (optimal) filter follows it.
  // On winches the filter must stay below the cable–drum mode: for M·ẍ = d, ḋ = white(q), the
  // position measured with noise density R = σ²·Δt, the steady filter's poles sit at
  // ω_o = (q/(M²·R))^(1/6), so √q ≤ M·ω_max³·σ·√Δt with ω_max = ω_mode/kObserverModeSeparation,
  // and the twist is then estimated, not measured (the bound is for a pose measurement). An exact
  // sensor without winches also measures the twist (a small σ).
  o.velocity_noise = exact && !knowledge.has_winches ? 1.0e-4 : 0.0;
  o.force_rate = kForceRateOfWeight * robot.mass() * robot.gravity();
  o.moment_rate = o.force_rate * std::sqrt(inertia / robot.mass());
  double omega_observer =
      std::pow(o.force_rate * o.force_rate /
                   (robot.mass() * robot.mass() * o.position_noise * o.position_noise * dt),
               1.0 / 6.0);
  // The estimate's noise: the steady filter's d̂ moves by ≈ 2·M·ω_o²·σ; kept below ≈ 2.8 % of the
  // weight (ω_o ≤ √(κ·g/σ)), a noisier sensor gets a slower filter. κ = 0.0138 leaves the
  // filter of a 10 µm sensor as the weight rule makes it (115 rad/s) and gives a 100 µm one
  // 37 rad/s (force_rate ≈ 157 N/√s on the stand-in; measured: 490 N/√s there lets soft cables
  // oscillate, 150 does not, docs/mpc.md "Robustness"). Only for a pose measurement.
  if (!(o.velocity_noise > 0.0)) {
    const double omega_noise =
        std::sqrt(kEstimateNoiseOfWeight * robot.gravity() / o.position_noise);
    const double omega_noise_r =
        std::sqrt(kEstimateNoiseOfWeight * robot.gravity() / o.orientation_noise);
    o.force_rate = std::min(
        o.force_rate, robot.mass() * std::pow(omega_noise, 3) * o.position_noise * std::sqrt(dt));
    o.moment_rate = std::min(
        o.moment_rate, inertia * std::pow(omega_noise_r, 3) * o.orientation_noise * std::sqrt(dt));
    omega_observer = std::min(omega_observer, omega_noise);
  }
  if (knowledge.has_winches) {
    const double omega_max = omega_mode / kObserverModeSeparation;
    const double cube = omega_max * omega_max * omega_max;
    o.force_rate = std::min(o.force_rate, robot.mass() * cube * o.position_noise * std::sqrt(dt));
    o.moment_rate = std::min(o.moment_rate, inertia * cube * o.orientation_noise * std::sqrt(dt));
    omega_observer = std::min(omega_observer, omega_max);
  }
  d.observer_bandwidth_hz = omega_observer / (2.0 * std::numbers::pi);
  o.initial_force_sigma = 0.1 * robot.mass() * robot.gravity();
  o.initial_moment_sigma = o.initial_force_sigma * std::sqrt(inertia / robot.mass());
  o.delay_steps = knowledge.delay_steps;
  if (knowledge.has_winches) {
    s.drive.enabled = true;
    s.drive.winch = knowledge.winch;
  }
  if (derivation) *derivation = d;
  return s;
}

}  // namespace cdpr::control
