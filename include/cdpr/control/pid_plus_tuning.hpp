#pragma once
//! PID+ gains that scale with the robot: given as the wanted response of the linearised closed
//! loop (natural frequency, damping ratio) and converted with the robot's M and W at a pose.
//!
//! With the feed-forward cancelling the dynamics and e_j ≈ −Wᵀδx, scalar gains k·I_m give
//!   M·δẍ = −W Wᵀ·(k_p δx + k_d δẋ + k_i ∫δx),
//! which splits into modes along the generalised eigenvectors of W Wᵀ v = λ M v. A mode λ has
//! the characteristic polynomial s³ + λk_d s² + λk_p s + λk_i. The gains put the softest mode
//! (λ_min) at the wanted ω_n and ζ:
//!   k_p = ω_n²/λ_min,  k_d = 2ζω_n/λ_min,  k_i = r·ω_n·k_p  (r = integral_ratio),
//! and every stiffer mode is faster and stays stable in continuous time (Routh: λk_d·λk_p > λk_i
//! ⇔ 2ζ > r at λ_min, and the left side grows with λ). The sampled loop adds one limit: the
//! fastest pole, of the stiffest mode λ_max, must stay below 2/T (T the control period), or the
//! tensions computed once per period overshoot it every step and bang between τmin and τmax.
//! That pole is ω_n·c(ζ, λ_max/λ_min), linear in ω_n. docs/gains.md explains how to choose.
#include "cdpr/control/pid_plus.hpp"
#include "cdpr/model/pose.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::control {

struct PidPlusResponse {
  double natural_frequency = 0.0;  //!< ω_n of the softest mode, rad/s (> 0)
  double damping_ratio = 1.0;      //!< ζ of that mode (> 0)
  double integral_ratio = 0.1;     //!< r: k_i = r·ω_n·k_p, in [0, 2ζ) for stability
};

//! λ_min, the smallest generalised eigenvalue of (W Wᵀ, M) at the pose: the acceleration per
//! unit of joint gain of the platform's softest direction (1/kg in translation, 1/(kg·m²) in
//! rotation). Throws ArgumentError if a cable has zero length there.
double softest_mode_eigenvalue(const model::RobotModel& model, const model::PlatformPose& pose);

//! The largest |s| over the PD poles s² + λk_d s + λk_p = 0 of every mode λ (1/s), for gains the
//! same on every cable (the first entry of each is used). The sampled loop needs it below 2/T.
double fastest_pole(const model::RobotModel& model, const model::PlatformPose& pose,
                    const PidPlusGains& gains);

//! The gains of the header's rule at `pose`, the same for every cable. Throws ArgumentError for
//! a response outside its documented ranges.
PidPlusGains pid_plus_gains_for_response(const model::RobotModel& model,
                                         const model::PlatformPose& pose,
                                         const PidPlusResponse& response);

}  // namespace cdpr::control
