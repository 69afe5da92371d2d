#include "cdpr/io/ladder.hpp"

#include <cstdio>

#include "cdpr/io/scenario_file.hpp"
#include "commands.hpp"

namespace cdpr::cli {

int run_ladder(const LadderArgs& args) {
  if (!args.rungs.empty()) (void)io::load_ladder_rules(args.rungs);  // a bad file fails first
  std::vector<io::Scenario> scenarios;
  for (const std::string& path : args.scenarios) {
    scenarios.push_back(io::load_scenario(path));
    (void)io::study_controllers(scenarios.back(), args.controllers);
    if (!preflight_allows_run(scenarios.back(), path, args.force)) return kExitBadInput;
  }
  io::LadderOptions options;
  options.controllers = args.controllers;
  if (!args.rungs.empty()) options.rules = io::load_ladder_rules(args.rungs);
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
    const sim::Metrics& m = r.run.metrics;
    if (m.slack_cable_steps > 0)
      std::fprintf(stderr,
                   "cdpr: warning: %s / %s / %s: a cable went slack (tension <= 0) in %zu of %zu "
                   "steps (ladder.csv, slack_cable_steps)\n",
                   r.scenario.c_str(), r.rung.c_str(), r.controller.c_str(), m.slack_cable_steps,
                   m.saturation.samples);
    if (m.cable_over_max_steps > 0)
      std::fprintf(stderr,
                   "cdpr: warning: %s / %s / %s: a cable pulled beyond tau_max in %zu of %zu "
                   "steps (max cable tension %.4g N)\n",
                   r.scenario.c_str(), r.rung.c_str(), r.controller.c_str(), m.cable_over_max_steps,
                   m.saturation.samples, m.max_cable_tension);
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
