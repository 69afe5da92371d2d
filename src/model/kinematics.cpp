#include "cdpr/model/kinematics.hpp"

#include <Eigen/Geometry>
#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::model {
namespace {

// A cable shorter than this has no direction: the attachment point sits on the drawing point.
constexpr double kMinCableLength_m = 1e-12;

}  // namespace

CableState make_cable_state(const RobotModel& model) {
  const Eigen::Index m = model.num_cables();
  CableState state;
  state.attachments_world.setZero(3, m);
  state.vectors_world.setZero(3, m);
  state.lengths.setZero(m);
  state.unit_vectors.setZero(3, m);
  state.wrench_matrix.setZero(6, m);
  return state;
}

void compute_cable_state(const RobotModel& model, const PlatformPose& pose, CableState& state) {
  const Eigen::Index m = model.num_cables();
  if (state.lengths.size() != m || state.wrench_matrix.cols() != m ||
      state.attachments_world.cols() != m || state.vectors_world.cols() != m ||
      state.unit_vectors.cols() != m)
    throw ArgumentError("compute_cable_state: the CableState was not sized for this model (" +
                        std::to_string(m) + " cables); use make_cable_state");
  const Matrix3& R = pose.rotation;
  const Matrix3X& anchors = model.anchors_world();
  const Matrix3X& attachments = model.attachments_platform();
  // Column by column with fixed-size blocks: no temporaries, no heap.
  for (Eigen::Index i = 0; i < m; ++i) {
    const Vector3 rb = R * attachments.col(i);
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
