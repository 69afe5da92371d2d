#pragma once
//! Seeded random robots and poses for the model tests: anchors on the faces of a 10 × 10 × 10 m
//! frame, attachments inside a 1 m platform box, a random rigid body.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <random>

#include "cdpr/core/rotation.hpp"
#include "cdpr/model/pose.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::test {

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Vector3 uniform_vector(std::mt19937& rng, double lo, double hi) {
  return {uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi)};
}

//! A random rotation (uniform enough for tests: random axis, angle up to π).
inline Matrix3 random_rotation(std::mt19937& rng) {
  Vector3 axis = uniform_vector(rng, -1.0, 1.0);
  if (axis.norm() < 1e-3) axis = Vector3::UnitZ();
  return rotation_from_vector(axis.normalized() * uniform(rng, 0.0, 3.1));
}

inline model::RobotDescription random_robot_description(std::mt19937& rng, int num_cables) {
  model::RobotDescription d;
  d.name = "random";
  d.gravity = 9.81;
  d.mass = uniform(rng, 10.0, 2000.0);
  d.com_platform = uniform_vector(rng, -0.5, 0.5);
  const Matrix3 Q = random_rotation(rng);
  const Vector3 principal = uniform_vector(rng, 1.0, 500.0);
  d.inertia_com_platform = Q * principal.asDiagonal() * Q.transpose();
  d.inertia_com_platform =
      0.5 * (d.inertia_com_platform + d.inertia_com_platform.transpose()).eval();
  for (int i = 0; i < num_cables; ++i) {
    model::CableDescription c;
    // A point on a random face of the box [-5, 5]² × [0, 10].
    Vector3 a(uniform(rng, -5.0, 5.0), uniform(rng, -5.0, 5.0), uniform(rng, 0.0, 10.0));
    const int face = std::uniform_int_distribution<int>(0, 5)(rng);
    const int axis = face / 2;
    const double bound = (face % 2 == 0) ? (axis == 2 ? 0.0 : -5.0) : (axis == 2 ? 10.0 : 5.0);
    a[axis] = bound;
    c.anchor_world = a;
    c.attachment_platform = uniform_vector(rng, -0.5, 0.5);
    c.tension_min = uniform(rng, 0.0, 100.0);
    c.tension_max = c.tension_min + uniform(rng, 100.0, 10000.0);
    d.cables.push_back(c);
  }
  return d;
}

inline int random_cable_count(std::mt19937& rng) {
  return std::uniform_int_distribution<int>(6, 12)(rng);
}

//! A pose inside the frame, away from the anchors, orientation up to ±0.6 rad per Euler angle.
inline PoseVector random_pose_vector(std::mt19937& rng) {
  PoseVector x;
  x << uniform(rng, -1.5, 1.5), uniform(rng, -1.5, 1.5), uniform(rng, 3.5, 6.5),
      uniform(rng, -0.6, 0.6), uniform(rng, -0.6, 0.6), uniform(rng, -0.6, 0.6);
  return x;
}

}  // namespace cdpr::test
