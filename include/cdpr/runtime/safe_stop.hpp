#pragma once
//! The safe stop of `cdpr run` (docs/deployment.md, "Safety"). When the loop cannot go on (no
//! measurement for k periods, a measurement out of bounds, a solver failure, a tension command
//! beyond the limits, SIGINT/SIGTERM) the runner stops using the controller and
//!
//!  1. at once holds the static tensions of the last good pose (the tensions that carry the
//!     platform's weight there: tension distribution of −g(x)), then
//!  2. ramps the platform to rest: a plan from the last good pose and twist (p₀, R₀, v₀, ω₀) with
//!     a constant deceleration to zero velocity over T_s = max(|v₀|/a_max, |ω₀|/α_max, T_min),
//!       p(s) = p₀ + v₀·(s − s²/(2T_s)),   R(s) = exp((s − s²/(2T_s))·ω₀^)·R₀,   s ∈ [0, T_s],
//!     then held at its end for `hold` seconds. Each period the wrench
//!       f = M(x)·(a_plan + K_p·e + K_d·ė) + C(x, ẋ)·ẋ − g(x)
//!     (computed-torque PD with natural frequency ω_n and damping ζ, e the pose error to the plan)
//!     is distributed to tensions within [τmin, τmax] (the same distribution as PID+). With a
//!     fresh measurement x is the measured state; without one (the robot went silent) the plan's
//!     own state, i.e. the plan's inverse dynamics in open loop.
//! The path is feasible when every one of those distributions was exact (W·τ = f within the
//! limits); feasible() says whether it was.
#include <memory>

#include "cdpr/control/controller.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/tension/tension_distribution.hpp"

namespace cdpr::runtime {

struct SafeStopSettings {
  double max_deceleration = 0.3;          //!< a_max, m/s²
  double max_angular_deceleration = 1.0;  //!< α_max, rad/s²
  double min_ramp = 0.2;                  //!< T_min, s
  double hold = 0.5;                      //!< s at rest after the ramp
  double natural_frequency = 2.0;         //!< ω_n / 2π, Hz
  double damping_ratio = 1.0;             //!< ζ
};

class SafeStop {
 public:
  //! Sizes every workspace: begin() and command() allocate nothing.
  SafeStop(std::shared_ptr<const model::RobotModel> robot, const SafeStopSettings& settings,
           const tension::TensionSettings& tension = {});

  //! Starts the stop at time t from the last good state; `tensions` (size m) gets step 1's hold
  //! command, the static tensions of `pose`.
  void begin(double t, const model::PlatformPose& pose, const TwistVector& twist,
             VectorX& tensions);
  //! The command at time t ≥ begin's (step 2); `measured` is the fresh measurement, or null.
  void command(double t, const control::PlatformState* measured, VectorX& tensions);

  bool finished(double t) const { return t - start_time_ >= ramp_duration_ + settings_.hold; }
  double ramp_duration() const { return ramp_duration_; }  //!< T_s, s
  bool feasible() const { return feasible_; }
  //! The plan's pose and twist at time t (for tests and the log).
  void plan(double t, model::PlatformPose& pose, TwistVector& twist, Vector6& acceleration) const;

 private:
  void distribute(const model::PlatformPose& pose, const TwistVector& twist, const Vector6& accel,
                  VectorX& tensions);

  std::shared_ptr<const model::RobotModel> robot_;
  SafeStopSettings settings_;
  tension::TensionDistributor distributor_;
  model::CableState cables_;
  model::DynamicsTerms dynamics_;
  model::PlatformPose start_pose_;
  TwistVector start_twist_ = TwistVector::Zero();
  double start_time_ = 0.0, ramp_duration_ = 0.0;
  bool feasible_ = true;
};

}  // namespace cdpr::runtime
