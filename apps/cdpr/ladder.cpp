#include "cdpr/io/ladder.hpp"

#include <cstdio>

#include "cdpr/io/scenario_file.hpp"
#include "commands.hpp"

namespace cdpr::cli {

int run_ladder(const LadderArgs& args) {
  std::vector<io::Scenario> scenarios;
  for (const std::string& path : args.scenarios) {
    scenarios.push_back(io::load_scenario(path));
    (void)io::study_controllers(scenarios.back(), args.controllers);
    if (!preflight_allows_run(scenarios.back(), path, args.force)) return kExitBadInput;
  }
  io::LadderOptions options;
  options.controllers = args.controllers;
  if (!args.quiet) {
    options.on_start = [](const std::string& s, const std::string& rung, const std::string& c) {
      std::fprintf(stderr, "[ladder] %s / %s / %s\n", s.c_str(), rung.c_str(), c.c_str());
    };
    options.on_progress = print_progress;
  }
  const std::vector<io::LadderRow> rows = io::run_ladder(scenarios, args.out, options);
  bool all_complete = true;
  for (const io::LadderRow& r : rows) {
    const bool complete = r.run.result.status == sim::SimulationStatus::completed;
    all_complete = all_complete && complete;
    if (!args.quiet)
      std::fprintf(stderr, "%-22s %-12s %-9s max e %8.3f mm  rms %8.3f mm  step %7.1f us  %s\n",
                   r.scenario.c_str(), r.rung.c_str(), r.controller.c_str(),
                   1e3 * r.run.metrics.max_translation_error,
                   1e3 * r.run.metrics.rms_translation_error, r.run.metrics.control_time_us.median,
                   complete ? "" : "diverged");
  }
  if (args.figures) {
    const int rc = run_python_module("cdpr_study.ladder", args.out);
    if (rc != 0) {
      std::fprintf(stderr, "cdpr: %s: the ladder report could not be made (python exit %d)\n",
                   args.out.c_str(), rc);
      return kExitFailure;
    }
  }
  // A diverged rung is a result of the study, not a failure of the command.
  (void)all_complete;
  return kExitOk;
}

}  // namespace cdpr::cli
