#pragma once
//! Cable kinematics: vectors, lengths, unit vectors and the wrench matrix W.
//!
//! Conventions (docs/conventions.md): u_i is the unit vector from the attachment point B_i to the
//! drawing point A_i (a cable pulls the platform towards its anchor); the wrench of the cables at
//! the reference point, world frame, is f = W·τ with column i of W = [u_i; (R·b_i) × u_i]; the
//! cable length rates are l̇ = −Wᵀ·ẋ with ẋ = [ṗ; ω_world].
#include "cdpr/model/pose.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::model {

//! Everything kinematic at one pose; sized once by make_cable_state(), then refilled in place.
struct CableState {
  Matrix3X attachments_world;  //!< R·b_i (m, world frame, from the reference point)
  Matrix3X vectors_world;      //!< A_i − (p + R·b_i), m
  VectorX lengths;             //!< l_i = |A_i − B_i|, m
  Matrix3X unit_vectors;       //!< u_i = vectors_world / l_i
  Matrix6X wrench_matrix;      //!< W, 6×m
};

CableState make_cable_state(const RobotModel& model);

//! Fills `state` (must come from make_cable_state for this model; allocates nothing). Throws
//! cdpr::ArgumentError if a cable has zero length (B_i on A_i).
void compute_cable_state(const RobotModel& model, const PlatformPose& pose, CableState& state);

//! Convenience: a new CableState at a pose.
CableState cable_state(const RobotModel& model, const PlatformPose& pose);

//! l̇ = −Wᵀ·ẋ (m/s).
void cable_length_rates(const CableState& state, const TwistVector& twist, VectorX& rates);

}  // namespace cdpr::model
