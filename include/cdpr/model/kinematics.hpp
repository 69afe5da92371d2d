#pragma once
//! Cable kinematics: vectors, lengths, unit vectors and the wrench matrix W.
//!
//! Conventions (docs/conventions.md): u_i is the unit vector from the attachment point B_i to the
//! drawing point A_i (a cable pulls the platform towards its anchor); the wrench of the cables at
//! the reference point, world frame, is f = W·τ with column i of W = [u_i; (R·b_i) × u_i]; the
//! cable length rates are l̇ = −Wᵀ·ẋ with ẋ = [ṗ; ω_world].
//!
//! A cable over a swivel pulley (RobotModel::pulley_radii() > 0) leaves the pulley at its leaving
//! point L_i instead of A_i: u_i points from B_i to L_i and l_i includes the arc wrapped on the
//! rim (docs/geometry.md). The arc adds nothing to l̇ beyond −Wᵀ·ẋ (the classic unwinding
//! result), so W and the velocity map keep their form.
#include "cdpr/model/pose.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::model {

//! Everything kinematic at one pose; sized once by make_cable_state(), then refilled in place.
struct CableState {
  Matrix3X attachments_world;  //!< R·b_i (m, world frame, from the reference point)
  Matrix3X vectors_world;      //!< L_i − (p + R·b_i), m (L_i = A_i without pulley)
  VectorX lengths;         //!< l_i = |L_i − B_i| + r_i·wrap_i, m (|A_i − B_i| without pulley)
  Matrix3X unit_vectors;   //!< u_i = vectors_world / |vectors_world|
  Matrix6X wrench_matrix;  //!< W, 6×m
  Matrix3X leaving_points_world;  //!< L_i, m, world frame: where the straight cable starts
  VectorX wrap_angles;            //!< rad in [0, 2π), the arc on the pulley (0 without pulley)
};

//! Where a cable leaves a swivel pulley for an attachment point, all in the world frame.
struct PulleyWrap {
  Vector3 leaving_point = Vector3::Zero();  //!< m, the tangent point the straight cable starts at
  Vector3 centre = Vector3::Zero();         //!< m, the pulley's centre once swivelled
  double wrap_angle = 0.0;       //!< rad in [0, 2π), from the entry to the leaving point
  double straight_length = 0.0;  //!< m, |leaving_point − attachment|
};

//! The pulley's geometry for a cable entering at `entry_point` along the unit `axis` (its swivel
//! axis) over a rim of `radius` (m, > 0) to `attachment` (world frame). Returns false (and leaves
//! `wrap` unspecified) when undefined: the attachment on or inside the pulley's circle. When the
//! attachment lies on the axis any swivel angle gives the same length; one is chosen.
bool wrap_pulley(const Vector3& entry_point, const Vector3& axis, double radius,
                 const Vector3& attachment, PulleyWrap& wrap) noexcept;

CableState make_cable_state(const RobotModel& model);

//! Fills `state` (must come from make_cable_state for this model; allocates nothing). Throws
//! cdpr::ArgumentError if a cable has zero length (B_i on A_i) or, with a pulley, its attachment
//! lies on or inside the pulley's circle.
void compute_cable_state(const RobotModel& model, const PlatformPose& pose, CableState& state);

//! Convenience: a new CableState at a pose.
CableState cable_state(const RobotModel& model, const PlatformPose& pose);

//! l̇ = −Wᵀ·ẋ (m/s).
void cable_length_rates(const CableState& state, const TwistVector& twist, VectorX& rates);

}  // namespace cdpr::model
