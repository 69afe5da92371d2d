#include "cdpr/model/robot_model.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <utility>

#include "cdpr/core/error.hpp"

namespace cdpr::model {
namespace {

// Shared drawing points (several cables leaving one pulley, NIST RoboCrane) and shared
// attachment points (CAROCA) are legal, so points are not compared: only a zero-length cable at
// a pose is invalid, and that is a property of the pose (analysis::preflight, model::kinematics).
// Inertia symmetry is checked relative to its largest entry (files carry rounded decimals).
constexpr double kInertiaSymmetryRelTol = 1e-9;

std::string format_vector(const Vector3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) +
         "]";
}

std::string format_matrix(const Matrix3& m) {
  std::string s = "[";
  for (int r = 0; r < 3; ++r) {
    if (r > 0) s += ", ";
    s += format_vector(m.row(r).transpose());
  }
  return s + "]";
}

std::string cable_field(std::size_t index, const char* leaf) {
  return "cables[" + std::to_string(index) + "]." + leaf;
}

void check_finite_vector(const Vector3& v, const std::string& field) {
  if (!v.allFinite()) throw InputError(field, format_vector(v), "3 finite numbers");
}

void validate(const RobotDescription& d) {
  if (!std::isfinite(d.gravity) || d.gravity < 0.0)
    throw InputError("gravity", format_number(d.gravity), "a finite number >= 0 (m/s^2)");
  if (!std::isfinite(d.mass) || d.mass <= 0.0)
    throw InputError("platform.mass", format_number(d.mass), "a finite number > 0 (kg)");
  check_finite_vector(d.com_platform, "platform.com");
  // The dynamics use m·g and m·|c|²: both must be representable, not only m.
  if (!std::isfinite(d.mass * d.gravity) || !std::isfinite(d.mass * d.com_platform.squaredNorm()))
    throw InputError("platform.mass", format_number(d.mass),
                     "a mass whose weight m*g and moment m*|com|^2 are finite (kg)");

  const Matrix3& inertia = d.inertia_com_platform;
  if (!inertia.allFinite())
    throw InputError("platform.inertia", format_matrix(inertia), "finite numbers");
  const double scale = inertia.cwiseAbs().maxCoeff();
  if ((inertia - inertia.transpose()).cwiseAbs().maxCoeff() > kInertiaSymmetryRelTol * scale)
    throw InputError("platform.inertia", format_matrix(inertia), "a symmetric matrix");
  // Positive definite, with some margin so that M stays invertible in floating point.
  const Eigen::SelfAdjointEigenSolver<Matrix3> eigen(0.5 * (inertia + inertia.transpose()),
                                                     Eigen::EigenvaluesOnly);
  const double smallest = eigen.eigenvalues().minCoeff();
  if (!(smallest > 1e-12 * scale))
    throw InputError(
        "platform.inertia",
        format_matrix(inertia) + " (smallest eigenvalue " + format_number(smallest) + ")",
        "a positive definite matrix (kg*m^2)");

  if (d.cables.size() < 6)
    throw InputError("cables", std::to_string(d.cables.size()) + " cables",
                     "at least 6 cables (6 degrees of freedom)");

  for (std::size_t i = 0; i < d.cables.size(); ++i) {
    const CableDescription& c = d.cables[i];
    check_finite_vector(c.anchor_world, cable_field(i, "anchor"));
    check_finite_vector(c.attachment_platform, cable_field(i, "attachment"));
    if (!std::isfinite(c.tension_min) || c.tension_min < 0.0)
      throw InputError(cable_field(i, "tension.min"), format_number(c.tension_min),
                       "a finite number >= 0 (N)");
    if (!std::isfinite(c.tension_max) || !(c.tension_max > c.tension_min))
      throw InputError(cable_field(i, "tension.max"), format_number(c.tension_max),
                       "a finite number > tension.min = " + format_number(c.tension_min) + " (N)");
    if (!std::isfinite(c.length_offset))
      throw InputError(cable_field(i, "length_offset"), format_number(c.length_offset),
                       "a finite number (m)");
    if (c.has_pulley()) {
      if (!std::isfinite(c.pulley.radius) || !(c.pulley.radius > 0.0))
        throw InputError(cable_field(i, "pulley.radius"), format_number(c.pulley.radius),
                         "a finite number > 0 (m)");
      check_finite_vector(c.pulley.axis_world, cable_field(i, "pulley.axis"));
      if (!(c.pulley.axis_world.norm() > 0.0))
        throw InputError(cable_field(i, "pulley.axis"), format_vector(c.pulley.axis_world),
                         "a non-zero direction (the cable's direction entering the pulley)");
    }
  }
}

}  // namespace

RobotModel::RobotModel(RobotDescription description) : description_(std::move(description)) {
  validate(description_);
  const auto m = static_cast<Eigen::Index>(description_.cables.size());
  anchors_world_.resize(3, m);
  attachments_platform_.resize(3, m);
  tension_min_.resize(m);
  tension_max_.resize(m);
  length_offsets_.resize(m);
  pulley_radii_.setZero(m);
  pulley_axes_world_.setZero(3, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const CableDescription& c = description_.cables[static_cast<std::size_t>(i)];
    anchors_world_.col(i) = c.anchor_world;
    attachments_platform_.col(i) = c.attachment_platform;
    tension_min_[i] = c.tension_min;
    tension_max_[i] = c.tension_max;
    length_offsets_[i] = c.length_offset;
    if (c.has_pulley()) {
      has_pulleys_ = true;
      pulley_radii_[i] = c.pulley.radius;
      pulley_axes_world_.col(i) = c.pulley.axis_world.normalized();
    }
  }
}

}  // namespace cdpr::model
