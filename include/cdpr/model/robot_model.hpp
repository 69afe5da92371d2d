#pragma once
//! The robot: drawing points, attachment points, platform inertia and tension limits. Built once
//! from a RobotDescription, validated in its constructor, never changed afterwards (Pinocchio's
//! Model idea: algorithms take `const RobotModel&` and write into preallocated data).
#include <string>
#include <vector>

#include "cdpr/core/types.hpp"

namespace cdpr::model {

//! A swivel pulley at a cable's drawing point (CASPR's base_rotating_pulley): the cable enters it
//! at the fixed point `anchor_world` travelling along `axis_world`; the pulley turns about that
//! axis to face the attachment, the cable wraps its rim and leaves tangentially (docs/geometry.md).
struct PulleyDescription {
  double radius = 0.0;  //!< m, > 0 (0: no pulley)
  Vector3 axis_world =
      Vector3::UnitZ();  //!< swivel axis = direction of the entering cable (any length > 0)
};

//! One cable: drawing point A_i (world frame) and attachment point B_i (platform frame).
struct CableDescription {
  Vector3 anchor_world =
      Vector3::Zero();  //!< A_i, m, world frame (the pulley's entry point if any)
  Vector3 attachment_platform =
      Vector3::Zero();       //!< B_i, m, platform frame (from the reference point)
  double tension_min = 0.0;  //!< N
  double tension_max = 0.0;  //!< N
  //! What a length sensor (winch encoder) reads beyond the geometric length, m (`length_offset`
  //! in the robot file, default 0; estimated by `cdpr calibrate`): measured = l_i + offset. The
  //! geometry (lengths, W) ignores it; forward kinematics subtracts it (docs/kinematics.md).
  double length_offset = 0.0;
  //! Radius 0 (the default): no pulley, the cable leaves A_i itself (an ideal point). Not a
  //! std::optional: GCC 12 warns falsely on copies of one (-Wmaybe-uninitialized).
  PulleyDescription pulley;
  bool has_pulley() const noexcept { return pulley.radius != 0.0; }
};

//! Plain data, as read from a robot file; RobotModel validates it.
struct RobotDescription {
  std::string name;
  double gravity = 9.81;                   //!< m/s², along −z of the world frame
  double mass = 0.0;                       //!< kg
  Vector3 com_platform = Vector3::Zero();  //!< m, reference point → CoM, platform frame
  Matrix3 inertia_com_platform = Matrix3::Identity();  //!< kg·m², about the CoM, platform frame
  std::vector<CableDescription> cables;
};

class RobotModel {
 public:
  //! Validates everything and throws cdpr::InputError naming the field (for example
  //! "platform.inertia" or "cables[3].anchor") with the value and what was expected: m ≥ 6
  //! cables, finite numbers, gravity ≥ 0, mass > 0, inertia symmetric positive definite,
  //! 0 ≤ min < max tension, a pulley's radius > 0 and axis non-zero. Cables may share drawing
  //! points or attachment points.
  explicit RobotModel(RobotDescription description);

  const RobotDescription& description() const noexcept { return description_; }
  const std::string& name() const noexcept { return description_.name; }
  int num_cables() const noexcept { return static_cast<int>(description_.cables.size()); }
  double mass() const noexcept { return description_.mass; }
  double gravity() const noexcept { return description_.gravity; }
  const Vector3& com_platform() const noexcept { return description_.com_platform; }
  const Matrix3& inertia_com_platform() const noexcept { return description_.inertia_com_platform; }

  const Matrix3X& anchors_world() const noexcept { return anchors_world_; }                //!< 3×m
  const Matrix3X& attachments_platform() const noexcept { return attachments_platform_; }  //!< 3×m
  const VectorX& tension_min() const noexcept { return tension_min_; }                     //!< m, N
  const VectorX& tension_max() const noexcept { return tension_max_; }                     //!< m, N
  const VectorX& length_offsets() const noexcept { return length_offsets_; }  //!< m, per cable

  //! True when at least one cable runs over a swivel pulley.
  bool has_pulleys() const noexcept { return has_pulleys_; }
  //! Pulley radii (m, 0 for a cable without pulley) and unit swivel axes (3×m, world frame; zero
  //! for a cable without pulley).
  const VectorX& pulley_radii() const noexcept { return pulley_radii_; }
  const Matrix3X& pulley_axes_world() const noexcept { return pulley_axes_world_; }

 private:
  RobotDescription description_;
  Matrix3X anchors_world_;
  Matrix3X attachments_platform_;
  VectorX tension_min_;
  VectorX tension_max_;
  VectorX length_offsets_;
  bool has_pulleys_ = false;
  VectorX pulley_radii_;
  Matrix3X pulley_axes_world_;
};

}  // namespace cdpr::model
