#include "cdpr/control/sliding_mode.hpp"

#include <cmath>
#include <utility>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::control {

namespace {

const model::RobotModel& checked(const std::shared_ptr<const model::RobotModel>& model) {
  if (!model) throw ArgumentError("SlidingModeController: no robot model");
  return *model;
}

//! Eq. (5): s/Δ inside the boundary layer, sign(s) outside; a zero width is the sign function.
double saturate(double s, double width) {
  if (width > 0.0 && std::abs(s) <= width) return s / width;
  return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
}

}  // namespace

SlidingModeController::SlidingModeController(std::shared_ptr<const model::RobotModel> model,
                                             SlidingModeGains gains, double control_period,
                                             tension::TensionSettings tension_settings)
    : model_(std::move(model)),
      gains_(gains),
      period_(control_period),
      distributor_(checked(model_), std::move(tension_settings)) {
  const bool finite = gains_.ce.allFinite() && gains_.cd.allFinite() && gains_.q.allFinite() &&
                      gains_.k.allFinite() && std::isfinite(gains_.boundary_translation) &&
                      std::isfinite(gains_.boundary_rotation);
  const bool non_negative = (gains_.ce.array() >= 0.0).all() && (gains_.cd.array() >= 0.0).all() &&
                            (gains_.q.array() >= 0.0).all() && (gains_.k.array() >= 0.0).all() &&
                            gains_.boundary_translation >= 0.0 && gains_.boundary_rotation >= 0.0;
  if (!finite || !non_negative)
    throw ArgumentError("SlidingModeController: gains and boundary widths must be finite and >= 0");
  if (!(period_ > 0.0) || !std::isfinite(period_))
    throw ArgumentError("SlidingModeController: control_period must be positive, got " +
                        format_number(period_));
}

void SlidingModeController::reset(double /*t0*/, const PlatformState& /*state*/,
                                  const trajectory::Trajectory& /*reference*/) {
  cables_ = model::make_cable_state(*model_);
  wrench_.setZero();
  surface_.setZero();
}

void SlidingModeController::step(double t, const PlatformState& state,
                                 const trajectory::Trajectory& reference, VectorX& tensions,
                                 ControlDiagnostics& diagnostics) {
  const model::RobotModel& model = *model_;
  if (tensions.size() != model.num_cables())
    tensions.resize(model.num_cables());  // first call only

  const trajectory::TrajectorySample desired = reference.sample(t);
  model::compute_cable_state(model, state.pose, cables_);
  model::compute_dynamics(model, state.pose, state.twist, dynamics_);

  // e_x = [p_d − p; log(R_d·Rᵀ)] (world frame, like ω), ė_x = ẋ_d − ẋ.
  Vector6 error;
  error.head<3>() = desired.pose.head<3>() - state.pose.position_world;
  error.tail<3>() = rotation_vector(desired.rotation * state.pose.rotation.transpose());
  const Vector6 error_rate = desired.velocity - state.twist;
  surface_ = error + gains_.ce.cwiseProduct(error_rate);

  Vector6 saturated;
  for (int i = 0; i < 3; ++i) saturated[i] = saturate(surface_[i], gains_.boundary_translation);
  for (int i = 3; i < 6; ++i) saturated[i] = saturate(surface_[i], gains_.boundary_rotation);

  const Vector6 commanded_acceleration = desired.acceleration + gains_.cd.cwiseProduct(error_rate) +
                                         gains_.k.cwiseProduct(saturated) +
                                         gains_.q.cwiseProduct(surface_);
  wrench_ = dynamics_.mass_matrix * commanded_acceleration +
            dynamics_.coriolis_matrix * desired.velocity - dynamics_.gravity_wrench;

  distribute_wrench(model, distributor_, cables_.wrench_matrix, wrench_, tensions, diagnostics);
}

}  // namespace cdpr::control
