#pragma once
//! The simulated robot: the platform of eq. (1) with massless inextensible cables,
//!
//!   ẍ = M(x)⁻¹·(g(x) + W(x)·τ + f_ext − C(x, ẋ)·ẋ),   ẍ = [p̈; ω̇_world],
//!
//! integrated on R³ × SO(3) × R⁶ by RKMK4 (Runge–Kutta–Munthe-Kaas with the classical RK4
//! tableau): within one step the rotation is R = exp(θ̂)·R_n, θ solves θ̇ = dexp⁻¹_θ(ω_world)
//! (the exact SO(3) dexp⁻¹, so no truncation of its series), and the end rotation is
//! R_{n+1} = exp(θ̂_{n+1})·R_n. R stays on SO(3) to rounding and no Euler angles are involved.
//! Position and twist take the plain RK4 update. Fourth order overall
//! (tests/sim/rigid_plant_test.cpp).
#include <vector>

#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/dexp.hpp"
#include "cdpr/sim/plant.hpp"

namespace cdpr::sim {

//! The input of advance() is the cable tensions τ (size m, N): rigid cables transmit them exactly.
class RigidPlant final : public Plant {
 public:
  //! Keeps a reference to `model` (it must outlive the plant). Sizes every workspace here.
  explicit RigidPlant(const model::RobotModel& model);

  void set_state(const model::PlatformPose& pose, const TwistVector& twist) override;
  const model::PlatformPose& pose() const override { return pose_; }
  const TwistVector& twist() const override { return twist_; }

  //! ẍ = [p̈; ω̇_world] at a state, with the tensions τ (size m, N) and an external wrench
  //! (N, N·m, at the reference point, world frame). Uses the plant's workspaces; allocates nothing.
  Vector6 acceleration(const model::PlatformPose& pose, const TwistVector& twist,
                       const VectorX& tensions, const Vector6& external_wrench);

  //! One RKMK4 step of length h (s) with τ and the external wrench held constant over it.
  void step(double h, const VectorX& tensions, const Vector6& external_wrench);

  //! One control period [t, t + period): `substeps` equal RKMK4 steps, τ held (zero-order hold),
  //! the disturbance wrench evaluated at each sub-step's midpoint and held over that sub-step.
  void advance(double t, double period, int substeps, const VectorX& tensions,
               const std::vector<Disturbance>& disturbances) override;

  //! True when position, rotation and twist are all finite.
  bool state_is_finite() const override;

  const model::RobotModel& model() const override { return model_; }

 private:
  const model::RobotModel& model_;
  model::PlatformPose pose_;
  TwistVector twist_ = TwistVector::Zero();
  model::CableState cables_;
  model::DynamicsTerms dynamics_;
};

}  // namespace cdpr::sim
