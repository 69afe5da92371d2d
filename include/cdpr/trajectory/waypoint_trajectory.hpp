#pragma once
//! Rest-to-rest legs through a list of poses: leg k is the LineTrajectory from waypoint k to
//! waypoint k+1 (time-optimal under the same bounds, at rest at both ends), the legs run back to
//! back, and the last waypoint is held for `hold` s. With two waypoints it is exactly the
//! LineTrajectory from the first to the second (same samples, bit for bit).
#include <vector>

#include "cdpr/trajectory/line_trajectory.hpp"
#include "cdpr/trajectory/trajectory.hpp"

namespace cdpr::trajectory {

struct WaypointTrajectoryConfig {
  std::vector<PoseVector> waypoints;  //!< ≥ 2 poses [x y z roll pitch yaw] (m, rad)
  ProfileLimits limits;               //!< of every leg (m/s, m/s², m/s³)
  ProfileLimits rotation_limits{0.0, 0.0,
                                0.0};  //!< of pure-rotation legs; see LineTrajectoryConfig
  double hold = 0.0;                   //!< s at the last waypoint after arrival
};

class WaypointTrajectory final : public Trajectory {
 public:
  //! Throws cdpr::ArgumentError for fewer than 2 waypoints or a leg LineTrajectory refuses.
  explicit WaypointTrajectory(const WaypointTrajectoryConfig& config);

  double duration() const override { return duration_; }  //!< s, all legs and the hold
  TrajectorySample sample(double t) const override;
  //! Arrival time at each waypoint (s): 0 for the first, then the end of each leg.
  std::vector<double> knot_times() const override { return arrival_times_; }

  int num_legs() const { return static_cast<int>(legs_.size()); }
  const LineTrajectory& leg(int k) const { return legs_.at(static_cast<std::size_t>(k)); }

 private:
  std::vector<LineTrajectory> legs_;
  std::vector<double> arrival_times_;  //!< size legs + 1
  double duration_ = 0.0;
};

}  // namespace cdpr::trajectory
