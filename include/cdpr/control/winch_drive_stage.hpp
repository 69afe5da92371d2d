#pragma once
//! The inner loop of the as-built MPC (docs/mpc.md, "The MPC as built"): from the tensions the
//! MPC wants to the tension command the winch drives turn into motor torque (u = r·command), by
//! the winch model's inverse with the nominal values the controller knows (a datasheet):
//!
//!   command_i = τ_i − (J/r²)·l̈_ref,i + f(θ̇_i)/r − b·ė_i
//!
//! − (J/r²)·l̈_ref: the drum's inertia along the reference (paying out faster needs less torque);
//! f(θ̇)/r: the drum's viscous friction on the measured drum rate and its Coulomb friction with a
//! smooth sign whose slope the sampled loop tolerates (wider than the plant's, so the net friction
//! stays dissipative near rest); −b·ė: a damper between drum and platform on the cable's stretch
//! rate ė = l̇(x̂, ẋ̂) − q̇ (q̇ the encoders' paid-out rate), which damps the cable–drum mode and is
//! zero when the tension is steady (Khosravi & Taghirad's corrective term on the elongation rate).
//! Allocates nothing after construction.
#include "cdpr/control/controller.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/trajectory/trajectory.hpp"

namespace cdpr::control {

//! What the controller knows of its winches (nominal; `plant.cables` and `plant.winches`).
struct WinchDriveModel {
  VectorX cable_stiffness;         //!< EA per cable, N
  double drum_radius = 0.05;       //!< r, m
  double inertia = 0.01;           //!< J, kg·m²
  double viscous_friction = 0.0;   //!< N·m·s/rad
  double coulomb_friction = 0.0;   //!< N·m
  double coulomb_velocity = 0.01;  //!< the datasheet's smoothing of the Coulomb sign, rad/s
};

struct WinchDriveSettings {
  //! Off (default): the tensions are sent as they are (the paper's MPC).
  bool enabled = false;
  WinchDriveModel winch;
  //! Damping ratio of the drum on its cable that the stretch-rate damper targets (0: no damper).
  double damping_ratio = 0.5;
  bool inertia_feedforward = true;
  bool friction_feedforward = true;
};

class WinchDriveStage {
 public:
  //! Throws cdpr::ArgumentError for a stiffness vector of the wrong size or bad winch values.
  WinchDriveStage(const model::RobotModel& model, WinchDriveSettings settings,
                  double control_period);

  //! `tensions`: what the MPC wants (N); `measured`: its encoders; `estimate`: the pose and twist
  //! the MPC used (for l̇). Writes the tension command (N, clipped into the limits).
  void command(double t, const PlatformState& measured, const PlatformState& estimate,
               const trajectory::Trajectory& reference, const VectorX& tensions, VectorX& command);

  //! b of the damper, N·s/m, per cable at the last command.
  const VectorX& damper() const { return damper_; }
  //! The Coulomb sign's smoothing rate the stage uses, rad/s.
  double coulomb_smoothing() const { return coulomb_smoothing_; }

 private:
  const model::RobotModel& model_;
  WinchDriveSettings settings_;
  double dt_;
  double reflected_mass_;     //!< J/r², kg
  double coulomb_smoothing_;  //!< rad/s
  model::CableState cables_, before_, after_;
  VectorX rates_, rates_before_, rates_after_, damper_;
};

}  // namespace cdpr::control
