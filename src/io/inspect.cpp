#include "cdpr/io/inspect.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "cdpr/analysis/cable_drum_modes.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/cable_interference.hpp"
#include "cdpr/io/controller_registry.hpp"
#include "cdpr/io/scenario_file.hpp"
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

// What compute_cable_state refuses as a zero length (src/model/kinematics.cpp).
constexpr double kZeroCableLength_m = 1e-12;

std::string pose_text(const PoseVector& x) {
  std::string text = "[";
  for (int i = 0; i < 6; ++i) text += (i ? " " : "") + format_number(x[i]);
  return text + "]";
}

}  // namespace

std::string inspect_json(const model::RobotModel& robot, const PoseVector& x) {
  return inspect_json(robot, x, nullptr);
}

std::string inspect_json(const model::RobotModel& robot, const PoseVector& x,
                         const Scenario* plant_scenario) {
  static const char* const names[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int i = 0; i < 6; ++i)
    if (!std::isfinite(x[i]))
      throw InputError(std::string("pose ") + names[i], format_number(x[i]), "a finite number");
  const model::PlatformPose pose = model::PlatformPose::from_vector(x);
  // A cable of zero length has no direction (no column of W): the pose is the user's error. The
  // threshold is the kinematics' own (1 mm would refuse legal poses of small robots).
  for (Eigen::Index i = 0; i < robot.num_cables(); ++i) {
    const Vector3 cable = robot.anchors_world().col(i) - pose.position_world -
                          pose.rotation * robot.attachments_platform().col(i);
    model::PulleyWrap wrap;
    if (robot.pulley_radii()[i] > 0.0 &&
        !model::wrap_pulley(robot.anchors_world().col(i), robot.pulley_axes_world().col(i),
                            robot.pulley_radii()[i], robot.anchors_world().col(i) - cable, wrap))
      throw InputError("pose", pose_text(x),
                       "a pose where every cable's attachment is outside its pulley (cable " +
                           std::to_string(i + 1) + " of " + std::to_string(robot.num_cables()) +
                           " has its attachment on or inside its pulley's circle there)");
    if (!(cable.norm() > kZeroCableLength_m))
      throw InputError("pose", pose_text(x),
                       "a pose where every cable has a positive length (cable " +
                           std::to_string(i + 1) + " of " + std::to_string(robot.num_cables()) +
                           " has zero length there: its drawing and attachment points meet)");
  }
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
  // Interference: the closest two cable segments (pairs sharing an end point left out).
  const model::CableClearance clearance = model::min_cable_clearance(cables, pose);
  if (clearance.first >= 0) {
    j["min_cable_clearance"] = clearance.distance;
    j["closest_cables"] = {clearance.first + 1, clearance.second + 1};
  } else {
    j["min_cable_clearance"] = nullptr;
    j["closest_cables"] = nullptr;
  }
  if (robot.has_pulleys()) {
    j["leaving_points"] = rows(cables.leaving_points_world.transpose());
    j["wrap_angles"] = list(cables.wrap_angles);
  }
  if (plant_scenario != nullptr) {
    const control::AsBuiltKnowledge known = as_built_knowledge(*plant_scenario);
    if (known.has_winches) {
      const analysis::CableDrumModes modes = analysis::cable_drum_modes(
          robot, pose, {known.winch.cable_stiffness, known.winch.drum_radius, known.winch.inertia});
      j["cable_drum_modes_hz"] = list(modes.cable_drum_hz);
      j["modes_hz"] = list(modes.frequencies_hz);
      j["modes_drum_energy_share"] = list(modes.drum_energy_share);
    } else {
      j["cable_drum_modes_hz"] = nlohmann::ordered_json::array();
    }
    if (plant_scenario->mpc && plant_scenario->mpc_as_built) {
      control::AsBuiltDerivation d;
      const control::MpcSettings s = as_built_mpc_settings(*plant_scenario, &d);
      nlohmann::ordered_json a;
      a["cable_drum_mode_hz"] = std::isfinite(d.cable_drum_mode_hz)
                                    ? nlohmann::ordered_json(d.cable_drum_mode_hz)
                                    : nlohmann::ordered_json(nullptr);
      a["bandwidth_hz"] = d.bandwidth_hz;
      a["observer_bandwidth_hz"] = d.observer_bandwidth_hz;
      a["kp_translation"] = d.kp_translation;
      a["kd_translation"] = d.kd_translation;
      a["horizon"] = s.horizon;
      a["weight_pose"] = list(s.weight_pose);
      a["weight_tension"] = s.weight_tension;
      a["max_tension_rate"] = s.max_tension_rate;
      a["force_rate"] = s.observer.force_rate;
      a["delay_steps"] = s.observer.delay_steps;
      a["drive"] = s.drive.enabled;
      j["mpc_as_built"] = a;
    }
  }
  return j.dump(2);
}

}  // namespace cdpr::io
