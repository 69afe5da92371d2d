#include "cdpr/control/pid_plus.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "cdpr/core/error.hpp"

namespace cdpr::control {

namespace {

void check_gain(const VectorX& gain, int num_cables, const char* name) {
  if (gain.size() != num_cables)
    throw ArgumentError(std::string("PidPlusController: gain ") + name + " has " +
                        std::to_string(gain.size()) + " entries; expected one per cable (" +
                        std::to_string(num_cables) + ")");
  if (!gain.allFinite() || (gain.array() < 0.0).any())
    throw ArgumentError(std::string("PidPlusController: gain ") + name +
                        " must be finite and >= 0");
}

const model::RobotModel& checked(const std::shared_ptr<const model::RobotModel>& model) {
  if (!model) throw ArgumentError("PidPlusController: no robot model");
  return *model;
}

}  // namespace

PidPlusController::PidPlusController(std::shared_ptr<const model::RobotModel> model,
                                     PidPlusGains gains, double control_period,
                                     tension::TensionSettings tension_settings)
    : model_(std::move(model)),
      gains_(std::move(gains)),
      period_(control_period),
      distributor_(checked(model_), std::move(tension_settings)) {
  const int m = model_->num_cables();
  check_gain(gains_.kp, m, "kp");
  check_gain(gains_.ki, m, "ki");
  check_gain(gains_.kd, m, "kd");
  if (!(period_ > 0.0) || !std::isfinite(period_))
    throw ArgumentError("PidPlusController: control_period must be positive, got " +
                        format_number(period_));
}

void PidPlusController::reset(double /*t0*/, const PlatformState& state,
                              const trajectory::Trajectory& /*reference*/) {
  const int m = model_->num_cables();
  cables_ = model::make_cable_state(*model_);
  cables_ref_ = model::make_cable_state(*model_);
  model::compute_cable_state(*model_, state.pose, cables_);
  home_lengths_ = cables_.lengths;
  error_ = VectorX::Zero(m);
  error_rate_ = VectorX::Zero(m);
  error_integral_ = VectorX::Zero(m);
  rates_ = VectorX::Zero(m);
  rates_ref_ = VectorX::Zero(m);
  joint_force_ = VectorX::Zero(m);
  wrench_.setZero();
}

void PidPlusController::step(double t, const PlatformState& state,
                             const trajectory::Trajectory& reference, VectorX& tensions,
                             ControlDiagnostics& diagnostics) {
  const model::RobotModel& model = *model_;
  if (tensions.size() != model.num_cables())
    tensions.resize(model.num_cables());  // first call only

  const trajectory::TrajectorySample desired = reference.sample(t);
  const model::PlatformPose desired_pose{desired.pose.head<3>(), desired.rotation};

  model::compute_cable_state(model, state.pose, cables_);
  model::compute_cable_state(model, desired_pose, cables_ref_);
  model::compute_dynamics(model, state.pose, state.twist, dynamics_);

  // Joint-space errors, e_j = l − l_d (see the sign note in the header).
  const bool encoders = state.cable_length_changes.size() == model.num_cables() &&
                        state.cable_length_change_rates.size() == model.num_cables();
  if (encoders) {
    error_ = home_lengths_ + state.cable_length_changes - cables_ref_.lengths;
    rates_ = state.cable_length_change_rates;
  } else {
    error_ = cables_.lengths - cables_ref_.lengths;
    model::cable_length_rates(cables_, state.twist, rates_);
  }
  model::cable_length_rates(cables_ref_, desired.velocity, rates_ref_);
  error_rate_ = rates_ - rates_ref_;

  // K_p e + K_i ∫e + K_d ė; the integral is the rectangle rule over the previous periods, each
  // error held for one period as the tensions are (∫ over [t0, t0] is 0 at the first step).
  joint_force_ = gains_.kp.cwiseProduct(error_) + gains_.ki.cwiseProduct(error_integral_) +
                 gains_.kd.cwiseProduct(error_rate_);
  error_integral_ += period_ * error_;

  wrench_ = dynamics_.mass_matrix * desired.acceleration +
            dynamics_.coriolis_matrix * desired.velocity - dynamics_.gravity_wrench +
            cables_.wrench_matrix * joint_force_;

  distribute_wrench(model, distributor_, cables_.wrench_matrix, wrench_, tensions, diagnostics);
}

}  // namespace cdpr::control
