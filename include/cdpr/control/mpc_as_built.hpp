#pragma once
//! `controllers.mpc.profile: as_built` (docs/gains.md, "The as-built MPC"): MPC settings derived
//! from the robot file, what the controllers know of the actuators and sensors (nominal values, a
//! datasheet) and the loop's delay, with no hand-tuning.
#include <optional>

#include "cdpr/control/mpc.hpp"

namespace cdpr::control {

//! What the controllers know of the robot as built.
struct AsBuiltKnowledge {
  bool has_winches = false;        //!< elastic cables on winches (`plant.winches`)
  WinchDriveModel winch;           //!< their nominal values (with has_winches)
  double position_noise = 0.0;     //!< σ of the pose sensor, m (0: exact)
  double orientation_noise = 0.0;  //!< rad (0: exact)
  int delay_steps = 0;             //!< periods between a measurement and its tension
};

//! The numbers the rule chose (for the pre-flight summary and docs).
struct AsBuiltDerivation {
  double cable_drum_mode_hz = 0.0;  //!< lowest cable–drum mode at the start pose (inf: no winches)
  double bandwidth_hz = 0.0;        //!< ω_c/2π of the outer loop
  double observer_bandwidth_hz = 0.0;  //!< ω_o/2π of the Kalman filter's disturbance estimate
  double kp_translation = 0.0;         //!< s⁻², the PD the weights act like (translation)
  double kd_translation = 0.0;         //!< s⁻¹
};

//! The as-built settings at the start pose `start` (m, rad). `control_period` in s.
MpcSettings as_built_mpc_settings(const model::RobotModel& robot, const PoseVector& start,
                                  const AsBuiltKnowledge& knowledge, double control_period,
                                  AsBuiltDerivation* derivation = nullptr);

}  // namespace cdpr::control
