// libFuzzer target: the scenario file loader (parse_scenario, relative robot paths resolved
// against the source tree's scenarios/ folder so that the seeds load their robot). On success the
// scenario must be usable: its trajectory plans and the pre-flight check runs without throwing.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "cdpr/analysis/preflight.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cdpr::io::Scenario scenario =
        cdpr::io::parse_scenario(text, "fuzz.yaml", CDPR_FUZZ_SCENARIO_DIR);
    const auto reference_ptr = scenario.make_reference();
    const cdpr::trajectory::Trajectory& reference = *reference_ptr;
    cdpr::analysis::PreflightSettings settings;
    settings.max_samples = 20;  // bounded work per input
    const cdpr::analysis::PreflightReport report =
        cdpr::analysis::preflight(*scenario.robot, reference, scenario.tension, settings);
    if (report.summary().find('\n') != std::string::npos) std::abort();
  } catch (const cdpr::InputError& error) {
    const std::string message = error.what();
    if (message.empty() || message.find('\n') != std::string::npos) std::abort();
  }
  return 0;
}
