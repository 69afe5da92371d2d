#pragma once
//! One sample of a reference trajectory (what every Trajectory::sample returns).
#include "cdpr/core/types.hpp"

namespace cdpr::trajectory {

//! Reference at one time: world frame, ω and α world-frame angular velocity/acceleration.
struct TrajectorySample {
  PoseVector pose = PoseVector::Zero();    //!< [x y z roll pitch yaw], m and rad
  Matrix3 rotation = Matrix3::Identity();  //!< the same orientation as a rotation matrix
  Vector6 velocity = Vector6::Zero();      //!< [ṗ; ω], m/s and rad/s
  Vector6 acceleration = Vector6::Zero();  //!< [p̈; ω̇], m/s² and rad/s²
};

}  // namespace cdpr::trajectory
