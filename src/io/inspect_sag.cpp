// `cdpr inspect --sag`: the inspect document with the static tensions of sagging cables.
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "cdpr/core/error.hpp"
#include "cdpr/io/inspect.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/tension/sagging_statics.hpp"

namespace cdpr::io {

std::string inspect_json(const model::RobotModel& robot, const PoseVector& x,
                         const InspectSag& sag) {
  if (!(sag.mass_per_length >= 0.0) || !std::isfinite(sag.mass_per_length))
    throw InputError("sag", format_number(sag.mass_per_length),
                     "a cable mass per length >= 0 (kg/m)");
  if (!(sag.stiffness > 0.0))
    throw InputError("stiffness", format_number(sag.stiffness), "a stiffness EA > 0 (N)");
  // The straight document first (it validates the pose), then the sagging statics replace its
  // static tensions.
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(inspect_json(robot, x));
  const model::PlatformPose pose = model::PlatformPose::from_vector(x);
  model::DynamicsTerms dyn;
  model::compute_mass_and_gravity(robot, pose, dyn);
  tension::TensionDistributor distributor(robot);
  const int m = robot.num_cables();
  const tension::SaggingStatics s = tension::sagging_static_tensions(
      robot, pose, {VectorX::Constant(m, sag.mass_per_length), VectorX::Constant(m, sag.stiffness)},
      -dyn.gravity_wrench, distributor);
  auto list = [](const VectorX& v) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
    return out;
  };
  j["static_tensions"] = list(s.attachment_tensions);
  j["feasible"] = s.distribution.kind == tension::TensionCase::exact && s.converged;
  j["static_tension_case"] = std::string(tension::to_string(s.distribution.kind));
  j["static_wrench_error"] = s.distribution.wrench_error_norm;
  j["sag"] = list(s.sags);
  j["anchor_tensions"] = list(s.anchor_tensions);
  j["unstrained_lengths"] = list(s.unstrained_lengths);
  j["sag_converged"] = s.converged;
  return j.dump(2);
}

}  // namespace cdpr::io
