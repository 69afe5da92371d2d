// cdpr fk: the pose from measured cable lengths (forward kinematics, docs/kinematics.md).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cdpr/core/error.hpp"
#include "cdpr/io/forward_kinematics_json.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/forward_kinematics.hpp"
#include "commands.hpp"

namespace cdpr::cli {

CLI::App* add_fk_command(CLI::App& app, FkArgs& args) {
  CLI::App* cmd =
      app.add_subcommand("fk", "The pose from measured cable lengths (forward kinematics, JSON)");
  cmd->add_option("robot", args.robot, "robot file (YAML)")->required();
  cmd->add_option("--lengths", args.lengths, "L1 ... Lm: the measured cable lengths (m)")
      ->required();
  cmd->add_option("--guess", args.guess,
                  "X Y Z ROLL PITCH YAW (m, rad): where to start (default: see docs/kinematics.md)")
      ->expected(6);
  return cmd;
}

int run_fk(const FkArgs& args) {
  const model::RobotModel robot = io::load_robot(args.robot);
  const auto m = static_cast<std::size_t>(robot.num_cables());
  if (args.lengths.size() != m)
    throw InputError("--lengths", std::to_string(args.lengths.size()) + " numbers",
                     std::to_string(m) + " cable lengths (m), one per cable of " + args.robot);
  VectorX lengths(robot.num_cables());
  for (std::size_t i = 0; i < m; ++i) {
    if (!std::isfinite(args.lengths[i]) || !(args.lengths[i] >= 0.0))
      throw InputError("--lengths", format_number(args.lengths[i]),
                       "finite cable lengths >= 0 (m)");
    lengths[static_cast<Eigen::Index>(i)] = args.lengths[i];
  }
  model::ForwardKinematics fk(robot);
  model::PlatformPose guess;
  if (args.guess.empty()) {
    guess = fk.default_guess(lengths);
  } else {
    PoseVector x;
    for (int i = 0; i < 6; ++i) {
      x[i] = args.guess[static_cast<std::size_t>(i)];
      if (!std::isfinite(x[i]))
        throw InputError("--guess", format_number(x[i]), "6 finite numbers X Y Z ROLL PITCH YAW");
    }
    guess = model::PlatformPose::from_vector(x);
  }
  const model::ForwardKinematicsResult& result = fk.solve(lengths, guess);
  std::printf("%s\n", io::forward_kinematics_json(result).c_str());
  if (result.converged) return kExitOk;
  std::fprintf(stderr, "cdpr: fk: %s: %s (largest length residual %s m, condition number %s)\n",
               args.robot.c_str(), std::string(model::to_string(result.status)).c_str(),
               format_number(result.max_residual).c_str(),
               format_number(result.condition_number).c_str());
  return kExitNotConverged;
}

}  // namespace cdpr::cli
