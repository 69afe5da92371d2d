#pragma once
//! Time-optimal rest-to-rest 1-D motion under |v| ≤ v_max, |a| ≤ a_max, |j| ≤ j_max: the 7-phase
//! jerk-limited ("S-curve") profile, including the short moves where v_max or a_max is never
//! reached. Knows nothing of robots.
#include <array>

namespace cdpr::trajectory {

struct ProfileLimits {
  double max_velocity = 0.0;      //!< > 0
  double max_acceleration = 0.0;  //!< > 0
  double max_jerk = 0.0;          //!< > 0
};

struct ProfileSample {
  double position = 0.0, velocity = 0.0, acceleration = 0.0, jerk = 0.0;
};

class JerkLimitedProfile {
 public:
  //! From 0 to `distance` (≥ 0). Throws cdpr::ArgumentError on non-positive limits.
  JerkLimitedProfile(double distance, ProfileLimits limits);

  double duration() const { return t_.back(); }
  double distance() const { return distance_; }
  //! Phase end times t_1 … t_7 (s); constant-jerk phases: +j, 0, −j, 0, −j, 0, +j.
  const std::array<double, 8>& phase_times() const { return t_; }
  double peak_velocity() const { return v_peak_; }
  double peak_acceleration() const { return a_peak_; }

  //! At time t (clamped to [0, duration]: at rest before and after).
  ProfileSample sample(double t) const;

 private:
  double distance_, j_, a_peak_, v_peak_;
  std::array<double, 8> t_{};
  std::array<ProfileSample, 8> start_{};  //!< state at the start of each phase
};

}  // namespace cdpr::trajectory
