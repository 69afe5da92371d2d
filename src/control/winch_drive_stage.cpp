#include "cdpr/control/winch_drive_stage.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::control {

WinchDriveStage::WinchDriveStage(const model::RobotModel& model, WinchDriveSettings settings,
                                 double control_period)
    : model_(model),
      settings_(std::move(settings)),
      dt_(control_period),
      cables_(model::make_cable_state(model)),
      before_(model::make_cable_state(model)),
      after_(model::make_cable_state(model)) {
  const WinchDriveModel& w = settings_.winch;
  const int m = model.num_cables();
  if (w.cable_stiffness.size() != m || !w.cable_stiffness.allFinite() ||
      !(w.cable_stiffness.array() > 0.0).all())
    throw ArgumentError("WinchDriveStage: need " + std::to_string(m) +
                        " finite cable stiffnesses EA > 0 (N)");
  if (!(w.drum_radius > 0.0) || !(w.inertia > 0.0) || !(w.coulomb_velocity > 0.0) ||
      !(w.viscous_friction >= 0.0) || !(w.coulomb_friction >= 0.0) ||
      !std::isfinite(w.drum_radius + w.inertia + w.viscous_friction + w.coulomb_friction +
                     w.coulomb_velocity))
    throw ArgumentError(
        "WinchDriveStage: drum radius, inertia and Coulomb smoothing must be > 0, frictions >= 0");
  if (!(settings_.damping_ratio >= 0.0) || !std::isfinite(settings_.damping_ratio))
    throw ArgumentError("WinchDriveStage: damping_ratio must be finite and >= 0");
  if (!(control_period > 0.0)) throw ArgumentError("WinchDriveStage: control period must be > 0");
  reflected_mass_ = w.inertia / (w.drum_radius * w.drum_radius);
  // A friction compensated on a sampled rate is a negative damper of slope τc/ω_s (N·m·s/rad);
  // held over one period it stays well inside the drum's J/Δt when ω_s ≥ 4·τc·Δt/J. Never steeper
  // than ten times the datasheet's smoothing, so τc·(tanh(ω/ω_c) − tanh(ω/ω_s)) ≥ 0: the friction
  // left over is dissipative near rest.
  coulomb_smoothing_ =
      std::max(10.0 * w.coulomb_velocity, 4.0 * w.coulomb_friction * dt_ / w.inertia);
  for (VectorX* v : {&rates_, &rates_before_, &rates_after_, &damper_}) *v = VectorX::Zero(m);
}

void WinchDriveStage::command(double t, const PlatformState& measured,
                              const PlatformState& estimate,
                              const trajectory::Trajectory& reference, const VectorX& tensions,
                              VectorX& command) {
  const WinchDriveModel& w = settings_.winch;
  const int m = model_.num_cables();
  const double r = w.drum_radius;
  command = tensions;
  // l̈ along the reference over the period the command is held: a central difference of l̇ at
  // t and t + Δt.
  if (settings_.inertia_feedforward) {
    const trajectory::TrajectorySample a = reference.sample(t);
    const trajectory::TrajectorySample b = reference.sample(t + dt_);
    model::compute_cable_state(model_, {a.pose.head<3>(), a.rotation}, before_);
    model::compute_cable_state(model_, {b.pose.head<3>(), b.rotation}, after_);
    model::cable_length_rates(before_, a.velocity, rates_before_);
    model::cable_length_rates(after_, b.velocity, rates_after_);
    command.noalias() -= (reflected_mass_ / dt_) * (rates_after_ - rates_before_);
  }
  const bool encoders = measured.cable_length_change_rates.size() == m;
  if (encoders && settings_.friction_feedforward) {
    for (int i = 0; i < m; ++i) {
      const double drum_rate = -measured.cable_length_change_rates[i] / r;  // θ̇, + = winding in
      const double friction = w.viscous_friction * drum_rate +
                              w.coulomb_friction * std::tanh(drum_rate / coulomb_smoothing_);
      command[i] += friction / r;
    }
  }
  if (encoders && settings_.damping_ratio > 0.0) {
    model::compute_cable_state(model_, estimate.pose, cables_);
    model::cable_length_rates(cables_, estimate.twist, rates_);
    for (int i = 0; i < m; ++i) {
      const double k = w.cable_stiffness[i] / cables_.lengths[i];
      // Sampled with one period of hold, the damper's b·Δt/(J/r²) stays ≤ 0.5.
      damper_[i] = std::min(2.0 * settings_.damping_ratio * std::sqrt(k * reflected_mass_),
                            0.5 * reflected_mass_ / dt_);
      const double stretch_rate = rates_[i] - measured.cable_length_change_rates[i];
      command[i] -= damper_[i] * stretch_rate;
    }
  }
  for (int i = 0; i < m; ++i)
    command[i] = std::clamp(command[i], model_.tension_min()[i], model_.tension_max()[i]);
}

}  // namespace cdpr::control
