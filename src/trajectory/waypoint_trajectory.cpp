#include "cdpr/trajectory/waypoint_trajectory.hpp"

#include <algorithm>
#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::trajectory {

WaypointTrajectory::WaypointTrajectory(const WaypointTrajectoryConfig& config) {
  const std::size_t n = config.waypoints.size();
  if (n < 2)
    throw ArgumentError("WaypointTrajectory: needs at least 2 waypoints, got " + std::to_string(n));
  legs_.reserve(n - 1);
  arrival_times_.reserve(n);
  arrival_times_.push_back(0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    LineTrajectoryConfig leg;
    leg.start = config.waypoints[k];
    leg.goal = config.waypoints[k + 1];
    leg.limits = config.limits;
    leg.rotation_limits = config.rotation_limits;
    // Only the last leg holds: the others hand over at rest at their goal.
    leg.hold = k + 2 == n ? config.hold : 0.0;
    legs_.emplace_back(leg);
    arrival_times_.push_back(arrival_times_.back() + legs_.back().motion_duration());
  }
  duration_ = arrival_times_.back() + config.hold;
  // Two waypoints: the one leg's own duration, so the result is exactly that LineTrajectory's.
  if (n == 2) duration_ = legs_.front().duration();
}

TrajectorySample WaypointTrajectory::sample(double t) const {
  // The leg whose motion contains t; from the last arrival on, the last leg (it holds).
  // arrival_times_[k] is the start of leg k; the first leg also owns t < 0 (it clamps).
  const auto after = std::upper_bound(arrival_times_.begin() + 1, arrival_times_.end() - 1, t);
  const auto k = static_cast<std::size_t>(after - (arrival_times_.begin() + 1));
  // Leg 0 starts at exactly 0, so a two-waypoint trajectory samples its leg at t itself.
  if (k == 0) return legs_[0].sample(t);
  // From the leg's arrival time on it is at rest on its goal, whatever the rounding of the
  // accumulated start time.
  double local = t - arrival_times_[k];
  if (t >= arrival_times_[k + 1]) local = std::max(local, legs_[k].motion_duration());
  return legs_[k].sample(local);
}

}  // namespace cdpr::trajectory
