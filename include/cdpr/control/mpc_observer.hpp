#pragma once
//! State estimator and disturbance observer of the MPC (docs/mpc.md, "Estimator and offset-free
//! MPC"): a Kalman filter on the MPC's own discrete model, augmented with a constant external
//! wrench d,
//!
//!   [y; d]⁺ = [A  Bd; 0  I]·[y; d] + [B; 0]·τ + [v; 0] + w,     z = [x (+ ẋ)] + n
//!
//! y = [p; rpy; ṗ; ω] (12), d = [f; μ] (world frame at the reference point, N and N·m, the sign of
//! sim disturbances: M·ẍ + C·ẋ = W·τ + g + d). d is a random walk (integrating disturbance
//! model), so a constant push or a constant model error (a heavier platform: its extra weight)
//! ends up in d̂ and not in the state. The measurement is the pose; optionally also the twist.
//! The filter then replaces the noisy filtered-difference velocity of a real sensor by the
//! model's.
//!
//! One tick: discretise at the last estimate (the MPC's Discretizer: A, B, v, Bd), predict with
//! the tension applied over the last period, one Riccati step (time-varying gain: A and B change
//! with the state), correct with the measurement. 18 states: a few 18×18 products per tick.
//! Allocates nothing after construction.
#include <vector>

#include "cdpr/control/controller.hpp"
#include "cdpr/control/mpc_prediction.hpp"

namespace cdpr::control {

inline constexpr int kObserverStateSize = 18;  //!< [y; d]
using ObserverState = Eigen::Matrix<double, 18, 1>;
using ObserverMatrix = Eigen::Matrix<double, 18, 18>;

//! Noise model of the filter. Every σ is a standard deviation in SI units; the filter's gain
//! depends only on their ratios. What they cost: docs/mpc.md and docs/performance.md.
struct MpcObserverSettings {
  //! σ of the measured position, per coordinate, m (the sensor's; > 0).
  double position_noise = 1.0e-5;
  //! σ of the measured orientation, per axis of the world-frame rotation error, rad (> 0).
  double orientation_noise = 1.0e-5;
  //! σ of the measured twist (m/s, rad/s). 0 (default): the twist is not measured, the filter
  //! estimates it from the poses (a filtered-difference velocity is coloured and late; it is
  //! better left out). > 0: the twist is measured with this σ (an exact sensor: a small value).
  double velocity_noise = 0.0;
  //! σ of the white acceleration the model does not know, held over a period (m/s², rad/s²):
  //! what the prediction of the velocity is trusted to. Larger: faster, noisier velocity.
  double acceleration_noise = 1.0e-3;
  //! Random-walk intensity of the disturbance force, N/√s (the σ of its change over 1 s).
  //! Larger: d̂ follows a changing push faster, and takes in more measurement noise.
  double force_rate = 2.0e3;
  //! The same for the disturbance moment, N·m/√s.
  double moment_rate = 2.0e3;
  //! σ of the initial estimate (reset()): velocity (m/s, rad/s) and disturbance (N, N·m); the
  //! initial pose is the measured one, with the measurement's σ.
  double initial_velocity_sigma = 1.0e-3;
  double initial_force_sigma = 1.0e2;
  double initial_moment_sigma = 1.0e2;
  //! Periods between a measurement and the tension computed from it (the loop's `delay_steps`,
  //! >= 0). With d > 0 the filter runs at the measurement's instant and its estimate is carried
  //! over the d periods since with the tensions already sent (a Smith predictor inside the
  //! filter); 0 (default): the filter as before.
  int delay_steps = 0;

  //! Throws cdpr::ArgumentError naming the field: position/orientation noise must be finite and
  //! > 0, the others finite and ≥ 0 (initial σ > 0), delay_steps in [0, 100].
  void validate() const;
};

//! The filter's noise model scaled to a robot, for every value a scenario does not set
//! (docs/gains.md, "Kalman filter defaults"). With W = m·g the platform's weight (N) and L the
//! largest distance of an attachment point from the platform's reference point (m), each rounded
//! to one significant digit as a person would write it:
//!   force_rate = 0.2·W N/√s, moment_rate = 0.2·W·L N·m/√s,
//!   initial_force_sigma = 0.01·W N, initial_moment_sigma = 0.01·W·L N·m.
//! The other fields keep the struct's defaults (the measurement σ too: docs/gains.md says why the
//! sensor's own σ is not taken). On the paper's 1000 kg stand-in this is exactly the struct's
//! defaults (2000, 2000, 100, 100).
MpcObserverSettings observer_settings_for(const model::RobotModel& model);

//! `value` > 0 rounded to one significant digit (1962 → 2000, 0.981 → 1); 0 stays 0.
double round_to_one_digit(double value);

class MpcObserver {
 public:
  //! Keeps a reference to `model` (it must outlive the observer); `time_step` is the control
  //! period (s). Throws cdpr::ArgumentError for bad settings or a non-positive period.
  MpcObserver(const model::RobotModel& model, const MpcObserverSettings& settings,
              double time_step);

  //! Starts at the measured state (its twist too), d̂ = `disturbance` (N, N·m), with the initial
  //! covariance of the settings.
  void reset(const PlatformState& measured, const Vector6& disturbance = Vector6::Zero());

  //! One control period: discretise at the current estimate, predict with `applied_tensions`
  //! (N, the tension held over the period that just ended), correct with `measured`.
  void update(const PlatformState& measured, const VectorX& applied_tensions);

  //! The two halves of update(), with the model given (tests, other models).
  void predict(const DiscreteModel& model, const VectorX& applied_tensions);
  void correct(const PlatformState& measured);

  //! ŷ = [p; rpy; ṗ; ω] at the instant of the last measurement (delay_steps periods ago).
  const MpcState& state() const { return state_; }
  const Vector6& disturbance() const { return disturbance_; }  //!< d̂ = [f; μ], N and N·m
  //! ŷ as a PlatformState (rotation from the estimated angles; no encoders), carried to now:
  //! state() propagated over delay_steps periods with the tensions sent since.
  const PlatformState& estimated_state() const { return estimate_; }
  const ObserverMatrix& covariance() const { return covariance_; }  //!< P of [y; d]
  const MpcObserverSettings& settings() const { return settings_; }

 private:
  template <int Rows>
  void correct_with(const Eigen::Matrix<double, Rows, 1>& innovation,
                    const Eigen::Matrix<double, Rows, Rows>& noise);
  void refresh_estimate();
  //! estimate_ ← state_ carried over the delay with the commands in the ring.
  void propagate_over_delay();

  MpcObserverSettings settings_;
  double time_step_;
  Discretizer discretizer_;
  DiscreteModel model_;
  MpcState state_ = MpcState::Zero();
  Vector6 disturbance_ = Vector6::Zero();
  ObserverMatrix covariance_ = ObserverMatrix::Zero();
  ObserverMatrix transition_ = ObserverMatrix::Identity();  //!< [A Bd; 0 I] (scratch)
  ObserverMatrix scratch_ = ObserverMatrix::Zero();
  PlatformState estimate_;
  //! The last delay_steps + 1 tensions sent (N), oldest at ring_head_ (preallocated).
  std::vector<VectorX> command_ring_;
  int ring_head_ = 0;
  bool ring_filled_ = false;
  DiscreteModel carry_model_;  //!< scratch of propagate_over_delay()
  MpcState carried_ = MpcState::Zero();
};

}  // namespace cdpr::control
