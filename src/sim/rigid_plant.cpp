#include "cdpr/sim/rigid_plant.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "cdpr/core/rotation.hpp"

namespace cdpr::sim {

// Defined here, next to its first user, as before the plants were split (dexp.hpp).
Vector3 dexp_inverse(const Vector3& theta, const Vector3& omega) {
  const double angle2 = theta.squaredNorm();
  double coefficient;  // (1 − (a/2)·cot(a/2)) / a²
  if (angle2 < 1e-6) {
    // Series 1/12 + a²/720 + a⁴/30240: the closed form cancels catastrophically near 0.
    coefficient = 1.0 / 12.0 + angle2 * (1.0 / 720.0 + angle2 / 30240.0);
  } else {
    const double angle = std::sqrt(angle2);
    const double half = 0.5 * angle;
    coefficient = (1.0 - half * std::cos(half) / std::sin(half)) / angle2;
  }
  const Vector3 cross = theta.cross(omega);
  return omega - 0.5 * cross + coefficient * theta.cross(cross);
}

RigidPlant::RigidPlant(const model::RobotModel& model)
    : model_(model), cables_(model::make_cable_state(model)) {}

void RigidPlant::set_state(const model::PlatformPose& pose, const TwistVector& twist) {
  pose_ = pose;
  twist_ = twist;
}

Vector6 RigidPlant::acceleration(const model::PlatformPose& pose, const TwistVector& twist,
                                 const VectorX& tensions, const Vector6& external_wrench) {
  // A state that has blown up has no cable geometry; let NaN propagate to the divergence guard
  // instead of asking the kinematics for lengths of undefined cables.
  if (!pose.position_world.allFinite() || !pose.rotation.allFinite() || !twist.allFinite() ||
      !tensions.allFinite() || !external_wrench.allFinite())
    return Vector6::Constant(std::numeric_limits<double>::quiet_NaN());
  model::compute_cable_state(model_, pose, cables_);
  model::compute_dynamics(model_, pose, twist, dynamics_);
  const Vector6 wrench = cables_.wrench_matrix * tensions + external_wrench;
  return model::forward_dynamics(dynamics_, wrench);
}

void RigidPlant::step(double h, const VectorX& tensions, const Vector6& external_wrench) {
  // RKMK4: stage k evaluates at (p_n + c_k·h·v_{k−1}, exp(c_k·h·θ̇_{k−1})·R_n, ẋ_n + c_k·h·a_{k−1})
  // with θ̇ = dexp⁻¹_θ(ω) at that stage's θ; weights 1/6, 1/3, 1/3, 1/6.
  const Vector3 p0 = pose_.position_world;
  const Matrix3 R0 = pose_.rotation;
  const TwistVector v0 = twist_;
  model::PlatformPose stage_pose;

  // Stage 1 (θ = 0, dexp⁻¹ = identity).
  const Vector6 a1 = acceleration(pose_, v0, tensions, external_wrench);
  const Vector3 pd1 = v0.head<3>();
  const Vector3 th1 = v0.tail<3>();

  // Stage 2.
  Vector3 theta = 0.5 * h * th1;
  stage_pose.position_world = p0 + 0.5 * h * pd1;
  stage_pose.rotation = rotation_from_vector(theta) * R0;
  const TwistVector v2 = v0 + 0.5 * h * a1;
  const Vector6 a2 = acceleration(stage_pose, v2, tensions, external_wrench);
  const Vector3 pd2 = v2.head<3>();
  const Vector3 th2 = dexp_inverse(theta, v2.tail<3>());

  // Stage 3.
  theta = 0.5 * h * th2;
  stage_pose.position_world = p0 + 0.5 * h * pd2;
  stage_pose.rotation = rotation_from_vector(theta) * R0;
  const TwistVector v3 = v0 + 0.5 * h * a2;
  const Vector6 a3 = acceleration(stage_pose, v3, tensions, external_wrench);
  const Vector3 pd3 = v3.head<3>();
  const Vector3 th3 = dexp_inverse(theta, v3.tail<3>());

  // Stage 4.
  theta = h * th3;
  stage_pose.position_world = p0 + h * pd3;
  stage_pose.rotation = rotation_from_vector(theta) * R0;
  const TwistVector v4 = v0 + h * a3;
  const Vector6 a4 = acceleration(stage_pose, v4, tensions, external_wrench);
  const Vector3 pd4 = v4.head<3>();
  const Vector3 th4 = dexp_inverse(theta, v4.tail<3>());

  const double w = h / 6.0;
  pose_.position_world = p0 + w * (pd1 + 2.0 * pd2 + 2.0 * pd3 + pd4);
  pose_.rotation = rotation_from_vector(w * (th1 + 2.0 * th2 + 2.0 * th3 + th4)) * R0;
  twist_ = v0 + w * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
}

void RigidPlant::advance(double t, double period, int substeps, const VectorX& tensions,
                         const std::vector<Disturbance>& disturbances) {
  const double h = period / static_cast<double>(substeps);
  for (int j = 0; j < substeps; ++j) {
    poll_before_substep(j);
    const double midpoint = t + (static_cast<double>(j) + 0.5) * h;
    step(h, tensions, disturbance_at(disturbances, midpoint));
  }
}

bool RigidPlant::state_is_finite() const {
  return pose_.position_world.allFinite() && pose_.rotation.allFinite() && twist_.allFinite();
}

}  // namespace cdpr::sim
