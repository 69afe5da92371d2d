#include "cdpr/model/kinematics.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::model {
namespace {

// A cable shorter than this has no direction: the attachment point sits on the drawing point.
constexpr double kMinCableLength_m = 1e-12;

}  // namespace

// In the pulley's plane, with e the unit direction from the axis towards the attachment and v the
// axis, the rim is C + r·(−e·cos φ + v·sin φ): φ = 0 is the entry point (the cable moving along v
// there) and φ grows in the cable's direction of travel. The leaving point at φ = θ has radius
// r·ρ and tangent t = e·sin θ + v·cos θ with B − C = r·ρ + s·t, s the straight length; so
// (B − C)·v + i·(B − C)·e = (s − i·r)·e^{iθ} and θ = atan2(b_e, b_v) + atan2(r, s).
bool wrap_pulley(const Vector3& entry_point, const Vector3& axis, double radius,
                 const Vector3& attachment, PulleyWrap& wrap) noexcept {
  const Vector3 to_attachment = attachment - entry_point;
  const Vector3 across = to_attachment - axis * axis.dot(to_attachment);
  const double across_norm = across.norm();
  // On the axis the plane is undefined and every swivel angle gives the same length.
  const Vector3 e = across_norm > kMinCableLength_m ? Vector3(across / across_norm)
                                                    : Vector3(axis.unitOrthogonal());
  const Vector3 centre = entry_point + radius * e;
  const double b_e = across_norm - radius;     // (B − C)·e
  const double b_v = axis.dot(to_attachment);  // (B − C)·v
  const double squared_distance = b_e * b_e + b_v * b_v;
  const double squared_straight = squared_distance - radius * radius;
  if (!(squared_straight > kMinCableLength_m * kMinCableLength_m)) return false;  // also NaN
  const double straight = std::sqrt(squared_straight);
  double theta = std::atan2(b_e, b_v) + std::atan2(radius, straight);
  // θ < 0 is either rounding at θ = 0 (attachment on the entry line beyond the pulley, b_v > 0)
  // or a wrap past π the atan2 branch folded back.
  if (theta < 0.0) theta = b_v > 0.0 ? 0.0 : theta + 2.0 * std::numbers::pi;
  wrap.centre = centre;
  wrap.leaving_point = centre + radius * (-std::cos(theta) * e + std::sin(theta) * axis);
  wrap.wrap_angle = theta;
  wrap.straight_length = straight;
  return true;
}

CableState make_cable_state(const RobotModel& model) {
  const Eigen::Index m = model.num_cables();
  CableState state;
  state.attachments_world.setZero(3, m);
  state.vectors_world.setZero(3, m);
  state.lengths.setZero(m);
  state.unit_vectors.setZero(3, m);
  state.wrench_matrix.setZero(6, m);
  state.leaving_points_world = model.anchors_world();
  state.wrap_angles.setZero(m);
  return state;
}

void compute_cable_state(const RobotModel& model, const PlatformPose& pose, CableState& state) {
  const Eigen::Index m = model.num_cables();
  if (state.lengths.size() != m || state.wrench_matrix.cols() != m ||
      state.attachments_world.cols() != m || state.vectors_world.cols() != m ||
      state.unit_vectors.cols() != m || state.leaving_points_world.cols() != m ||
      state.wrap_angles.size() != m)
    throw ArgumentError("compute_cable_state: the CableState was not sized for this model (" +
                        std::to_string(m) + " cables); use make_cable_state");
  const Matrix3& R = pose.rotation;
  const Matrix3X& anchors = model.anchors_world();
  const Matrix3X& attachments = model.attachments_platform();
  const VectorX& radii = model.pulley_radii();
  // Column by column with fixed-size blocks: no temporaries, no heap.
  for (Eigen::Index i = 0; i < m; ++i) {
    const Vector3 rb = R * attachments.col(i);
    if (radii[i] > 0.0) {
      PulleyWrap wrap;
      if (!wrap_pulley(anchors.col(i), model.pulley_axes_world().col(i), radii[i],
                       pose.position_world + rb, wrap))
        throw ArgumentError("compute_cable_state: cable " + std::to_string(i) +
                            " has its attachment on or inside its pulley at this pose");
      const Vector3 v = wrap.leaving_point - pose.position_world - rb;
      const double straight = v.norm();
      const Vector3 u = v / straight;
      state.attachments_world.col(i) = rb;
      state.vectors_world.col(i) = v;
      state.lengths[i] = straight + radii[i] * wrap.wrap_angle;
      state.unit_vectors.col(i) = u;
      state.wrench_matrix.col(i).head<3>() = u;
      state.wrench_matrix.col(i).tail<3>() = rb.cross(u);
      state.leaving_points_world.col(i) = wrap.leaving_point;
      state.wrap_angles[i] = wrap.wrap_angle;
      continue;
    }
    const Vector3 v = anchors.col(i) - pose.position_world - rb;  // B_i → A_i
    const double length = v.norm();
    if (!(length > kMinCableLength_m))  // also catches a NaN pose
      throw ArgumentError("compute_cable_state: cable " + std::to_string(i) +
                          " has zero (or undefined) length at this pose");
    const Vector3 u = v / length;
    state.attachments_world.col(i) = rb;
    state.vectors_world.col(i) = v;
    state.lengths[i] = length;
    state.unit_vectors.col(i) = u;
    state.wrench_matrix.col(i).head<3>() = u;
    state.wrench_matrix.col(i).tail<3>() = rb.cross(u);
  }
}

CableState cable_state(const RobotModel& model, const PlatformPose& pose) {
  CableState state = make_cable_state(model);
  compute_cable_state(model, pose, state);
  return state;
}

void cable_length_rates(const CableState& state, const TwistVector& twist, VectorX& rates) {
  const Eigen::Index m = state.wrench_matrix.cols();
  if (rates.size() != m) rates.resize(m);  // allocates only on the first call
  for (Eigen::Index i = 0; i < m; ++i) rates[i] = -state.wrench_matrix.col(i).dot(twist);
}

}  // namespace cdpr::model
