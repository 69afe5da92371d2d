#include "cdpr/model/dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace cdpr::model {

// Derivation (world frame, reference point P, c = R·c_platform from P to the CoM):
//   CoM acceleration  a = p̈ + ω̇ × c + ω × (ω × c)
//   force             F = m·a           = m·p̈ − m·ĉ·ω̇ + m·ω̂ω̂·c
//   moment about P    τ = I_w·ω̇ + ω × I_w·ω + c × F
//                       = m·ĉ·p̈ + (I_w + m·ĉĉᵀ)·ω̇ + ω̂·I_w·ω + m·ĉ·ω̂ω̂·c
// and ĉ·ω̂ω̂·c = ω̂·ĉĉᵀ·ω (Jacobi identity), so the velocity terms are [m·ω̂ω̂·c; ω̂·H·ω].
//
// Of the many C with that C·ẋ we take
//   C = [ 0   −m·(ω×c)^ ]
//       [ 0    ω̂·H      ]
// because it also makes Ṁ − 2C skew-symmetric (Ṁ from ċ = ω×c and Ḣ = ω̂H − Hω̂), the
// passivity property that energy-based controllers rely on. Check: −m·(ω×c)^·ω = m·ω×(ω×c).

void compute_mass_and_gravity(const RobotModel& model, const PlatformPose& pose,
                              DynamicsTerms& terms) {
  const double m = model.mass();
  const Matrix3& R = pose.rotation;
  const Vector3 c = R * model.com_platform();
  const Matrix3 c_hat = skew(c);
  const Matrix3 inertia_world = R * model.inertia_com_platform() * R.transpose();
  const Matrix3 H = inertia_world + m * c_hat * c_hat.transpose();

  terms.com_world = c;
  terms.inertia_ref_world = H;
  terms.mass_matrix.topLeftCorner<3, 3>() = m * Matrix3::Identity();
  terms.mass_matrix.topRightCorner<3, 3>() = -m * c_hat;
  terms.mass_matrix.bottomLeftCorner<3, 3>() = m * c_hat;
  terms.mass_matrix.bottomRightCorner<3, 3>() = H;

  const Vector3 weight(0.0, 0.0, -m * model.gravity());  // N, at the CoM
  terms.gravity_wrench.head<3>() = weight;
  terms.gravity_wrench.tail<3>() = c.cross(weight);
}

void compute_dynamics(const RobotModel& model, const PlatformPose& pose, const TwistVector& twist,
                      DynamicsTerms& terms) {
  compute_mass_and_gravity(model, pose, terms);
  const double m = model.mass();
  const Vector3 omega = twist.tail<3>();
  const Vector3& c = terms.com_world;
  const Matrix3& H = terms.inertia_ref_world;
  const Matrix3 omega_hat = skew(omega);

  terms.coriolis_matrix.leftCols<3>().setZero();
  terms.coriolis_matrix.topRightCorner<3, 3>() = -m * skew(omega.cross(c));
  terms.coriolis_matrix.bottomRightCorner<3, 3>() = omega_hat * H;

  terms.coriolis_wrench.head<3>() = m * omega.cross(omega.cross(c));
  terms.coriolis_wrench.tail<3>() = omega.cross(H * omega);
}

Vector6 forward_dynamics(const DynamicsTerms& terms, const Vector6& wrench) {
  // M is symmetric positive definite for any valid robot (mass > 0, inertia PD): Cholesky.
  const Eigen::LLT<Matrix6> llt(terms.mass_matrix);
  return llt.solve(terms.gravity_wrench + wrench - terms.coriolis_wrench);
}

}  // namespace cdpr::model
