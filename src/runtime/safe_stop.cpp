#include "cdpr/runtime/safe_stop.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::runtime {

SafeStop::SafeStop(std::shared_ptr<const model::RobotModel> robot, const SafeStopSettings& settings,
                   const tension::TensionSettings& tension)
    : robot_(std::move(robot)),
      settings_(settings),
      distributor_(*robot_, tension),
      cables_(model::make_cable_state(*robot_)) {}

void SafeStop::begin(double t, const model::PlatformPose& pose, const TwistVector& twist,
                     VectorX& tensions) {
  start_time_ = t;
  start_pose_ = pose;
  start_twist_ = twist;
  ramp_duration_ =
      std::max({twist.head<3>().norm() / settings_.max_deceleration,
                twist.tail<3>().norm() / settings_.max_angular_deceleration, settings_.min_ramp});
  feasible_ = true;
  distribute(pose, TwistVector::Zero(), Vector6::Zero(), tensions);  // the static tensions
}

void SafeStop::plan(double t, model::PlatformPose& pose, TwistVector& twist,
                    Vector6& acceleration) const {
  const double T = ramp_duration_;
  const double s = std::clamp(t - start_time_, 0.0, T);
  const double travelled = s - s * s / (2.0 * T);  // ∫ (1 − σ/T) dσ
  pose.position_world = start_pose_.position_world + start_twist_.head<3>() * travelled;
  pose.rotation = rotation_from_vector(start_twist_.tail<3>() * travelled) * start_pose_.rotation;
  twist = start_twist_ * (1.0 - s / T);
  acceleration = t - start_time_ < T ? Vector6(-start_twist_ / T) : Vector6::Zero();
}

void SafeStop::command(double t, const control::PlatformState* measured, VectorX& tensions) {
  model::PlatformPose plan_pose;
  TwistVector plan_twist;
  Vector6 accel;
  plan(t, plan_pose, plan_twist, accel);
  if (measured == nullptr) {
    distribute(plan_pose, plan_twist, accel, tensions);
    return;
  }
  const double wn = 2.0 * std::numbers::pi * settings_.natural_frequency;
  Vector6 error;
  error << plan_pose.position_world - measured->pose.position_world,
      rotation_vector(plan_pose.rotation * measured->pose.rotation.transpose());
  accel += wn * wn * error + 2.0 * settings_.damping_ratio * wn * (plan_twist - measured->twist);
  distribute(measured->pose, measured->twist, accel, tensions);
}

void SafeStop::distribute(const model::PlatformPose& pose, const TwistVector& twist,
                          const Vector6& accel, VectorX& tensions) {
  try {
    model::compute_cable_state(*robot_, pose, cables_);
  } catch (const ArgumentError&) {
    feasible_ = false;  // a cable of zero length at this pose: keep the previous command
    return;
  }
  model::compute_dynamics(*robot_, pose, twist, dynamics_);
  const Vector6 wrench =
      dynamics_.mass_matrix * accel + dynamics_.coriolis_wrench - dynamics_.gravity_wrench;
  const tension::TensionResult r = distributor_.solve(cables_.wrench_matrix, wrench, tensions);
  if (r.kind != tension::TensionCase::exact) feasible_ = false;
}

}  // namespace cdpr::runtime
