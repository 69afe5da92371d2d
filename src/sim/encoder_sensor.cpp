#include "cdpr/sim/encoder_sensor.hpp"

#include <cmath>
#include <numbers>
#include <utility>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::sim {

EncoderSensor::EncoderSensor(const model::RobotModel& controllers_model,
                             const SensingSettings& settings, double control_period,
                             std::mt19937_64 generator, VectorX nominal_stiffness)
    : model_(controllers_model),
      settings_(settings),
      period_(control_period),
      generator_(std::move(generator)),
      fk_(controllers_model),
      stiffness_(std::move(nominal_stiffness)),
      distributor_(controllers_model),
      nominal_cables_(model::make_cable_state(controllers_model)) {
  if (!(settings_.length_noise >= 0.0) || !std::isfinite(settings_.length_noise))
    throw ArgumentError("EncoderSensor: the length noise must be finite and >= 0 (m)");
  if (!(period_ > 0.0) || !(settings_.velocity_cutoff > 0.0) ||
      !std::isfinite(settings_.velocity_cutoff))
    throw ArgumentError("EncoderSensor: the control period and the velocity cut-off must be > 0");
  const Eigen::Index m = model_.num_cables();
  if (stiffness_.size() != 0 && (stiffness_.size() != m || !(stiffness_.array() > 0.0).all()))
    throw ArgumentError("EncoderSensor: the nominal stiffness needs " + std::to_string(m) +
                        " values > 0 (EA, N), or none for rigid cables");
  alpha_ = 1.0 - std::exp(-2.0 * std::numbers::pi * settings_.velocity_cutoff * period_);
  for (VectorX* v :
       {&home_lengths_, &home_unstretched_, &true_home_lengths_, &tensions_, &lengths_})
    v->setZero(m);
}

void EncoderSensor::static_tensions(const model::PlatformPose& pose) {
  model::compute_cable_state(model_, pose, nominal_cables_);
  model::compute_mass_and_gravity(model_, pose, terms_);
  distributor_.solve(nominal_cables_.wrench_matrix, -terms_.gravity_wrench, tensions_);
}

void EncoderSensor::measure_lengths(const Plant& plant, const model::PlatformPose& last) {
  const VectorX& pay_out = plant.encoder_length_changes();
  if (pay_out.size() == lengths_.size()) {
    if (stiffness_.size() == lengths_.size()) {
      static_tensions(last);
      // Unstretched length from the drums, stretched by the static tension (nominal EA).
      for (Eigen::Index i = 0; i < lengths_.size(); ++i)
        lengths_[i] = (home_unstretched_[i] + pay_out[i]) *
                          (1.0 + std::max(tensions_[i], 0.0) / stiffness_[i]) +
                      model_.length_offsets()[i];
    } else {
      lengths_ = home_lengths_ + pay_out;
    }
  } else {
    // A rigid plant: its (inextensible) cables' length change, read by an ideal drum.
    model::compute_cable_state(plant.model(), plant.pose(), true_cables_);
    lengths_ = home_lengths_ + (true_cables_.lengths - true_home_lengths_);
  }
  if (settings_.length_noise > 0.0)
    for (Eigen::Index i = 0; i < lengths_.size(); ++i)
      lengths_[i] += settings_.length_noise * normal_(generator_);
}

void EncoderSensor::estimate(control::PlatformState& out) {
  last_ = &fk_.solve(lengths_, out.pose);  // warm start: out holds the last estimate
  if (!last_->converged) ++fk_failures_;
  out.pose = last_->pose;  // the best iterate even when not converged: the loop has no other
  out.pose_vector = last_->pose_vector;
}

void EncoderSensor::reset(double /*t0*/, const Plant& plant, control::PlatformState& out) {
  // Homing at the start pose, where the platform rests.
  const model::PlatformPose home = plant.pose();
  const model::CableState nominal = model::cable_state(model_, home);
  home_lengths_ = nominal.lengths + model_.length_offsets();
  true_cables_ = model::make_cable_state(plant.model());
  model::compute_cable_state(plant.model(), home, true_cables_);
  true_home_lengths_ = true_cables_.lengths;
  if (stiffness_.size() == home_lengths_.size()) {
    // At home the cables hold the platform's weight: the static min-norm tensions of the
    // controllers' model there, as the plant starts.
    static_tensions(home);
    for (Eigen::Index i = 0; i < tensions_.size(); ++i)
      home_unstretched_[i] = nominal.lengths[i] / (1.0 + tensions_[i] / stiffness_[i]);
  }
  fk_failures_ = 0;
  out.pose = home;
  measure_lengths(plant, home);
  estimate(out);
  previous_ = out.pose;
  estimate_.setZero();
  out.twist = estimate_;
  out.cable_length_changes = plant.encoder_length_changes();
  out.cable_length_change_rates = plant.encoder_length_change_rates();
}

void EncoderSensor::measure(double /*t*/, const Plant& plant, control::PlatformState& out) {
  measure_lengths(plant, out.pose);
  estimate(out);
  out.twist = filtered_difference_step(out.pose, previous_, estimate_, period_, alpha_);
  out.cable_length_changes = plant.encoder_length_changes();
  out.cable_length_change_rates = plant.encoder_length_change_rates();
}

}  // namespace cdpr::sim
