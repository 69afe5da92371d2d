#pragma once
//! Platform pose as position + rotation matrix. The plant integrates orientation on SO(3); the
//! Euler vector of the contract is only a view of it.
#include "cdpr/core/rotation.hpp"
#include "cdpr/core/types.hpp"

namespace cdpr::model {

struct PlatformPose {
  Vector3 position_world = Vector3::Zero();  //!< reference point, m, world frame
  Matrix3 rotation = Matrix3::Identity();    //!< platform → world

  static PlatformPose from_vector(const PoseVector& x) {
    return {x.head<3>(), rotation_from_rpy(x.tail<3>())};
  }
  PoseVector to_vector() const {
    PoseVector x;
    x << position_world, rpy_from_rotation(rotation);
    return x;
  }
};

}  // namespace cdpr::model
