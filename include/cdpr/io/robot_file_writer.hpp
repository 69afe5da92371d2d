#pragma once
//! Writes a robot description as a robot file (YAML) that load_robot reads back to the same
//! numbers, bit for bit (shortest round-trip decimals).
#include <string>

#include "cdpr/model/robot_model.hpp"

namespace cdpr::io {

//! `comment` is written first, each line prefixed by "# " (control characters become '?').
//! Tension limits shared by every cable go to `tension`, others to per-cable overrides.
std::string robot_file_yaml(const model::RobotDescription& robot, const std::string& comment);

}  // namespace cdpr::io
