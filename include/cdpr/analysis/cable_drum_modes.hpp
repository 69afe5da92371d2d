#pragma once
//! The vibration modes of the platform on elastic cables wound by winches, linearised at a pose
//! (docs/mpc.md, "The MPC as built").
//!
//! Coordinates: the platform's displacement δx = [δp; δφ] (m, rad, world frame, the twist's
//! convention) and each drum's paid-out cable length δq_i (m, + = paid out). Kinetic energy
//! ½·δẋᵀ·M(x)·δẋ + ½·Σ (J/r²)·δq̇_i² (J/r² the drum's inertia reflected to the cable, kg); elastic
//! energy ½·Σ k_i·δe_i² with k_i = EA_i/l_i (N/m) and the stretch δe = −Wᵀ·δx − δq. The natural
//! frequencies solve K·v = ω²·M_total·v (gravity's and the tensions' geometric stiffness are left
//! out: they are ≈ τ/l ≈ 1e3 N/m against EA/l ≈ 1e5–1e6 N/m). A mode whose kinetic energy is mostly
//! in the drums is a cable–drum mode: the drum's mass bouncing on its own cable.
#include "cdpr/model/pose.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::analysis {

struct WinchCableModel {
  VectorX cable_stiffness;    //!< EA per cable, N
  double drum_radius = 0.0;   //!< r, m
  double drum_inertia = 0.0;  //!< J, kg·m² (motor + drum, at the drum)
};

struct CableDrumModes {
  VectorX frequencies_hz;  //!< all 6 + m undamped natural frequencies, ascending, Hz
  //! Per frequency: the share of the mode's kinetic energy in the drums (0 … 1).
  VectorX drum_energy_share;
  //! The frequencies whose drum share is > 1/2, ascending, Hz: the cable–drum modes.
  VectorX cable_drum_hz;
  //! The lowest of them (Hz; +inf when there is none).
  double lowest_cable_drum_hz = 0.0;
};

//! Throws cdpr::ArgumentError for a stiffness vector of the wrong size or non-positive values, a
//! non-positive radius or inertia.
CableDrumModes cable_drum_modes(const model::RobotModel& robot, const model::PlatformPose& pose,
                                const WinchCableModel& winches);

}  // namespace cdpr::analysis
