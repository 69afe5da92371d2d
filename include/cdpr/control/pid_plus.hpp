#pragma once
//! PID+ (paper eq. 3): computed-torque feed-forward plus a joint-space PID, the wrench handed to
//! the tension distribution.
//!
//!   f = M(x)·ẍ_d + C(x, ẋ)·ẋ_d − g(x) + W·(K_p e_j + K_i ∫e_j dt + K_d ė_j)
//!
//! Sign: with f = Wτ and l̇ = −Wᵀẋ, the joint error that restores the platform is
//! e_j = l − l_d (the paper prints l_d − l for its own convention). A push that lengthens the
//! cables gives W·K_p·(l − l_d) ≈ −W·K_p·Wᵀ·δx, a restoring wrench. ė_j = l̇ − l̇_d with
//! l̇ = −W(x)ᵀẋ and l̇_d = −W(x_d)ᵀẋ_d. The integral uses the rectangle rule over control periods.
//! When the measurement carries winch encoders, l and l̇ are what they give: the model's lengths
//! at the reset pose plus the measured changes (a real PID+ reads its joint space from encoders).
#include <memory>

#include "cdpr/control/controller.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"

namespace cdpr::control {

struct PidPlusGains {
  VectorX kp, ki, kd;  //!< per cable (size m): N/m, N/(m·s), N·s/m
};

class PidPlusController final : public Controller {
 public:
  PidPlusController(std::shared_ptr<const model::RobotModel> model, PidPlusGains gains,
                    double control_period, tension::TensionSettings tension_settings = {});
  std::string_view name() const override { return "pid_plus"; }
  double control_period() const override { return period_; }
  void reset(double t0, const PlatformState& state,
             const trajectory::Trajectory& reference) override;
  void step(double t, const PlatformState& state, const trajectory::Trajectory& reference,
            VectorX& tensions, ControlDiagnostics& diagnostics) override;

  //! The wrench of the last step (N, N·m), before tension distribution.
  const Vector6& last_wrench() const { return wrench_; }

 private:
  std::shared_ptr<const model::RobotModel> model_;
  PidPlusGains gains_;
  double period_;
  tension::TensionDistributor distributor_;
  model::CableState cables_, cables_ref_;
  VectorX home_lengths_;  //!< the model's cable lengths at the reset pose (encoder homing), m
  model::DynamicsTerms dynamics_;
  VectorX error_, error_rate_, error_integral_, rates_, rates_ref_;
  VectorX joint_force_;  //!< K_p e + K_i ∫e + K_d ė, N (per cable)
  Vector6 wrench_ = Vector6::Zero();
};

}  // namespace cdpr::control
