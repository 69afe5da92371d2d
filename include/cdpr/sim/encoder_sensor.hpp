#pragma once
//! `plant.sensing.source: encoders`: the controllers get no pose measurement, only the cable
//! lengths the winch encoders give, and the pose is estimated from them by forward kinematics
//! (docs/kinematics.md, "Encoder sensing").
//!
//! What the encoder measures: incremental drum angles, homed at the start of the run, where the
//! platform rests at a known pose (the trajectory's start, as a real robot homes on a fixture).
//! The measured length of cable i is
//!
//!   L_i = L_home,i + Δ_i + n_i,   n_i ~ N(0, σ_l²),
//!
//! L_home the controllers' model length (+ length_offset) at the homing pose and Δ_i the change
//! since then: the drum pay-out on a plant with winches, the change of the true geometric length
//! on a rigid plant. With elastic cables the pay-out is of unstretched cable, so the sensor
//! compensates the stretch with the nominal EA (what the controllers know) and the static tensions
//! (min-norm, holding the platform's weight, the controllers' model) at the last estimated pose:
//!
//!   L_i = (u_home,i + Δ_i)·(1 + τ_i/EA_i),   u_home,i = L_home,i / (1 + τ_home,i/EA_i).
//!
//! Not the commanded tension: a measurement that depends on this period's command closes a loop
//! through the controller's derivative term (kd·l/(EA·T) ≫ 1 on the paper's gains) and diverges.
//!
//! The pose is the forward kinematics of those lengths on the controllers' model, warm-started
//! from the last estimate; the twist is the filtered backward difference of the estimated poses,
//! exactly NoisySensor's estimator. Allocates nothing after reset().
#include <random>

#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/forward_kinematics.hpp"
#include "cdpr/sim/sensor.hpp"
#include "cdpr/tension/tension_distribution.hpp"

namespace cdpr::sim {

class EncoderSensor final : public Sensor {
 public:
  //! `controllers_model`: the robot the controllers (and so the FK) know; kept by reference.
  //! `nominal_stiffness`: EA per cable (N) when the plant's cables are elastic, else empty.
  //! Throws ArgumentError on a negative noise, a non-positive period or cut-off, or a stiffness
  //! vector of the wrong size.
  EncoderSensor(const model::RobotModel& controllers_model, const SensingSettings& settings,
                double control_period, std::mt19937_64 generator, VectorX nominal_stiffness = {});

  void reset(double t0, const Plant& plant, control::PlatformState& out) override;
  void measure(double t, const Plant& plant, control::PlatformState& out) override;

  const VectorX& measured_lengths() const { return lengths_; }  //!< L, m, of the last measure
  const model::ForwardKinematicsResult& last_solve() const { return *last_; }
  long long fk_failures() const { return fk_failures_; }  //!< solves that did not converge

 private:
  //! L from the plant's drums (or true lengths) into lengths_; `last`: the last estimate.
  void measure_lengths(const Plant& plant, const model::PlatformPose& last);
  void static_tensions(const model::PlatformPose& pose);  //!< into tensions_
  void estimate(control::PlatformState& out);

  const model::RobotModel& model_;
  SensingSettings settings_;
  double period_, alpha_;
  std::mt19937_64 generator_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  model::ForwardKinematics fk_;
  VectorX stiffness_;              //!< nominal EA, N (empty: rigid)
  tension::TensionDistributor distributor_;
  model::CableState nominal_cables_;  //!< the controllers' model at the last estimate
  model::DynamicsTerms terms_;
  VectorX home_lengths_;           //!< L_home, m
  VectorX home_unstretched_;       //!< u_home, m (elastic)
  VectorX true_home_lengths_;      //!< the true robot's lengths at home (rigid plant), m
  VectorX tensions_;               //!< static tensions at the last estimate, N
  VectorX lengths_;                //!< L, m
  model::CableState true_cables_;  //!< workspace for the true robot's lengths
  const model::ForwardKinematicsResult* last_ = nullptr;
  model::PlatformPose previous_;
  TwistVector estimate_ = TwistVector::Zero();
  long long fk_failures_ = 0;
};

}  // namespace cdpr::sim
