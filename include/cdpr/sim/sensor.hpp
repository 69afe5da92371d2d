#pragma once
//! The sensing stage: the true plant state → what the controller measures.
//!
//! ExactSensor is today's loop: the exact pose and twist. NoisySensor is what a motion-capture or
//! laser-tracker loop gives: white Gaussian noise on each position coordinate (σ_p, m) and on each
//! axis of the orientation (R_meas = exp(n̂)·R, n ~ N(0, σ_r²·I), rad), and velocities that are
//! *estimated*, not read: the backward difference of successive measured poses (position
//! difference / T and log(R_k·R_{k−1}ᵀ) / T), low-pass filtered at a cut-off f_c,
//!
//!   v̂_k = v̂_{k−1} + α·(Δx_k / T − v̂_{k−1}),   α = 1 − exp(−2π·f_c·T),
//!
//! starting from v̂ = 0 (the run starts at rest). Both pass the winch encoders on as they are.
#include <random>

#include "cdpr/control/controller.hpp"
#include "cdpr/sim/plant.hpp"

namespace cdpr::sim {

class Sensor {
 public:
  virtual ~Sensor() = default;
  //! First measurement, at the start of the run (sizes `out`).
  virtual void reset(double t0, const Plant& plant, control::PlatformState& out) = 0;
  //! The measurement at time t; allocates nothing after reset().
  virtual void measure(double t, const Plant& plant, control::PlatformState& out) = 0;
};

class ExactSensor final : public Sensor {
 public:
  void reset(double t0, const Plant& plant, control::PlatformState& out) override;
  void measure(double t, const Plant& plant, control::PlatformState& out) override;
};

//! What the controllers measure (`plant.sensing.source`).
enum class MeasurementSource {
  pose,      //!< the pose (a tracker): NoisySensor
  encoders,  //!< only the cable lengths, the pose by forward kinematics: EncoderSensor
};

struct SensingSettings {
  double position_noise = 0.0;     //!< σ_p, m
  double orientation_noise = 0.0;  //!< σ_r, rad
  double velocity_cutoff = 50.0;   //!< f_c of the velocity estimator, Hz
  MeasurementSource source = MeasurementSource::pose;
  double length_noise = 0.0;  //!< σ_l of each encoder length, m (source encoders)
};

//! One step of the filtered-difference velocity estimate both measured-pose sensors use: the
//! twist [ṗ; ω_world] by differencing `now` against `previous` over `period` (s), low-passed with
//! gain `alpha` into `estimate`; `previous` becomes `now`. Returns the new estimate.
const TwistVector& filtered_difference_step(const model::PlatformPose& now,
                                            model::PlatformPose& previous, TwistVector& estimate,
                                            double period, double alpha);

class NoisySensor final : public Sensor {
 public:
  //! `control_period` T (s); `generator`: this stage's share of the run's seed. Throws
  //! ArgumentError on negative noise or a non-positive period or cut-off.
  NoisySensor(const SensingSettings& settings, double control_period, std::mt19937_64 generator);
  void reset(double t0, const Plant& plant, control::PlatformState& out) override;
  void measure(double t, const Plant& plant, control::PlatformState& out) override;

  double filter_gain() const { return alpha_; }  //!< α above

 private:
  void noisy_pose(const Plant& plant, model::PlatformPose& pose);

  SensingSettings settings_;
  double period_, alpha_;
  std::mt19937_64 generator_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  model::PlatformPose previous_;
  TwistVector estimate_ = TwistVector::Zero();
};

}  // namespace cdpr::sim
