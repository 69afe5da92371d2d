#include "cdpr/io/inspect.hpp"

#include <cstdio>
#include <optional>

#include "cdpr/core/error.hpp"
#include "cdpr/io/plausibility.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "commands.hpp"

namespace cdpr::cli {

int run_inspect(const InspectArgs& args) {
  PoseVector x;
  for (int i = 0; i < 6; ++i) x[i] = args.pose[static_cast<std::size_t>(i)];
  const model::RobotModel robot = io::load_robot(args.robot);
  print_plausibility_warnings(io::plausibility_warnings(robot, args.robot));
  std::optional<io::Scenario> plant;
  if (!args.plant.empty()) plant = io::load_scenario(args.plant);
  std::string json;
  try {
    if (args.sag_mass_per_length) {
      if (plant)
        throw InputError("plant", args.plant, "--plant without --sag (one question at a time)");
      io::InspectSag sag;
      sag.mass_per_length = *args.sag_mass_per_length;
      if (args.sag_stiffness) sag.stiffness = *args.sag_stiffness;
      json = io::inspect_json(robot, x, sag);
    } else {
      if (args.sag_stiffness)
        throw InputError("stiffness", format_number(*args.sag_stiffness),
                         "--stiffness only with --sag");
      json = io::inspect_json(robot, x, plant ? &*plant : nullptr);
    }
  } catch (const InputError& e) {
    // The library's "pose" is the command line's --pose.
    throw InputError("--" + e.field(), e.value(), e.expected());
  }
  std::printf("%s\n", json.c_str());
  return kExitOk;
}

}  // namespace cdpr::cli
