#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cdpr/core/error.hpp"
#include "cdpr/io/replay.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "commands.hpp"

namespace cdpr::cli {
namespace fs = std::filesystem;
namespace {

void print_summary(const std::vector<io::RunOutput>& runs) {
  std::fprintf(stderr, "\n%-9s %12s %12s %12s %12s %12s %12s %10s %10s\n", "controller",
               "max e [mm]", "rms e [mm]", "max rot[mrad]", "max tau [N]", "max dtau[N/s]",
               "rms dtau", "energy [J]", "step [us]");
  for (const io::RunOutput& r : runs) {
    const sim::Metrics& m = r.metrics;
    std::fprintf(stderr, "%-9s %12.3f %12.3f %12.3f %12.0f %12.0f %12.0f %10.1f %10.1f%s\n",
                 r.controller.c_str(), 1e3 * m.max_translation_error, 1e3 * m.rms_translation_error,
                 1e3 * m.max_rotation_error, m.max_tension, m.max_tension_rate,
                 m.max_rms_tension_rate, m.energy, m.control_time_us.median,
                 r.result.status == sim::SimulationStatus::completed ? "" : "  (stopped early)");
  }
}

}  // namespace

int run_compare(const CompareArgs& args) {
  const io::Scenario scenario = io::load_scenario(args.scenario);
  std::vector<std::string> names =
      args.controllers.empty() ? scenario.controller_names() : args.controllers;
  if (names.empty())
    throw InputError("controllers", "none", "at least one of pid_plus, smc, mpc", scenario.path);
  // Refuse unknown or unconfigured names before anything runs.
  for (const std::string& name : names) (void)io::make_controller(scenario, name);
  if (!preflight_allows_run(scenario, args.scenario, args.force)) return kExitBadInput;

  std::error_code ec;
  fs::create_directories(args.out, ec);
  if (ec) throw Error(args.out + ": cannot create the output folder (" + ec.message() + ")");
  // A previous study's report must not look like this one's while it runs.
  for (const char* stale : {"report.md", "metrics.csv", "replay.html"}) fs::remove(fs::path(args.out) / stale, ec);

  std::vector<io::RunOutput> runs;
  bool all_complete = true;
  for (const std::string& name : names) {
    if (!args.quiet)
      std::fprintf(stderr, "[%zu/%zu] %s\n", runs.size() + 1, names.size(), name.c_str());
    io::RunOptions options;
    if (!args.quiet) options.on_progress = print_progress;
    runs.push_back(io::run_scenario(scenario, name, options));
    io::write_run((fs::path(args.out) / name).string(), runs.back());
    print_run_warnings(args.scenario, name, runs.back().metrics, scenario.simulation.control_period);
    if (runs.back().result.status != sim::SimulationStatus::completed) {
      all_complete = false;
      std::fprintf(stderr, "cdpr: %s stopped at t = %g s: %s\n", name.c_str(),
                   runs.back().result.stop_time, runs.back().result.message.c_str());
    }
  }
  io::write_file_atomic((fs::path(args.out) / "scenario.json").string(),
                        io::scenario_json(scenario, scenario.make_reference()->duration()));
  io::write_file_atomic((fs::path(args.out) / "metrics.csv").string(), io::metrics_csv(runs));
  if (args.replay) {
    std::vector<io::ReplayRun> replay;
    for (const io::RunOutput& run : runs) replay.push_back(io::replay_run(run));
    io::write_replay((fs::path(args.out) / "replay.html").string(), scenario, replay);
  }
  print_summary(runs);

  if (args.figures) {
    const int rc = run_python_module("cdpr_study", args.out);
    if (rc != 0) {
      std::fprintf(stderr,
                   "cdpr: %s: the figures and report.md could not be made (python exit %d); "
                   "metrics are in %s/metrics.csv\n",
                   args.out.c_str(), rc, args.out.c_str());
      return kExitFailure;
    }
  }
  return all_complete ? kExitOk : kExitDiverged;
}

}  // namespace cdpr::cli
