#include "cdpr/analysis/workspace.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "cdpr/core/error.hpp"
#include "cdpr/io/plausibility.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/workspace_output.hpp"
#include "commands.hpp"

namespace cdpr::cli {
namespace {

constexpr long long kMaxPoses = 50'000'000;  // ~2 GB of results: beyond, a coarser step is wanted

void require_finite(const std::string& option, const std::vector<double>& values) {
  for (double v : values)
    if (!std::isfinite(v)) throw InputError(option, format_number(v), "finite numbers");
}

//! Axes from MIN MAX pairs and one step; `option` names the pairs in messages.
void set_axes(analysis::WorkspaceGrid& grid, int first, const std::vector<double>& pairs,
              double step, const std::string& option, const std::string& step_option) {
  require_finite(option, pairs);
  static const char* names[] = {"X", "Y", "Z", "ROLL", "PITCH", "YAW"};
  for (int k = 0; k < 3; ++k) {
    const double lo = pairs[static_cast<std::size_t>(2 * k)];
    const double hi = pairs[static_cast<std::size_t>(2 * k + 1)];
    if (hi < lo)
      throw InputError(option + " " + names[first + k] + "MAX", format_number(hi),
                       std::string("at least ") + names[first + k] + "MIN = " + format_number(lo));
    grid.axes[static_cast<std::size_t>(first + k)] = {lo, hi, step};
  }
  if (!(step > 0.0) || !std::isfinite(step))
    throw InputError(step_option, format_number(step), "a positive finite number");
}

}  // namespace

int run_workspace(const WorkspaceArgs& args) {
  analysis::WorkspaceGrid grid;
  set_axes(grid, 0, args.box, args.step, "--box", "--step");
  if (!args.orientation_box.empty()) {
    if (!args.orientation.empty())
      throw InputError("--orientation-box", "given with --orientation", "one of the two");
    if (args.angle_step == 0.0)
      throw InputError("--angle-step", "missing", "a positive step (rad) with --orientation-box");
    // Pairs in the order roll, pitch, yaw.
    set_axes(grid, 3, args.orientation_box, args.angle_step, "--orientation-box", "--angle-step");
  } else {
    const std::vector<double> rpy =
        args.orientation.empty() ? std::vector<double>{0.0, 0.0, 0.0} : args.orientation;
    require_finite("--orientation", rpy);
    for (int k = 0; k < 3; ++k) grid.axes[static_cast<std::size_t>(3 + k)] = {rpy[k], rpy[k], 1.0};
  }
  double poses = 1.0;
  for (const analysis::GridAxis& a : grid.axes)
    poses *= a.max > a.min ? std::floor((a.max - a.min) / a.step + 1e-9) + 1.0 : 1.0;
  if (poses > static_cast<double>(kMaxPoses))
    throw InputError("--step", format_number(args.step),
                     "a grid of at most " + std::to_string(kMaxPoses) + " poses (this one has " +
                         format_number(poses) + ")");

  analysis::WorkspaceSettings settings;
  settings.max_poses = kMaxPoses;
  settings.threads = args.threads;
  if (!(args.moment_length > 0.0) || !std::isfinite(args.moment_length))
    throw InputError("--moment-length", format_number(args.moment_length),
                     "a positive finite length (m)");
  settings.margin.moment_length = args.moment_length;
  for (const auto& [option, values, target] :
       {std::tuple{"--external-wrench-min", &args.external_wrench_min,
                   &settings.margin.external_wrench_min},
        std::tuple{"--external-wrench-max", &args.external_wrench_max,
                   &settings.margin.external_wrench_max}}) {
    if (values->empty()) continue;
    require_finite(option, *values);
    for (int k = 0; k < 6; ++k) (*target)[k] = (*values)[static_cast<std::size_t>(k)];
  }
  for (int k = 0; k < 6; ++k)
    if (settings.margin.external_wrench_min[k] > settings.margin.external_wrench_max[k])
      throw InputError(
          "--external-wrench-min", format_number(settings.margin.external_wrench_min[k]),
          "at most --external-wrench-max = " +
              format_number(settings.margin.external_wrench_max[k]) + " in every component");
  if (args.threads < 0)
    throw InputError("--threads", std::to_string(args.threads), "0 (all) or more");
  if (args.clearance) {
    if (!(*args.clearance >= 0.0) || !std::isfinite(*args.clearance))
      throw InputError("--clearance", format_number(*args.clearance), "a finite distance >= 0 (m)");
    settings.min_cable_clearance = *args.clearance;
  }

  const model::RobotModel robot = io::load_robot(args.robot);
  print_plausibility_warnings(io::plausibility_warnings(robot, args.robot));
  const auto start = std::chrono::steady_clock::now();
  io::WorkspaceRun run{&robot, args.robot, settings,
                       analysis::analyse_workspace(robot, grid, settings)};
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  io::write_workspace(args.out, run);
  if (!args.quiet) {
    const auto n = static_cast<double>(run.result.points.size());
    std::fprintf(stderr,
                 "cdpr: workspace: %zu poses, %lld feasible (%.1f %%), %.3g s on %d threads (%.3g "
                 "poses/s)\n",
                 run.result.points.size(), run.result.feasible,
                 n > 0 ? 100.0 * static_cast<double>(run.result.feasible) / n : 0.0, seconds,
                 run.result.threads, seconds > 0 ? n / seconds : 0.0);
  }
  if (args.figures) {
    const int rc = run_python_module("cdpr_workspace", args.out);
    if (rc != 0) {
      std::fprintf(stderr,
                   "cdpr: %s: the workspace figures could not be made (python exit %d); the "
                   "results are in %s/workspace.csv\n",
                   args.out.c_str(), rc, args.out.c_str());
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace cdpr::cli
