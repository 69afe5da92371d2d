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
#include "commands.hpp"

namespace cdpr::cli {
namespace fs = std::filesystem;

namespace {

void print_summary(const std::vector<io::RunOutput>& runs) {
  // With an elastic plant the commands are not what the cables carried: show both.
  bool cables = false;
  for (const io::RunOutput& r : runs) cables = cables || r.metrics.has_cable_tensions;
  std::fprintf(stderr, "\n%-9s %12s %12s %12s %12s", "controller", "max e [mm]", "rms e [mm]",
               "max rot[mrad]", cables ? "max cmd [N]" : "max tau [N]");
  if (cables) std::fprintf(stderr, " %12s", "cable tau[N]");
  std::fprintf(stderr, " %12s %12s %10s %10s %9s %9s\n", "max dtau[N/s]", "rms dtau", "energy [J]",
               "step [us]", "on bound", "on rate");
  for (const io::RunOutput& r : runs) {
    const sim::Metrics& m = r.metrics;
    std::fprintf(stderr, "%-9s %12.3f %12.3f %12.3f %12.0f", r.controller.c_str(),
                 1e3 * m.max_translation_error, 1e3 * m.rms_translation_error,
                 1e3 * m.max_rotation_error, m.max_tension);
    if (cables) std::fprintf(stderr, " %12.0f", m.has_cable_tensions ? m.max_cable_tension : 0.0);
    std::fprintf(stderr, " %12.0f %12.0f %10.1f %10.1f %9zu %9zu%s\n", m.max_tension_rate,
                 m.max_rms_tension_rate, m.energy, m.control_time_us.median, m.bound_steps,
                 m.rate_limited_steps,
                 r.result.status == sim::SimulationStatus::completed ? "" : "  (stopped early)");
  }
}

}  // namespace

int run_compare(const CompareArgs& args) {
  const io::Scenario scenario = io::load_scenario(args.scenario);
  const std::vector<std::string> names = io::study_controllers(scenario, args.controllers);
  if (!preflight_allows_run(scenario, args.scenario, args.force)) return kExitBadInput;

  io::StudyOptions options;
  if (!args.quiet) {
    options.on_start = [](std::size_t i, std::size_t n, const std::string& name) {
      std::fprintf(stderr, "[%zu/%zu] %s\n", i, n, name.c_str());
    };
    options.on_progress = print_progress;
  }
  options.on_run_done = [&](const io::RunOutput& run) {
    print_run_warnings(args.scenario, run.controller, run.metrics, scenario.simulation);
  };
  options.replay = args.replay;
  const std::vector<io::RunOutput> runs = io::run_study(scenario, names, args.out, options);
  bool all_complete = true;
  for (const io::RunOutput& run : runs) {
    if (run.result.status == sim::SimulationStatus::completed) continue;
    all_complete = false;
    std::fprintf(stderr, "cdpr: %s stopped at t = %g s: %s\n", run.controller.c_str(),
                 run.result.stop_time, run.result.message.c_str());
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
