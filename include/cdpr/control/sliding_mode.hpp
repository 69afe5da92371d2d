#pragma once
//! Sliding-mode control (paper eqs. 4–5), the wrench handed to the tension distribution.
//!
//!   s = e_x + C_e·ė_x
//!   f = M·(ẍ_d + C_d·(ẋ_d − ẋ) + K·sat(s) + Q·s) + C(x, ẋ)·ẋ_d − g(x)
//!
//! Errors on SO(3), not on Euler angles: e_x = [p_d − p; φ] with φ the rotation vector of
//! R_d·Rᵀ (world frame, so it matches ω), ė_x = ẋ_d − ẋ = [ṗ_d − ṗ; ω_d − ω]. sat() of eq. 5 with
//! the boundary width Δ_t for the three translational components and Δ_r for the rotational ones.
#include <memory>

#include "cdpr/control/controller.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"

namespace cdpr::control {

struct SlidingModeGains {
  Vector6 ce = Vector6::Zero();       //!< C_e, s
  Vector6 cd = Vector6::Zero();       //!< C_d, 1/s
  Vector6 q = Vector6::Zero();        //!< Q, 1/s²
  Vector6 k = Vector6::Zero();        //!< K, m/s² (rad/s²)
  double boundary_translation = 0.0;  //!< Δ_t, m
  double boundary_rotation = 0.0;     //!< Δ_r, rad
};

class SlidingModeController final : public Controller {
 public:
  //! `control_period` (s): the law is continuous, the period only says where it runs.
  SlidingModeController(std::shared_ptr<const model::RobotModel> model, SlidingModeGains gains,
                        double control_period, tension::TensionSettings tension_settings = {});
  std::string_view name() const override { return "smc"; }
  double control_period() const override { return period_; }
  void reset(double t0, const PlatformState& state,
             const trajectory::Trajectory& reference) override;
  void step(double t, const PlatformState& state, const trajectory::Trajectory& reference,
            VectorX& tensions, ControlDiagnostics& diagnostics) override;

  const Vector6& last_wrench() const { return wrench_; }
  const Vector6& last_sliding_surface() const { return surface_; }

 private:
  std::shared_ptr<const model::RobotModel> model_;
  SlidingModeGains gains_;
  double period_;
  tension::TensionDistributor distributor_;
  model::CableState cables_;
  model::DynamicsTerms dynamics_;
  Vector6 wrench_ = Vector6::Zero(), surface_ = Vector6::Zero();
};

}  // namespace cdpr::control
