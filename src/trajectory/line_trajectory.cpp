#include "cdpr/trajectory/line_trajectory.hpp"

#include <cmath>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::trajectory {
namespace {

bool all_zero(const ProfileLimits& l) {
  return l.max_velocity == 0.0 && l.max_acceleration == 0.0 && l.max_jerk == 0.0;
}

void require_finite(const PoseVector& pose, const char* name) {
  if (!pose.allFinite())
    throw ArgumentError(std::string("LineTrajectory: ") + name + " pose is not finite");
}

// World-frame rotation vector φ with R_goal = exp(φ)·R_start. Exactly zero when the two
// orientations agree to rounding, so a held orientation has ω = α = 0 exactly, not 1e-20.
Vector3 orientation_change(const LineTrajectoryConfig& c) {
  const Matrix3 r0 = rotation_from_rpy(c.start.tail<3>());
  const Matrix3 r1 = rotation_from_rpy(c.goal.tail<3>());
  const Vector3 phi = rotation_vector(r1 * r0.transpose());
  constexpr double same_orientation = 1e-12;  // rad
  return phi.norm() < same_orientation ? Vector3::Zero() : phi;
}

// The profile runs on the path length (m) when the position changes, on the rotation angle (rad)
// for a pure rotation.
JerkLimitedProfile make_profile(const LineTrajectoryConfig& c) {
  require_finite(c.start, "start");
  require_finite(c.goal, "goal");
  if (!(c.hold >= 0.0) || !std::isfinite(c.hold))
    throw ArgumentError("LineTrajectory: hold must be finite and >= 0, got " +
                        format_number(c.hold));
  // Validated even when unused, so a bad config never passes silently.
  if (!all_zero(c.rotation_limits)) (void)JerkLimitedProfile(0.0, c.rotation_limits);

  const double length = (c.goal.head<3>() - c.start.head<3>()).norm();
  if (length > 0.0) return JerkLimitedProfile(length, c.limits);
  const double angle = orientation_change(c).norm();
  (void)JerkLimitedProfile(0.0, c.limits);  // the linear limits must be valid in every case
  return JerkLimitedProfile(angle, all_zero(c.rotation_limits) ? c.limits : c.rotation_limits);
}

}  // namespace

LineTrajectory::LineTrajectory(const LineTrajectoryConfig& config)
    : config_(config), profile_(make_profile(config)), hold_(config.hold) {
  const Vector3 delta = config_.goal.head<3>() - config_.start.head<3>();
  const double distance = delta.norm();
  length_ = profile_.distance();
  direction_ = distance > 0.0 ? Vector3(delta / distance) : Vector3::Zero();
  rotation_start_ = rotation_from_rpy(config_.start.tail<3>());
  // World-frame geodesic: R(σ) = exp(σ·θ·k) · R_start, R(1) = R_goal.
  const Vector3 phi = orientation_change(config_);
  rotation_angle_ = phi.norm();
  rotation_axis_ = rotation_angle_ > 0.0 ? Vector3(phi / rotation_angle_) : Vector3::Zero();
}

TrajectorySample LineTrajectory::sample(double t) const {
  TrajectorySample out;
  const ProfileSample s = profile_.sample(t);
  const bool arrived = t >= profile_.duration();
  // σ ∈ [0, 1]: the normalised progress shared by position and orientation.
  double sigma = 0.0, sigma_rate = 0.0, sigma_acc = 0.0;
  if (length_ > 0.0) {
    sigma = s.position / length_;
    sigma_rate = s.velocity / length_;
    sigma_acc = s.acceleration / length_;
  }
  if (arrived) sigma = 1.0, sigma_rate = 0.0, sigma_acc = 0.0;

  const Vector3 p0 = config_.start.head<3>();
  if (arrived) {
    out.pose.head<3>() = config_.goal.head<3>();
  } else {
    out.pose.head<3>() = p0 + direction_ * s.position;
    out.velocity.head<3>() = direction_ * s.velocity;
    out.acceleration.head<3>() = direction_ * s.acceleration;
  }
  if (rotation_angle_ > 0.0 && !arrived) {
    out.rotation =
        rotation_from_vector(rotation_axis_ * (sigma * rotation_angle_)) * rotation_start_;
    out.velocity.tail<3>() = rotation_axis_ * (sigma_rate * rotation_angle_);
    out.acceleration.tail<3>() = rotation_axis_ * (sigma_acc * rotation_angle_);
  } else {
    out.rotation = arrived ? rotation_from_rpy(config_.goal.tail<3>()) : rotation_start_;
  }
  out.pose.tail<3>() = rpy_from_rotation(out.rotation);
  return out;
}

}  // namespace cdpr::trajectory
