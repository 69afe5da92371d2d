#pragma once
//! Straight line from a start pose to a goal pose, time-optimal under the jerk-limited profile on
//! the path length (linear limits in m/s, m/s², m/s³). The orientation is interpolated along the
//! same normalised profile by the geodesic (slerp) from the start to the goal orientation: held
//! constant when both are equal, as in the paper. After arrival the goal is held for `hold` s.
#include "cdpr/core/types.hpp"
#include "cdpr/trajectory/jerk_limited_profile.hpp"
#include "cdpr/trajectory/trajectory.hpp"
#include "cdpr/trajectory/trajectory_sample.hpp"

namespace cdpr::trajectory {

struct LineTrajectoryConfig {
  PoseVector start = PoseVector::Zero();  //!< [x y z roll pitch yaw]
  PoseVector goal = PoseVector::Zero();
  ProfileLimits limits;
  //! For a pure rotation (start and goal at the same position) the profile runs on the rotation
  //! angle with these limits (rad/s, rad/s², rad/s³). Defaults: the linear limits' numbers.
  ProfileLimits rotation_limits{0.0, 0.0, 0.0};
  double hold = 0.0;  //!< s at the goal after arrival
};

class LineTrajectory final : public Trajectory {
 public:
  explicit LineTrajectory(const LineTrajectoryConfig& config);

  double motion_duration() const { return profile_.duration(); }  //!< s, arrival time
  double duration() const override {
    return profile_.duration() + hold_;
  }  //!< s, including the hold
  const JerkLimitedProfile& profile() const { return profile_; }

  TrajectorySample sample(double t) const override;

 private:
  LineTrajectoryConfig config_;
  JerkLimitedProfile profile_;
  double length_ = 0.0;  //!< profile distance (m, or rad for a pure rotation)
  Vector3 direction_;    //!< unit, world frame (zero for a pure rotation)
  Matrix3 rotation_start_;
  Vector3 rotation_axis_;        //!< unit, world frame
  double rotation_angle_ = 0.0;  //!< rad, start → goal
  double hold_ = 0.0;
};

}  // namespace cdpr::trajectory
