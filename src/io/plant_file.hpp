#pragma once
//! The scenario's optional `plant` map (docs/interfaces.md, "The robot as built"), fully validated.
#include <string>

#include "cdpr/sim/robot_as_built.hpp"
#include "yaml_util.hpp"

namespace cdpr::io::detail {

//! Reads `plant`; `controllers_robot` is the scenario's robot (the true robot must have as many
//! cables); a relative plant.robot resolves against `base_dir` and is returned in
//! `plant_robot_path` (empty when absent).
sim::PlantSettings read_plant(const YAML::Node& node, const std::string& file,
                              const std::string& base_dir,
                              const model::RobotModel& controllers_robot,
                              std::string& plant_robot_path);

}  // namespace cdpr::io::detail
