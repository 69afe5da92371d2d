#pragma once
//! Scenario files (YAML, docs/interfaces.md "Scenario file"), fully validated like robot
//! files. Gains given as a scalar mean "that value times the identity"; a list gives the diagonal.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cdpr/control/mpc.hpp"
#include "cdpr/control/pid_plus.hpp"
#include "cdpr/control/pid_plus_tuning.hpp"
#include "cdpr/control/sliding_mode.hpp"
#include "cdpr/io/controller_registry.hpp"
#include "cdpr/sim/robot_as_built.hpp"
#include "cdpr/sim/simulation.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

namespace cdpr::io {

struct Scenario {
  std::string path;        //!< the scenario file
  std::string robot_path;  //!< resolved relative to the scenario file
  std::shared_ptr<const model::RobotModel> robot;
  //! The bounds and hold of the trajectory block; start and goal are its first and last pose.
  trajectory::LineTrajectoryConfig trajectory;
  std::vector<PoseVector> waypoints;  //!< trajectory.waypoints, when given
  std::string trajectory_csv;         //!< trajectory.csv resolved, when given
  //! The reference the runs follow: a LineTrajectory (start/goal), WaypointTrajectory or
  //! SampledTrajectory (csv). Null in a Scenario built by hand: make_reference() then plans the
  //! line of `trajectory`.
  std::shared_ptr<const trajectory::Trajectory> reference;
  sim::SimulationConfig simulation;  //!< control_period, disturbances (+ defaults for the rest)
  tension::TensionSettings tension;
  //! m, the least distance two cables may come to along the reference (pre-flight; default 0:
  //! only crossing cables are refused).
  double clearance = 0.0;
  //! Whether the file gives `clearance`: without it interference is only warned about (the
  //! shipped stand-in's own cables touch; docs/geometry.md).
  bool clearance_given = false;
  std::optional<control::PidPlusGains> pid_plus;  //!< as given, or converted from the response
  //! Set when the file gives PID+ as natural_frequency/damping_ratio (docs/gains.md).
  std::optional<control::PidPlusResponse> pid_plus_response;
  std::optional<control::SlidingModeGains> smc;
  std::optional<control::MpcSettings> mpc;
  //! `controllers.mpc.profile: as_built`: the MPC's settings are derived when it is built (from
  //! the robot, `plant` and `delay_steps`; control::as_built_mpc_settings), except the keys the
  //! file gives beside the profile (`mpc_explicit_keys`, e.g. "horizon", "kalman.force_rate").
  bool mpc_as_built = false;
  std::vector<std::string> mpc_explicit_keys;
  //! The robot as built (`plant`); absent: the ideal loop on `robot`.
  std::optional<sim::PlantSettings> plant;
  std::string plant_robot_path;  //!< plant.robot resolved, or empty

  std::shared_ptr<const trajectory::Trajectory> make_reference() const;

  //! Names of the controllers the scenario configures, in the order pid_plus, smc, mpc.
  std::vector<std::string> controller_names() const;
};

Scenario load_scenario(const std::string& path);

//! The same from text already read: `file_name` names the scenario in errors (and becomes
//! Scenario::path); a relative robot path resolves against `base_dir` ("" = the current folder).
//! load_scenario(path) is parse_scenario(text of path, path, folder of path).
Scenario parse_scenario(const std::string& yaml_text, const std::string& file_name,
                        const std::string& base_dir);

//! Builds the named controller ("pid_plus", "smc", "mpc") from the scenario. Throws InputError
//! (field "controllers.NAME") when the scenario does not configure it.
std::unique_ptr<control::Controller> make_controller(const Scenario& scenario,
                                                     const std::string& name);

}  // namespace cdpr::io
