#pragma once
//! A trajectory through timed poses (for example a recorded task read from a CSV file):
//! each of x, y, z, roll, pitch, yaw is a clamped cubic spline through the samples, at rest at the
//! first and the last sample (zero end velocities). Velocities and accelerations are the spline's
//! derivatives: continuous, with piecewise-constant jerk. Orientation: the spline runs on the
//! Euler angles (the contract's R = Rz(yaw)·Ry(pitch)·Rx(roll)), unwrapped so that consecutive
//! samples differ by less than π; ω = T(rpy)·d(rpy)/dt and ω̇ = T·d²(rpy)/dt² + Ṫ·d(rpy)/dt,
//! world frame. Times are shifted so that the first sample is at t = 0; after the last sample its
//! pose is held for `hold` s.
#include <vector>

#include "cdpr/trajectory/line_trajectory.hpp"
#include "cdpr/trajectory/trajectory.hpp"

namespace cdpr::trajectory {

struct TimedPose {
  double time = 0.0;                     //!< s
  PoseVector pose = PoseVector::Zero();  //!< [x y z roll pitch yaw] (m, rad)
};

//! The largest rates of the interpolated motion and when they occur (s).
struct PeakRates {
  double linear_velocity = 0.0, linear_velocity_time = 0.0;            //!< |ṗ|, m/s
  double linear_acceleration = 0.0, linear_acceleration_time = 0.0;    //!< |p̈|, m/s²
  double linear_jerk = 0.0, linear_jerk_time = 0.0;                    //!< |p⃛|, m/s³
  double angular_velocity = 0.0, angular_velocity_time = 0.0;          //!< |ω|, rad/s
  double angular_acceleration = 0.0, angular_acceleration_time = 0.0;  //!< |ω̇|, rad/s²
  double angular_jerk = 0.0, angular_jerk_time = 0.0;                  //!< |ω̈|, rad/s³
};

class SampledTrajectory final : public Trajectory {
 public:
  //! Throws cdpr::ArgumentError for fewer than 2 samples, non-finite values or times that do not
  //! strictly increase.
  SampledTrajectory(std::vector<TimedPose> samples, double hold = 0.0);

  double duration() const override { return times_.back() + hold_; }
  double motion_duration() const { return times_.back(); }  //!< s, the last sample's time
  TrajectorySample sample(double t) const override;
  //! The (shifted) sample times.
  std::vector<double> knot_times() const override { return times_; }

  //! Peaks over the motion: exact at the knots, and at `points_per_interval` evenly spaced
  //! points inside each interval (the linear jerk is constant per interval, so exact).
  PeakRates peak_rates(int points_per_interval = 32) const;

 private:
  // One coordinate's clamped cubic spline: value, first and second derivative at each knot.
  struct Spline {
    std::vector<double> value, second;  //!< y_i and y''_i at the knots
  };
  struct Eval {
    double value, rate, acceleration, jerk;
  };
  Eval evaluate(const Spline& s, std::size_t interval, double t) const;
  std::size_t interval_of(double t) const;

  std::vector<double> times_;
  std::vector<Spline> splines_;  //!< 6: x, y, z, roll, pitch, yaw (unwrapped)
  double hold_ = 0.0;
};

}  // namespace cdpr::trajectory
