#include "cdpr/trajectory/jerk_limited_profile.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::trajectory {
namespace {

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw ArgumentError(std::string("JerkLimitedProfile: ") + name +
                        " must be positive and finite, got " + format_number(value));
}

// Peak velocity v (m/s) of the time-optimal rest-to-rest move over `distance` (D). The
// acceleration half is the time-optimal rest→v transition; it covers d_acc(v) = v·t_acc(v)/2 with
//   t_acc(v) = v/A + A/J   when v ≥ A²/J (a_max reached),
//   t_acc(v) = 2·√(v/J)    otherwise (triangular acceleration, a_peak = √(v·J)).
// If 2·d_acc(V) ≤ D the move cruises at V. Otherwise v < V solves 2·d_acc(v) = D:
//   triangular (D ≤ 2A³/J²):  D = 2·v^{3/2}/√J          →  v = (D·√J / 2)^{2/3}
//   trapezoidal:              D = v²/A + v·A/J          →  v = (−A²/J + √(A⁴/J² + 4·A·D)) / 2
double optimal_peak_velocity(double distance, const ProfileLimits& lim) {
  const double V = lim.max_velocity, A = lim.max_acceleration, J = lim.max_jerk;
  const double v_corner = A * A / J;  // the smallest v whose transition reaches a_max
  const double t_acc_v = V >= v_corner ? V / A + A / J : 2.0 * std::sqrt(V / J);
  if (distance >= V * t_acc_v) return V;  // 2·d_acc(V) = V·t_acc(V)
  if (distance <= 2.0 * A * A * A / (J * J))
    return std::cbrt(std::pow(distance * std::sqrt(J) / 2.0, 2.0));
  const double b = v_corner;
  return 0.5 * (-b + std::sqrt(b * b + 4.0 * A * distance));
}

}  // namespace

JerkLimitedProfile::JerkLimitedProfile(double distance, ProfileLimits limits)
    : distance_(distance), j_(limits.max_jerk), a_peak_(0.0), v_peak_(0.0) {
  require_positive(limits.max_velocity, "max_velocity");
  require_positive(limits.max_acceleration, "max_acceleration");
  require_positive(limits.max_jerk, "max_jerk");
  if (!(distance >= 0.0) || !std::isfinite(distance))
    throw ArgumentError("JerkLimitedProfile: distance must be finite and >= 0, got " +
                        format_number(distance));
  t_.fill(0.0);
  start_.fill(ProfileSample{});
  if (distance == 0.0) return;  // at rest: duration 0

  const double J = limits.max_jerk;
  v_peak_ = std::min(optimal_peak_velocity(distance, limits), limits.max_velocity);
  a_peak_ = std::min(limits.max_acceleration, std::sqrt(v_peak_ * J));
  const double t_jerk = a_peak_ / J;                                     // phases 1, 3, 5, 7
  const double t_const_acc = std::max(0.0, v_peak_ / a_peak_ - t_jerk);  // phases 2, 6
  const double d_acc = 0.5 * v_peak_ * (2.0 * t_jerk + t_const_acc);  // by the S-curve's symmetry
  const double t_cruise = std::max(0.0, (distance - 2.0 * d_acc) / v_peak_);  // phase 4

  const std::array<double, 7> lengths{t_jerk, t_const_acc, t_jerk, t_cruise,
                                      t_jerk, t_const_acc, t_jerk};
  const std::array<double, 7> jerks{J, 0.0, -J, 0.0, -J, 0.0, J};
  for (std::size_t k = 0; k < 7; ++k) t_[k + 1] = t_[k] + lengths[k];

  // Phase start states by exact cubic integration; the mid-points where the formulas give exact
  // values (a = ±a_peak, v = v_peak, a = 0 at the cruise) are imposed so rounding does not drift.
  ProfileSample s{};
  for (std::size_t k = 0; k < 7; ++k) {
    s.jerk = jerks[k];
    start_[k] = s;
    const double h = lengths[k];
    ProfileSample e;
    e.position = s.position + h * (s.velocity + h * (s.acceleration / 2.0 + h * s.jerk / 6.0));
    e.velocity = s.velocity + h * (s.acceleration + h * s.jerk / 2.0);
    e.acceleration = s.acceleration + h * s.jerk;
    if (k == 0 || k == 1) e.acceleration = a_peak_;
    if (k == 2 || k == 3) e.acceleration = 0.0, e.velocity = v_peak_;
    if (k == 4 || k == 5) e.acceleration = -a_peak_;
    s = e;
  }
  start_[7] = ProfileSample{distance, 0.0, 0.0, 0.0};
}

ProfileSample JerkLimitedProfile::sample(double t) const {
  if (!(t > 0.0)) return ProfileSample{};  // at rest before the start (and for NaN)
  if (t >= t_[7]) return start_[7];
  // The last phase starting at or before t; it has positive length since t < t_[7].
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const auto k = static_cast<std::size_t>(it - t_.begin()) - 1;
  const ProfileSample& s = start_[k];
  const double h = t - t_[k];
  ProfileSample out;
  out.jerk = s.jerk;
  out.acceleration = s.acceleration + h * s.jerk;
  out.velocity = s.velocity + h * (s.acceleration + h * s.jerk / 2.0);
  out.position = s.position + h * (s.velocity + h * (s.acceleration / 2.0 + h * s.jerk / 6.0));
  return out;
}

}  // namespace cdpr::trajectory
