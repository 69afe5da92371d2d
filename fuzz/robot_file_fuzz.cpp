// libFuzzer target: the robot file loader. A cdpr::InputError with a one-line message is the
// only acceptable failure; any other exception (it escapes and aborts), crash, sanitizer report,
// leak or hang is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/kinematics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cdpr::model::RobotDescription d = cdpr::io::parse_robot_description(text, "fuzz.yaml");
    // What the loader accepts the model must accept too, and its kinematics must work at a pose
    // with every cable of positive length (or refuse with ArgumentError, a caller's error).
    const cdpr::model::RobotModel model(d);
    try {
      const cdpr::model::CableState state =
          cdpr::model::cable_state(model, cdpr::model::PlatformPose{});
      if (!state.wrench_matrix.allFinite()) std::abort();
    } catch (const cdpr::ArgumentError&) {
      // an attachment point on its drawing point at the origin pose
    }
  } catch (const cdpr::InputError& error) {
    const std::string message = error.what();
    if (message.empty() || message.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
