#include "cdpr/control/mpc_observer.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::control {

double round_to_one_digit(double value) {
  if (!(value > 0.0) || !std::isfinite(value)) return value;
  const int exponent = static_cast<int>(std::floor(std::log10(value)));
  // Scale by an exact power of ten on the side that keeps it an integer: 10^-e for e < 0.
  if (exponent >= 0) {
    const double unit = std::pow(10.0, exponent);
    return std::round(value / unit) * unit;
  }
  const double inverse = std::pow(10.0, -exponent);
  return std::round(value * inverse) / inverse;
}

MpcObserverSettings observer_settings_for(const model::RobotModel& model) {
  MpcObserverSettings s;
  const double weight = model.mass() * model.gravity();
  // A robot without gravity still needs a scale: its mass times 1 m/s² then.
  const double force_scale = weight > 0.0 ? weight : model.mass();
  const Matrix3X& attachments = model.attachments_platform();
  const double lever = attachments.cols() > 0 ? attachments.colwise().norm().maxCoeff() : 1.0;
  const double moment_scale = force_scale * (lever > 0.0 ? lever : 1.0);
  // A constant model error of the mass (the usual one) is a fraction of the weight; the filter
  // follows a change of 20 % of it in about 1 s and starts unsure by 1 % of it.
  s.force_rate = round_to_one_digit(0.2 * force_scale);
  s.moment_rate = round_to_one_digit(0.2 * moment_scale);
  s.initial_force_sigma = round_to_one_digit(0.01 * force_scale);
  s.initial_moment_sigma = round_to_one_digit(0.01 * moment_scale);
  return s;
}

void MpcObserverSettings::validate() const {
  const auto check = [](double value, const char* name, bool strict, const char* unit) {
    if (!std::isfinite(value) || value < 0.0 || (strict && value == 0.0))
      throw ArgumentError(std::string("MpcObserverSettings: ") + name + " must be finite and " +
                          (strict ? "> 0" : ">= 0") + " (" + unit + "), got " +
                          format_number(value));
  };
  // The pose is the measurement the filter cannot do without: a zero σ makes S singular when
  // the prior is exact, and no sensor is exact.
  check(position_noise, "position_noise", true, "m");
  check(orientation_noise, "orientation_noise", true, "rad");
  check(velocity_noise, "velocity_noise", false, "m/s, rad/s; 0: twist not measured");
  check(acceleration_noise, "acceleration_noise", false, "m/s^2, rad/s^2");
  check(force_rate, "force_rate", false, "N/sqrt(s)");
  check(moment_rate, "moment_rate", false, "N*m/sqrt(s)");
  check(initial_velocity_sigma, "initial_velocity_sigma", true, "m/s, rad/s");
  check(initial_force_sigma, "initial_force_sigma", true, "N");
  check(initial_moment_sigma, "initial_moment_sigma", true, "N*m");
  if (delay_steps < 0 || delay_steps > 100)
    throw ArgumentError("MpcObserverSettings: delay_steps must be in [0, 100], got " +
                        std::to_string(delay_steps));
}

MpcObserver::MpcObserver(const model::RobotModel& model, const MpcObserverSettings& settings,
                         double time_step)
    : settings_(settings),
      time_step_(time_step),
      discretizer_(model, time_step, EulerPropagation::rate_map),
      model_(discretizer_.make_model()),
      carry_model_(discretizer_.make_model()) {
  settings_.validate();
  command_ring_.assign(static_cast<std::size_t>(settings_.delay_steps + 1),
                       VectorX::Zero(model.num_cables()));
}

void MpcObserver::reset(const PlatformState& measured, const Vector6& disturbance) {
  state_ = mpc_state(measured);
  disturbance_ = disturbance;
  ObserverState sigma;
  sigma << Vector3::Constant(settings_.position_noise),
      Vector3::Constant(settings_.orientation_noise),
      Vector6::Constant(settings_.initial_velocity_sigma),
      Vector3::Constant(settings_.initial_force_sigma),
      Vector3::Constant(settings_.initial_moment_sigma);
  covariance_ = sigma.cwiseAbs2().asDiagonal();
  ring_head_ = 0;
  ring_filled_ = false;
  refresh_estimate();
}

void MpcObserver::update(const PlatformState& measured, const VectorX& applied_tensions) {
  if (settings_.delay_steps == 0) {
    discretizer_.discretize(estimate_, model_);
    predict(model_, applied_tensions);
    correct(measured);
    return;
  }
  if (applied_tensions.size() != static_cast<Eigen::Index>(command_ring_[0].size()))
    throw ArgumentError("MpcObserver::update: need " + std::to_string(command_ring_[0].size()) +
                        " tensions, got " + std::to_string(applied_tensions.size()));
  // Until d + 1 tensions were sent the loop held the start-up one.
  if (!ring_filled_) {
    for (VectorX& c : command_ring_) c = applied_tensions;
    ring_filled_ = true;
  }
  // The ring holds the last d + 1 tensions sent: this one replaces the oldest; the oldest left
  // (at ring_head_) is the tension held over the period that ended at the measurement's instant,
  // the d after it were sent since.
  const int size = static_cast<int>(command_ring_.size());
  command_ring_[static_cast<std::size_t>(ring_head_)] = applied_tensions;
  ring_head_ = (ring_head_ + 1) % size;
  PlatformState& filter_state = estimate_;  // the filter's own state, to discretise at
  filter_state.pose_vector = state_.head<6>();
  filter_state.pose.position_world = state_.head<3>();
  filter_state.pose.rotation = rotation_from_rpy(state_.segment<3>(3));
  filter_state.twist = state_.tail<6>();
  discretizer_.discretize(filter_state, model_);
  predict(model_, command_ring_[static_cast<std::size_t>(ring_head_)]);
  correct(measured);
  propagate_over_delay();
}

void MpcObserver::propagate_over_delay() {
  // The d tensions sent after the measurement's instant follow the oldest slot (ring_head_).
  const int size = static_cast<int>(command_ring_.size());
  carried_ = state_;
  for (int j = 0; j < settings_.delay_steps; ++j) {
    const VectorX& tau = command_ring_[static_cast<std::size_t>((ring_head_ + 1 + j) % size)];
    estimate_.pose_vector = carried_.head<6>();
    estimate_.pose.position_world = carried_.head<3>();
    estimate_.pose.rotation = rotation_from_rpy(carried_.segment<3>(3));
    estimate_.twist = carried_.tail<6>();
    discretizer_.discretize(estimate_, carry_model_);
    MpcState next = carry_model_.v;
    next.noalias() += carry_model_.A * carried_;
    next.noalias() += carry_model_.B * tau;
    next.noalias() += carry_model_.Bd * disturbance_;
    for (int a = 3; a < 6; ++a) next(a) = wrap_angle(next(a));
    carried_ = next;
  }
  estimate_.pose_vector = carried_.head<6>();
  estimate_.pose.position_world = carried_.head<3>();
  estimate_.pose.rotation = rotation_from_rpy(carried_.segment<3>(3));
  estimate_.twist = carried_.tail<6>();
}

void MpcObserver::predict(const DiscreteModel& model, const VectorX& applied_tensions) {
  if (applied_tensions.size() != model.B.cols())
    throw ArgumentError("MpcObserver::predict: need " + std::to_string(model.B.cols()) +
                        " tensions, got " + std::to_string(applied_tensions.size()));
  MpcState next = model.v;
  next.noalias() += model.A * state_;
  next.noalias() += model.B * applied_tensions;
  next.noalias() += model.Bd * disturbance_;
  state_ = next;

  // P ← F·P·Fᵀ + Q with F = [A Bd; 0 I].
  transition_.topLeftCorner<12, 12>() = model.A;
  transition_.topRightCorner<12, 6>() = model.Bd;
  scratch_.noalias() = transition_ * covariance_;
  covariance_.noalias() = scratch_ * transition_.transpose();

  // White acceleration a held over the period: the velocity moves by Δt·a, the pose by
  // ½·Δt·(Δt·G)·a (A's pose-velocity block is Δt·G). Q_y = σ_a²·Γ·Γᵀ.
  const double dt = time_step_;
  Eigen::Matrix<double, 12, 6> gamma;
  gamma.topRows<6>() = 0.5 * dt * model.A.block<6, 6>(0, 6);
  gamma.bottomRows<6>() = dt * Matrix6::Identity();
  const double accel_var = settings_.acceleration_noise * settings_.acceleration_noise;
  covariance_.topLeftCorner<12, 12>().noalias() += accel_var * gamma * gamma.transpose();
  // Random walk of d: variance rate² per second.
  for (int i = 0; i < 3; ++i) {
    covariance_(12 + i, 12 + i) += settings_.force_rate * settings_.force_rate * dt;
    covariance_(15 + i, 15 + i) += settings_.moment_rate * settings_.moment_rate * dt;
  }
  refresh_estimate();
}

void MpcObserver::correct(const PlatformState& measured) {
  const Vector3 rpy = state_.segment<3>(3);
  // R_meas = exp(n̂)·R with n ~ N(0, σ²I) in the world frame moves the angles by T⁻¹·n (the map
  // of ω to Euler rates), so their covariance is σ²·T⁻¹·T⁻ᵀ.
  const RpyRateMap map = rpy_rates_from_angular_velocity(rpy);
  const Matrix3 to_angles = map.singular ? Matrix3::Identity() : map.matrix;
  const double sp2 = settings_.position_noise * settings_.position_noise;
  const double sr2 = settings_.orientation_noise * settings_.orientation_noise;
  Vector6 pose_innovation;
  pose_innovation.head<3>() = measured.pose_vector.head<3>() - state_.head<3>();
  for (int a = 0; a < 3; ++a)
    pose_innovation(3 + a) = wrap_angle(measured.pose_vector(3 + a) - rpy(a));
  if (settings_.velocity_noise > 0.0) {
    Eigen::Matrix<double, 12, 1> innovation;
    innovation << pose_innovation, measured.twist - state_.tail<6>();
    Eigen::Matrix<double, 12, 12> noise = Eigen::Matrix<double, 12, 12>::Zero();
    noise.topLeftCorner<3, 3>() = sp2 * Matrix3::Identity();
    noise.block<3, 3>(3, 3) = sr2 * to_angles * to_angles.transpose();
    noise.bottomRightCorner<6, 6>() =
        settings_.velocity_noise * settings_.velocity_noise * Matrix6::Identity();
    correct_with<12>(innovation, noise);
  } else {
    Matrix6 noise = Matrix6::Zero();
    noise.topLeftCorner<3, 3>() = sp2 * Matrix3::Identity();
    noise.bottomRightCorner<3, 3>() = sr2 * to_angles * to_angles.transpose();
    correct_with<6>(pose_innovation, noise);
  }
  for (int a = 3; a < 6; ++a) state_(a) = wrap_angle(state_(a));
  refresh_estimate();
}

template <int Rows>
void MpcObserver::correct_with(const Eigen::Matrix<double, Rows, 1>& innovation,
                               const Eigen::Matrix<double, Rows, Rows>& noise) {
  // H = [I 0]: P·Hᵀ is P's first columns, S = H·P·Hᵀ + R its top-left corner plus R.
  const Eigen::Matrix<double, Rows, Rows> innovation_covariance =
      covariance_.template topLeftCorner<Rows, Rows>() + noise;
  const Eigen::LLT<Eigen::Matrix<double, Rows, Rows>> factor(innovation_covariance);
  // Kᵀ = S⁻¹·H·P (S and P symmetric).
  const Eigen::Matrix<double, Rows, 18> gain_t = factor.solve(covariance_.template topRows<Rows>());
  ObserverState correction = gain_t.transpose() * innovation;
  state_ += correction.template head<12>();
  disturbance_ += correction.template tail<6>();
  // P ← P − K·H·P, then symmetric again (the rounding of the product is not).
  scratch_.noalias() = gain_t.transpose() * covariance_.template topRows<Rows>();
  covariance_ -= scratch_;
  scratch_ = covariance_.transpose();
  covariance_ = 0.5 * (covariance_ + scratch_);
}

void MpcObserver::refresh_estimate() {
  estimate_.pose_vector = state_.head<6>();
  estimate_.pose.position_world = state_.head<3>();
  estimate_.pose.rotation = rotation_from_rpy(state_.segment<3>(3));
  estimate_.twist = state_.tail<6>();
}

}  // namespace cdpr::control
