#pragma once
//! The two ends of cable i's free span at one pose, world frame (m): where the platform holds it
//! and where it leaves the frame. The free span is the chord of CableState (vectors_world runs from
//! the attachment to the fixed end), so a model whose cables leave over pulleys moves the fixed end
//! with it; the sagging-cable code asks only these two functions.
#include "cdpr/model/kinematics.hpp"

namespace cdpr::model {

//! B_i = p + R·b_i.
inline Vector3 cable_attachment_end(const PlatformPose& pose, const CableState& state,
                                    Eigen::Index i) {
  return pose.position_world + state.attachments_world.col(i);
}

//! The fixed end of the free span: the anchor A_i (or a pulley's leaving point).
inline Vector3 cable_fixed_end(const PlatformPose& pose, const CableState& state, Eigen::Index i) {
  return cable_attachment_end(pose, state, i) + state.vectors_world.col(i);
}

}  // namespace cdpr::model
