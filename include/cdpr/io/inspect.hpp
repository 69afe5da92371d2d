#pragma once
//! What `cdpr inspect` reports about one pose of a robot, as a library call (so the CLI and the
//! Python module print exactly the same numbers).
#include <string>

#include "cdpr/core/types.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::io {

//! The JSON object of `cdpr inspect` (indented by 2) at the pose x = [x y z roll pitch yaw]
//! (m, rad): robot, pose, lengths, wrench_matrix, mass_matrix, gravity_wrench, static_tensions,
//! feasible, static_tension_case, static_wrench_error, unit_vectors, euler_singular.
//! Throws cdpr::ArgumentError at a pose where an attachment point reaches its drawing point.
std::string inspect_json(const model::RobotModel& robot, const PoseVector& x);

}  // namespace cdpr::io
