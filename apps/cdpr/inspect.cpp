#include "cdpr/io/inspect.hpp"

#include <cmath>
#include <cstdio>

#include "cdpr/core/error.hpp"
#include "cdpr/io/robot_file.hpp"
#include "commands.hpp"

namespace cdpr::cli {

int run_inspect(const InspectArgs& args) {
  PoseVector x;
  static const char* names[] = {"X", "Y", "Z", "ROLL", "PITCH", "YAW"};
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(args.pose[static_cast<std::size_t>(i)]))
      throw InputError(std::string("--pose ") + names[i],
                       format_number(args.pose[static_cast<std::size_t>(i)]), "a finite number");
    x[i] = args.pose[static_cast<std::size_t>(i)];
  }
  const model::RobotModel robot = io::load_robot(args.robot);
  std::printf("%s\n", io::inspect_json(robot, x).c_str());
  return kExitOk;
}

}  // namespace cdpr::cli
