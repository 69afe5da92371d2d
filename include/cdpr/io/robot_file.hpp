#pragma once
//! Robot files (YAML, docs/interfaces.md "Robot file"). Every field is validated; a bad
//! file throws cdpr::InputError naming the file, the line (when the parser knows it), the field
//! path ("cables[3].anchor"), the value and what was expected. Unknown keys are errors too.
#include <string>

#include "cdpr/model/robot_model.hpp"

namespace cdpr::io {

model::RobotDescription parse_robot_description(const std::string& yaml_text,
                                                const std::string& file_name = "<string>");
model::RobotModel load_robot(const std::string& path);

}  // namespace cdpr::io
