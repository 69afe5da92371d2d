#include "cdpr/io/inspect.hpp"

#include <nlohmann/json.hpp>

#include "cdpr/core/rotation.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/tension/tension_distribution.hpp"

namespace cdpr::io {
namespace {

template <class M>
nlohmann::ordered_json rows(const M& matrix) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) row.push_back(matrix(i, j));
    out.push_back(row);
  }
  return out;
}

template <class V>
nlohmann::ordered_json list(const V& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

}  // namespace

std::string inspect_json(const model::RobotModel& robot, const PoseVector& x) {
  const model::PlatformPose pose = model::PlatformPose::from_vector(x);
  model::CableState cables = model::make_cable_state(robot);
  model::compute_cable_state(robot, pose, cables);
  model::DynamicsTerms dyn;
  model::compute_mass_and_gravity(robot, pose, dyn);

  tension::TensionDistributor distributor(robot);
  VectorX tau;
  const tension::TensionResult r =
      distributor.solve(cables.wrench_matrix, -dyn.gravity_wrench, tau);

  nlohmann::ordered_json j;
  j["robot"] = robot.name();
  j["pose"] = list(x);
  j["lengths"] = list(cables.lengths);
  j["wrench_matrix"] = rows(cables.wrench_matrix);
  j["mass_matrix"] = rows(dyn.mass_matrix);
  j["gravity_wrench"] = list(dyn.gravity_wrench);
  j["static_tensions"] = list(tau);
  j["feasible"] = r.kind == tension::TensionCase::exact;
  j["static_tension_case"] = std::string(tension::to_string(r.kind));
  j["static_wrench_error"] = r.wrench_error_norm;
  j["unit_vectors"] = rows(cables.unit_vectors);
  const RpyRateMap rate_map = rpy_rates_from_angular_velocity(x.tail<3>());
  j["euler_singular"] = rate_map.singular;
  return j.dump(2);
}

}  // namespace cdpr::io
