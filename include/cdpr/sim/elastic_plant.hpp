#pragma once
//! The robot as built: the platform of eq. (1) hung on elastic unilateral cables, each wound by a
//! winch. The input of advance() is the motor torque on each drum (N·m, from sim::WinchDrive).
//!
//! Cable i: l0_i = L_i − r·θ_i is its unstretched free length (L_i set at set_state, θ_i the drum
//! angle, + winds in), l_i = |A_i − B_i| its length. It pulls on the platform with
//!
//!   T_i = max(0, EA_i·(l_i − l0_i)/l0_i + (D/l0_i)·(l̇_i − l̇0_i))   when l_i > l0_i, else 0,
//!
//! a spring of stiffness EA/l0 with strain-rate damping D (N·s); it never pushes.
//! Winch i:  J·θ̈_i = u_i − r·T_drum,i − b·θ̇_i − τ_c·tanh(θ̇_i/ω_c),
//! with T_drum = T_s·(1 + T_s/(2·EA)) + T_damping: the spring part is the generalised force
//! −∂U/∂l0 of the strain energy U = EA·(l − l0)²/(2·l0), so the cable stores and returns exactly
//! what the drum and the platform put in (the energy balance of tests/sim/elastic_plant_test.cpp);
//! the factor differs from 1 by T/(2·EA), below 0.4 % at 14 kN on EA = 2e6 N. Coulomb friction is
//! smoothed over ω_c (a true sign() has no derivative for RK4).
//!
//! Integration: RKMK4 on R³ × SO(3) × R⁶ × R^2m (the rigid plant's scheme, plus the drums), with
//! at least as many sub-steps as asked and as many as the fastest mode needs: ω_max·h ≤ 0.5 with
//! ω_max² = k_max·r²/J + Σk_i·(1/m + ρ²/I_min) (a Gershgorin bound on the cable–drum and
//! cable–platform modes, k = EA/l0, ρ the largest attachment distance from the CoM), and λ·h ≤ 1
//! for the damping and friction rates λ (docs/plant.md).
//!
//! Sagging cables (mass_per_length > 0 for some cable, docs/geometry.md): cable i is then an
//! elastic catenary (model/catenary.hpp) of unstrained length l0_i from its fixed end to B_i,
//! solved quasi-statically at every evaluation of the dynamics (warm-started Newton, at most
//! kCatenaryIterations steps). It pulls the platform with its end force, T_att = tension at the
//! attachment plus the damping term above, along its tangent there (not along the chord); the drum
//! feels T_anc·(1 + T_anc/(2·EA)) + damping, T_anc the tension at the anchor end. The damping acts,
//! as for the straight cable, on the chord's stretch rate while the chord is longer than l0. With
//! every mass_per_length 0 none of this runs: the straight code path is today's, bit for bit.
#include <vector>

#include "cdpr/model/catenary.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/plant.hpp"
#include "cdpr/tension/tension_distribution.hpp"

namespace cdpr::sim {

struct CableSettings {
  VectorX stiffness;     //!< EA per cable, N
  double damping = 0.0;  //!< D, N·s: damping coefficient D/l0 (N·s/m) of a cable
  //! kg per unstrained metre, one per cable (≥ 0); empty or all 0: straight massless cables.
  VectorX mass_per_length = VectorX();
};

struct WinchSettings {
  double drum_radius = 0.05;       //!< r, m
  double inertia = 0.01;           //!< J, motor + drum at the drum, kg·m²
  double viscous_friction = 0.0;   //!< b, N·m·s/rad
  double coulomb_friction = 0.0;   //!< τ_c, N·m
  double max_torque = 1e30;        //!< the drive saturates there, N·m (sim::WinchDrive)
  double coulomb_velocity = 0.01;  //!< ω_c, rad/s, smoothing of the Coulomb friction
};

class ElasticPlant final : public Plant {
 public:
  //! Keeps a reference to `model` (it must outlive the plant). Throws ArgumentError on a
  //! stiffness vector of the wrong size or non-positive entries, or invalid winch numbers.
  ElasticPlant(const model::RobotModel& model, CableSettings cables, WinchSettings winches);

  const model::RobotModel& model() const override { return model_; }
  //! The state, drums at rest (θ = 0) and each cable stretched to the static min-norm tension
  //! that holds the true platform there (the tension distribution of eqs. 6–8, P = I).
  void set_state(const model::PlatformPose& pose, const TwistVector& twist) override;
  //! As set_state but with given cable tensions at rest (N, size m, ≥ 0).
  void set_state_with_tensions(const model::PlatformPose& pose, const TwistVector& twist,
                               const VectorX& tensions);
  const model::PlatformPose& pose() const override { return pose_; }
  const TwistVector& twist() const override { return twist_; }

  void advance(double t, double period, int substeps, const VectorX& motor_torques,
               const std::vector<Disturbance>& disturbances) override;
  int substeps_for(double period, int requested) const override;
  //! One RKMK4 step of length h (s), motor torques and external wrench held.
  void step(double h, const VectorX& motor_torques, const Vector6& external_wrench);

  bool state_is_finite() const override;
  const VectorX& cable_tensions() const override { return tensions_; }
  const VectorX& encoder_length_changes() const override { return encoder_changes_; }
  const VectorX& encoder_length_change_rates() const override { return encoder_rates_; }

  const VectorX& drum_angles() const { return angle_; }  //!< θ, rad
  const VectorX& drum_rates() const { return rate_; }    //!< θ̇, rad/s
  //! l0 = L − r·θ, m.
  VectorX unstretched_lengths() const;
  //! Holding-torque step: the largest h (s) that the fastest-mode bound allows at this state.
  double max_step() const { return max_step_; }
  const CableSettings& cable_settings() const { return cables_settings_; }
  //! True when some cable has mass: the catenary code path.
  bool sagging() const { return sagging_; }
  //! Each cable's largest distance from its chord, m, at the current state (empty when straight).
  const VectorX& cable_sags() const override { return sagging_ ? sags_ : no_sags_; }
  //! Tension at each cable's fixed end, N (equal to cable_tensions() when straight).
  const VectorX& anchor_tensions() const { return anchor_tensions_; }
  //! Catenary solves that ran out of iterations since construction (the last iterate was used).
  long long catenary_failures() const { return catenary_failures_; }
  //! Newton steps allowed per catenary solve in the loop (warm-started, 1–3 are typical).
  static constexpr int kCatenaryIterations = 30;
  const WinchSettings& winch_settings() const { return winch_; }

 private:
  //! Accelerations at a state; fills tensions_work_ with the platform-side tensions.
  void derivative(const model::PlatformPose& pose, const TwistVector& twist, const VectorX& angle,
                  const VectorX& rate, const VectorX& torques, const Vector6& external_wrench,
                  Vector6& acceleration, VectorX& angular_acceleration);
  //! The cables' wrench and tensions when they sag (fills tensions_work_, drum_force_).
  Vector6 sagging_cable_wrench(const model::PlatformPose& pose, const VectorX& angle,
                               const VectorX& rate);
  void refresh_outputs();  //!< tensions_, encoders at the current state
  void update_max_step();

  const model::RobotModel& model_;
  CableSettings cables_settings_;
  WinchSettings winch_;
  tension::TensionDistributor distributor_;
  model::PlatformPose pose_;
  TwistVector twist_ = TwistVector::Zero();
  VectorX angle_, rate_, free_length_at_zero_;  //!< θ, θ̇ (rad, rad/s), L (m)
  VectorX tensions_, encoder_changes_, encoder_rates_;
  double max_step_ = 1e30;
  double platform_compliance_ = 0.0;  //!< 1/m + ρ²/I_min, 1/kg
  bool sagging_ = false;
  std::vector<model::CatenaryCable> catenary_cables_;   //!< w = mass_per_length·g, EA
  std::vector<model::CatenaryForces> catenary_forces_;  //!< last solve per cable: the warm start
  VectorX sags_, no_sags_, anchor_tensions_, anchor_work_;
  long long catenary_failures_ = 0;
  // Workspaces (sized in the constructor).
  model::CableState cables_;
  model::DynamicsTerms dynamics_;
  VectorX length_rates_, tensions_work_, drum_force_;
  VectorX stage_angle_, stage_rate_, zero_torques_;
  VectorX k_angle_[4], k_rate_[4];
};

}  // namespace cdpr::sim
