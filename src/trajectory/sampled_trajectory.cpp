#include "cdpr/trajectory/sampled_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::trajectory {
namespace {

// Second derivatives of the cubic spline through (t_i, y_i) with zero slope at both ends
// (clamped spline): the tridiagonal system of the C² conditions, solved by the Thomas algorithm
// (it is strictly diagonally dominant).
std::vector<double> clamped_spline_second_derivatives(const std::vector<double>& t,
                                                      const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> lower(n, 0.0), diag(n, 0.0), upper(n, 0.0), rhs(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) {
      const double h = t[i] - t[i - 1];
      lower[i] = h;
      diag[i] += 2.0 * h;
      rhs[i] -= 6.0 * (y[i] - y[i - 1]) / h;
    }
    if (i + 1 < n) {
      const double h = t[i + 1] - t[i];
      upper[i] = h;
      diag[i] += 2.0 * h;
      rhs[i] += 6.0 * (y[i + 1] - y[i]) / h;
    }
  }
  for (std::size_t i = 1; i < n; ++i) {
    const double w = lower[i] / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  std::vector<double> second(n);
  second[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) second[i] = (rhs[i] - upper[i] * second[i + 1]) / diag[i];
  return second;
}

// d/dt of T(rpy) applied to the rates: columns of T are Rz·Ry·e_x, Rz·e_y, e_z.
Vector3 rate_map_derivative_times_rates(const Vector3& rpy, const Vector3& rates) {
  const double sp = std::sin(rpy.y()), cp = std::cos(rpy.y());
  const double sy = std::sin(rpy.z()), cy = std::cos(rpy.z());
  const double dp = rates.y(), dy = rates.z();
  const Vector3 d_column_roll(-sy * cp * dy - cy * sp * dp, cy * cp * dy - sy * sp * dp, -cp * dp);
  const Vector3 d_column_pitch(-cy * dy, -sy * dy, 0.0);
  return d_column_roll * rates.x() + d_column_pitch * rates.y();
}

}  // namespace

SampledTrajectory::SampledTrajectory(std::vector<TimedPose> samples, double hold) : hold_(hold) {
  if (samples.size() < 2)
    throw ArgumentError("SampledTrajectory: needs at least 2 samples, got " +
                        std::to_string(samples.size()));
  if (!std::isfinite(hold) || hold < 0.0)
    throw ArgumentError("SampledTrajectory: hold must be finite and >= 0, got " +
                        format_number(hold));
  const double t0 = samples.front().time;
  times_.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i].time) || !samples[i].pose.allFinite())
      throw ArgumentError("SampledTrajectory: sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(samples[i].time > samples[i - 1].time))
      throw ArgumentError("SampledTrajectory: times must strictly increase (sample " +
                          std::to_string(i) + ")");
    times_.push_back(samples[i].time - t0);
  }
  if (!(times_.back() > 0.0) || !std::isfinite(times_.back()))
    throw ArgumentError("SampledTrajectory: the time span must be finite and > 0");

  splines_.resize(6);
  for (int c = 0; c < 6; ++c) {
    std::vector<double>& y = splines_[static_cast<std::size_t>(c)].value;
    y.reserve(samples.size());
    for (const TimedPose& s : samples) y.push_back(s.pose[c]);
    if (c >= 3)  // unwrap the angles: each within π of its predecessor
      for (std::size_t i = 1; i < y.size(); ++i) y[i] = y[i - 1] + wrap_angle(y[i] - y[i - 1]);
    splines_[static_cast<std::size_t>(c)].second = clamped_spline_second_derivatives(times_, y);
  }
}

std::size_t SampledTrajectory::interval_of(double t) const {
  const auto after = std::upper_bound(times_.begin() + 1, times_.end() - 1, t);
  return static_cast<std::size_t>(after - (times_.begin() + 1));
}

SampledTrajectory::Eval SampledTrajectory::evaluate(const Spline& s, std::size_t i,
                                                    double t) const {
  const double h = times_[i + 1] - times_[i];
  const double a = times_[i + 1] - t, b = t - times_[i];
  const double m0 = s.second[i], m1 = s.second[i + 1];
  const double c0 = s.value[i] / h - m0 * h / 6.0, c1 = s.value[i + 1] / h - m1 * h / 6.0;
  Eval e{};
  e.value = (m0 * a * a * a + m1 * b * b * b) / (6.0 * h) + c0 * a + c1 * b;
  e.rate = (m1 * b * b - m0 * a * a) / (2.0 * h) - c0 + c1;
  e.acceleration = (m0 * a + m1 * b) / h;
  e.jerk = (m1 - m0) / h;
  return e;
}

TrajectorySample SampledTrajectory::sample(double t) const {
  const bool before = t<0.0, after = t> times_.back();
  const double clamped = before ? 0.0 : (after ? times_.back() : t);
  const std::size_t i = interval_of(clamped);
  Vector6 value, rate, acceleration;
  for (int c = 0; c < 6; ++c) {
    const Eval e = evaluate(splines_[static_cast<std::size_t>(c)], i, clamped);
    value[c] = e.value;
    rate[c] = e.rate;
    acceleration[c] = e.acceleration;
  }
  TrajectorySample out;
  out.pose.head<3>() = value.head<3>();
  const Vector3 rpy = value.tail<3>();
  out.rotation = rotation_from_rpy(rpy);
  out.pose.tail<3>() = rpy_from_rotation(out.rotation);
  if (before || after) return out;  // at rest at both ends (clamped spline), then held
  const Matrix3 rate_map = angular_velocity_from_rpy_rates(rpy);
  const Vector3 rpy_rate = rate.tail<3>();
  out.velocity.head<3>() = rate.head<3>();
  out.velocity.tail<3>() = rate_map * rpy_rate;
  out.acceleration.head<3>() = acceleration.head<3>();
  out.acceleration.tail<3>() =
      rate_map * acceleration.tail<3>() + rate_map_derivative_times_rates(rpy, rpy_rate);
  return out;
}

PeakRates SampledTrajectory::peak_rates(int points_per_interval) const {
  PeakRates peak;
  auto keep = [](double value, double time, double& best, double& best_time) {
    if (value > best) best = value, best_time = time;
  };
  const int points = std::max(points_per_interval, 2);
  for (std::size_t i = 0; i + 1 < times_.size(); ++i) {
    const double h = times_[i + 1] - times_[i];
    Vector3 jerk;
    for (int c = 0; c < 3; ++c)
      jerk[c] = evaluate(splines_[static_cast<std::size_t>(c)], i, times_[i]).jerk;
    keep(jerk.norm(), times_[i], peak.linear_jerk, peak.linear_jerk_time);
    Vector3 previous_angular_acceleration = Vector3::Zero();
    double previous_time = 0.0;
    for (int k = 0; k <= points; ++k) {
      // Inside the interval: both ends included, the end through this interval's polynomial.
      const double t = k == points ? times_[i + 1] : times_[i] + h * k / points;
      Vector6 value, rate, acceleration;
      for (int c = 0; c < 6; ++c) {
        const Eval e = evaluate(splines_[static_cast<std::size_t>(c)], i, t);
        value[c] = e.value, rate[c] = e.rate, acceleration[c] = e.acceleration;
      }
      const Vector3 rpy = value.tail<3>(), rpy_rate = rate.tail<3>();
      const Matrix3 rate_map = angular_velocity_from_rpy_rates(rpy);
      const Vector3 angular_acceleration =
          rate_map * acceleration.tail<3>() + rate_map_derivative_times_rates(rpy, rpy_rate);
      keep(rate.head<3>().norm(), t, peak.linear_velocity, peak.linear_velocity_time);
      keep(acceleration.head<3>().norm(), t, peak.linear_acceleration,
           peak.linear_acceleration_time);
      keep((rate_map * rpy_rate).norm(), t, peak.angular_velocity, peak.angular_velocity_time);
      keep(angular_acceleration.norm(), t, peak.angular_acceleration,
           peak.angular_acceleration_time);
      // ω̈ inside the interval by differences of ω̇ (smooth there; kinks only at knots).
      if (k > 0)
        keep((angular_acceleration - previous_angular_acceleration).norm() / (t - previous_time), t,
             peak.angular_jerk, peak.angular_jerk_time);
      previous_angular_acceleration = angular_acceleration;
      previous_time = t;
    }
  }
  return peak;
}

}  // namespace cdpr::trajectory
