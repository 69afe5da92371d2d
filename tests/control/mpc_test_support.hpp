#pragma once
//! Helpers of the MPC tests: the stand-in facade robot built in code (so these tests do not depend
//! on the YAML loader), states, and an independent RK4 integration of eq. (1).
#include <memory>

#include "cdpr/control/controller.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "support/standin.hpp"

namespace cdpr::test {

inline control::PlatformState state_at(const PoseVector& pose, const TwistVector& twist) {
  control::PlatformState s;
  s.pose = model::PlatformPose::from_vector(pose);
  s.pose_vector = pose;
  s.twist = twist;
  return s;
}

//! Nonlinear dynamics (eq. 1) integrated with classical RK4 on (p, R as a 3×3 matrix, ṗ, ω),
//! Ṙ = ω̂·R, tensions and the external wrench held; R re-orthonormalised at the end.
struct RigidState {
  Vector3 position = Vector3::Zero();
  Matrix3 rotation = Matrix3::Identity();
  TwistVector twist = TwistVector::Zero();
};

inline void rk4_step(const model::RobotModel& robot, RigidState& s, const VectorX& tensions,
                     const Vector6& external_wrench, double h) {
  model::CableState cables = model::make_cable_state(robot);
  model::DynamicsTerms terms;
  struct Rate {
    Vector3 dp;
    Matrix3 dR;
    Vector6 dtwist;
  };
  const auto rate = [&](const RigidState& x) {
    model::PlatformPose pose{x.position, x.rotation};
    model::compute_cable_state(robot, pose, cables);
    model::compute_dynamics(robot, pose, x.twist, terms);
    Rate r;
    r.dp = x.twist.head<3>();
    r.dR = skew(x.twist.tail<3>()) * x.rotation;
    r.dtwist = model::forward_dynamics(terms, cables.wrench_matrix * tensions + external_wrench);
    return r;
  };
  const auto add = [](const RigidState& x, const Rate& r, double a) {
    RigidState y;
    y.position = x.position + a * r.dp;
    y.rotation = x.rotation + a * r.dR;
    y.twist = x.twist + a * r.dtwist;
    return y;
  };
  const Rate k1 = rate(s);
  const Rate k2 = rate(add(s, k1, 0.5 * h));
  const Rate k3 = rate(add(s, k2, 0.5 * h));
  const Rate k4 = rate(add(s, k3, h));
  s.position += h / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
  s.rotation += h / 6.0 * (k1.dR + 2.0 * k2.dR + 2.0 * k3.dR + k4.dR);
  s.twist += h / 6.0 * (k1.dtwist + 2.0 * k2.dtwist + 2.0 * k3.dtwist + k4.dtwist);
  s.rotation = orthonormalize(s.rotation);
}

inline control::PlatformState to_platform_state(const RigidState& s) {
  control::PlatformState out;
  out.pose = {s.position, s.rotation};
  out.pose_vector = out.pose.to_vector();
  out.twist = s.twist;
  return out;
}

}  // namespace cdpr::test
