#include "cdpr/sim/sensor.hpp"

#include <cmath>
#include <numbers>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::sim {

namespace {

void copy_encoders(const Plant& plant, control::PlatformState& out) {
  out.cable_length_changes = plant.encoder_length_changes();
  out.cable_length_change_rates = plant.encoder_length_change_rates();
}

}  // namespace

void ExactSensor::reset(double t0, const Plant& plant, control::PlatformState& out) {
  measure(t0, plant, out);
}

void ExactSensor::measure(double /*t*/, const Plant& plant, control::PlatformState& out) {
  out.pose = plant.pose();
  out.pose_vector = out.pose.to_vector();
  out.twist = plant.twist();
  copy_encoders(plant, out);
}

NoisySensor::NoisySensor(const SensingSettings& settings, double control_period,
                         std::mt19937_64 generator)
    : settings_(settings), period_(control_period), generator_(std::move(generator)) {
  if (!(settings_.position_noise >= 0.0) || !(settings_.orientation_noise >= 0.0) ||
      !std::isfinite(settings_.position_noise) || !std::isfinite(settings_.orientation_noise))
    throw ArgumentError("NoisySensor: noise levels must be finite and >= 0");
  if (!(period_ > 0.0) || !(settings_.velocity_cutoff > 0.0) ||
      !std::isfinite(settings_.velocity_cutoff))
    throw ArgumentError("NoisySensor: the control period and the velocity cut-off must be > 0");
  alpha_ = 1.0 - std::exp(-2.0 * std::numbers::pi * settings_.velocity_cutoff * period_);
}

void NoisySensor::noisy_pose(const Plant& plant, model::PlatformPose& pose) {
  const model::PlatformPose& truth = plant.pose();
  Vector3 position_noise, orientation_noise;
  for (int j = 0; j < 3; ++j) position_noise[j] = settings_.position_noise * normal_(generator_);
  for (int j = 0; j < 3; ++j)
    orientation_noise[j] = settings_.orientation_noise * normal_(generator_);
  pose.position_world = truth.position_world + position_noise;
  pose.rotation = rotation_from_vector(orientation_noise) * truth.rotation;
}

void NoisySensor::reset(double /*t0*/, const Plant& plant, control::PlatformState& out) {
  noisy_pose(plant, out.pose);
  out.pose_vector = out.pose.to_vector();
  previous_ = out.pose;
  estimate_.setZero();
  out.twist = estimate_;
  copy_encoders(plant, out);
}

const TwistVector& filtered_difference_step(const model::PlatformPose& now,
                                            model::PlatformPose& previous, TwistVector& estimate,
                                            double period, double alpha) {
  TwistVector difference;
  difference.head<3>() = (now.position_world - previous.position_world) / period;
  difference.tail<3>() = rotation_vector(now.rotation * previous.rotation.transpose()) / period;
  estimate += alpha * (difference - estimate);
  previous = now;
  return estimate;
}

void NoisySensor::measure(double /*t*/, const Plant& plant, control::PlatformState& out) {
  noisy_pose(plant, out.pose);
  out.pose_vector = out.pose.to_vector();
  out.twist = filtered_difference_step(out.pose, previous_, estimate_, period_, alpha_);
  copy_encoders(plant, out);
}

}  // namespace cdpr::sim
