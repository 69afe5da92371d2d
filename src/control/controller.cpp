#include "cdpr/control/controller.hpp"

#include <cmath>

#include "cdpr/core/error.hpp"

namespace cdpr::control {

PlatformState make_state(const model::PlatformPose& pose, const TwistVector& twist) {
  PlatformState state;
  state.pose = pose;
  state.pose_vector = pose.to_vector();
  state.twist = twist;
  return state;
}

bool clip_tensions(const model::RobotModel& model, VectorX& tensions) {
  const VectorX& low = model.tension_min();
  const VectorX& high = model.tension_max();
  if (tensions.size() != low.size())
    throw ArgumentError("clip_tensions: got " + std::to_string(tensions.size()) + " tensions for " +
                        std::to_string(low.size()) + " cables");
  bool changed = false;
  for (Eigen::Index i = 0; i < tensions.size(); ++i) {
    double& tau = tensions[i];
    if (std::isnan(tau)) {
      tau = low[i];
      changed = true;
    } else if (tau < low[i]) {
      tau = low[i];
      changed = true;
    } else if (tau > high[i]) {
      tau = high[i];
      changed = true;
    }
  }
  return changed;
}

void distribute_wrench(const model::RobotModel& model, tension::TensionDistributor& distributor,
                       const Matrix6X& wrench_matrix, const Vector6& wrench, VectorX& tensions,
                       ControlDiagnostics& diagnostics) {
  const tension::TensionResult result = distributor.solve(wrench_matrix, wrench, tensions);
  diagnostics.tension_case = result.kind;
  diagnostics.wrench_error_norm = result.wrench_error_norm;
  diagnostics.qp_status = result.status;
  diagnostics.qp_iterations = result.iterations;
  diagnostics.clipped = clip_tensions(model, tensions);
}

}  // namespace cdpr::control
