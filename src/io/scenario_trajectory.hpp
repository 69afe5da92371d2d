#pragma once
//! Private to the io layer: the `trajectory` block of a scenario file. One of three forms:
//!   start + goal        a straight line (LineTrajectory)
//!   waypoints           rest-to-rest legs through ≥ 2 poses (WaypointTrajectory)
//!   csv                 a recorded CSV of timed poses (SampledTrajectory), path relative to the
//!                       scenario; refused when its interpolation exceeds the bounds given
//! with the bounds max_velocity, max_acceleration, max_jerk (and optionally the three angular
//! ones) and hold. Errors are InputErrors located in the scenario (or the CSV) file.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cdpr/trajectory/line_trajectory.hpp"
#include "cdpr/trajectory/trajectory.hpp"
#include "yaml_util.hpp"

namespace cdpr::io::detail {

//! A time for a message: six significant digits are enough to see it (5.02678 s, not 5.0267799…).
inline std::string rounded(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", seconds);
  return text;
}

struct ScenarioTrajectory {
  //! The bounds and hold; start/goal are the first and last pose of any form.
  trajectory::LineTrajectoryConfig line;
  std::vector<PoseVector> waypoints;  //!< when given as waypoints
  std::string csv_path;               //!< when given as csv (resolved)
  std::shared_ptr<const trajectory::Trajectory> reference;
};

ScenarioTrajectory read_scenario_trajectory(const YAML::Node& node, const std::string& file,
                                            const std::string& base_dir, double control_period);

}  // namespace cdpr::io::detail
