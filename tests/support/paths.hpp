#pragma once
#include <string>

namespace cdpr::test {
std::string source_dir();
std::string example_robot();     //!< robots/hephaestus_standin.yaml
std::string example_scenario();  //!< scenarios/paper_disturbance.yaml
}  // namespace cdpr::test
