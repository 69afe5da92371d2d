#pragma once
//! Rotations and the contract's Euler convention: R = Rz(yaw)·Ry(pitch)·Rx(roll), angles
//! [roll, pitch, yaw] in rad. Angular velocities are world-frame vectors.
#include "cdpr/core/types.hpp"

namespace cdpr {

//! Skew-symmetric matrix: skew(a)·b = a × b.
Matrix3 skew(const Vector3& a);

//! R = Rz(yaw)·Ry(pitch)·Rx(roll).
Matrix3 rotation_from_rpy(const Vector3& rpy);

//! Inverse of rotation_from_rpy with pitch in [−π/2, π/2], roll and yaw in (−π, π]. At the
//! singularity (|cos pitch| ≈ 0) roll is set to 0 and yaw absorbs the rotation about z.
Vector3 rpy_from_rotation(const Matrix3& R);

//! T(rpy) with ω_world = T(rpy)·d(rpy)/dt. det T = cos(pitch).
Matrix3 angular_velocity_from_rpy_rates(const Vector3& rpy);

//! The inverse map d(rpy)/dt = T⁻¹(rpy)·ω_world, with its singularity reported, not hidden.
struct RpyRateMap {
  Matrix3 matrix = Matrix3::Zero();  //!< T⁻¹; zero when singular
  double cos_pitch = 1.0;            //!< distance to the singularity (0 there)
  bool singular = false;             //!< |cos pitch| < tolerance: T⁻¹ does not exist
};
RpyRateMap rpy_rates_from_angular_velocity(const Vector3& rpy, double tolerance = 1e-9);

//! Exponential map: the rotation by |phi| about phi/|phi| (rotation vector, rad).
Matrix3 rotation_from_vector(const Vector3& phi);

//! Logarithm map: the rotation vector phi with rotation_from_vector(phi) = R, |phi| ≤ π.
Vector3 rotation_vector(const Matrix3& R);

//! The rotation angle of R in [0, π], accurate near 0 and near π.
double rotation_angle(const Matrix3& R);

//! Nearest rotation to a matrix that has drifted from SO(3) (polar decomposition by SVD).
Matrix3 orthonormalize(const Matrix3& R);

//! Wraps an angle to (−π, π].
double wrap_angle(double angle);

}  // namespace cdpr
