#pragma once
//! Plausibility of the numbers of a robot or scenario: values that are legal but most likely a
//! unit slip (a robot written in millimetres, angles in degrees, a mass in grams). They are
//! warnings, not errors, since some are real (a stadium camera robot, a continuous yaw): each is
//! one line "FIELD: VALUE … (did you mean …?)" with the file it belongs to; the CLI prints
//! "cdpr: warning: FILE: LINE", Python issues cdpr.PlausibilityWarning.
//!
//! The rules:
//!   - a frame (the anchors' bounding box) larger than 1 km, a platform (the attachments') larger
//!     than 100 m: metres read from millimetres;
//!   - a platform heavier than a solid steel block (7850 kg/m³) filling the frame's bounding cube;
//!   - an orientation angle of the trajectory (start, goal, waypoints, recorded samples) beyond
//!     ±π: degrees read as radians.
#include <string>
#include <vector>

#include "cdpr/io/scenario_file.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::io {

struct PlausibilityWarning {
  std::string file;     //!< the file the field is in (robot file or scenario file)
  std::string message;  //!< "FIELD: VALUE … (did you mean …?)", one line
};

//! The robot's warnings; `file` names the robot file in them.
std::vector<PlausibilityWarning> plausibility_warnings(const model::RobotModel& robot,
                                                       const std::string& file);

//! The scenario's: its robot's (in robot_path) and its trajectory's (in path).
std::vector<PlausibilityWarning> plausibility_warnings(const Scenario& scenario);

}  // namespace cdpr::io
