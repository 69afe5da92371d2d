#pragma once
//! Helpers of the MPC tests: the stand-in facade robot built in code (so these tests do not depend
//! on the YAML loader), states, and an independent RK4 integration of eq. (1).
#include <memory>

#include "cdpr/control/controller.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

namespace cdpr::test {

//! robots/hephaestus_standin.yaml, written out (tension limits overridable).
inline model::RobotDescription standin_description(double tension_min = 100.0,
                                                   double tension_max = 14000.0) {
  model::RobotDescription d;
  d.name = "hephaestus-standin";
  d.gravity = 9.81;
  d.mass = 1000.0;
  d.com_platform = Vector3(0.0, 0.5, 0.0);
  d.inertia_com_platform = Vector3(400.0, 100.0, 400.0).asDiagonal();
  const double anchors[8][3] = {{0, -7, 13}, {4, -7, 13}, {0, 7, 13}, {4, 7, 13},
                                {0, -7, 0},  {4, -7, 0},  {0, 7, 0},  {4, 7, 0}};
  const double attachments[8][3] = {{-0.5, -1, -0.5}, {0.5, -1, -0.5}, {-0.5, 1, -0.5},
                                    {0.5, 1, -0.5},   {-0.5, -1, 0.5}, {0.5, -1, 0.5},
                                    {-0.5, 1, 0.5},   {0.5, 1, 0.5}};
  for (int i = 0; i < 8; ++i) {
    model::CableDescription c;
    c.anchor_world = Vector3(anchors[i][0], anchors[i][1], anchors[i][2]);
    c.attachment_platform = Vector3(attachments[i][0], attachments[i][1], attachments[i][2]);
    c.tension_min = tension_min;
    c.tension_max = tension_max;
    d.cables.push_back(c);
  }
  return d;
}

inline std::shared_ptr<const model::RobotModel> standin_robot(double tension_min = 100.0,
                                                              double tension_max = 14000.0) {
  return std::make_shared<const model::RobotModel>(standin_description(tension_min, tension_max));
}

//! scenarios/paper_disturbance.yaml's trajectory.
inline trajectory::LineTrajectoryConfig paper_trajectory() {
  trajectory::LineTrajectoryConfig c;
  c.start << 2.0, -1.0, 4.0, 0.0, 0.0, 0.0;
  c.goal << 2.0, 0.0, 4.5, 0.0, 0.0, 0.0;
  c.limits = {0.3, 0.3, 1.0};
  c.hold = 1.0;
  return c;
}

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
