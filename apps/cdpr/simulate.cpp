#include <cstdio>
#include <filesystem>
#include <functional>

#include "cdpr/analysis/preflight.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/qp_dump.hpp"
#include "cdpr/io/replay.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "commands.hpp"

namespace cdpr::cli {

bool preflight_allows_run(const io::Scenario& scenario, const std::string& scenario_file,
                          bool force) {
  analysis::PreflightSettings settings;
  settings.min_cable_clearance = scenario.clearance;
  settings.refuse_interference = scenario.clearance_given;
  const analysis::PreflightReport report =
      analysis::preflight(*scenario.robot, *scenario.make_reference(), scenario.tension, settings);
  if (!report.interference_warning.empty())
    std::fprintf(stderr,
                 "cdpr: warning: %s: pre-flight: %s (give the scenario a `clearance` to refuse "
                 "this)\n",
                 scenario_file.c_str(), report.interference_warning.c_str());
  const std::string line = report.summary();
  switch (report.verdict) {
    case analysis::PreflightVerdict::ok:
      return true;
    case analysis::PreflightVerdict::thin_margin:
      std::fprintf(stderr, "cdpr: warning: %s: pre-flight: %s\n", scenario_file.c_str(),
                   line.c_str());
      return true;
    case analysis::PreflightVerdict::refused:
      if (force) {
        std::fprintf(stderr, "cdpr: warning: %s: pre-flight: %s; running anyway (--force)\n",
                     scenario_file.c_str(), line.c_str());
        return true;
      }
      std::fprintf(stderr, "cdpr: %s: pre-flight: %s (--force runs it anyway)\n",
                   scenario_file.c_str(), line.c_str());
      return false;
  }
  return false;
}

int run_simulate(const SimulateArgs& args) {
  const io::Scenario scenario = io::load_scenario(args.scenario);
  (void)io::make_controller(scenario, args.controller);  // an unknown name fails before anything
  if (!args.dump_qp.empty() && args.controller != "mpc")
    throw InputError("--dump-qp", args.dump_qp,
                     "--controller mpc (only the MPC solves a QP per step)");
  if (!preflight_allows_run(scenario, args.scenario, args.force)) return kExitBadInput;
  // Fail on an unusable output folder now, not after the run.
  std::error_code ec;
  std::filesystem::create_directories(args.out, ec);
  if (ec) throw Error(args.out + ": cannot create the output folder (" + ec.message() + ")");
  // Results of an earlier run must not pass for this one's if this one fails or is killed.
  for (const char* stale : {"timeseries.csv", "metrics.json", "replay.html"})
    std::filesystem::remove(std::filesystem::path(args.out) / stale, ec);

  io::RunOptions options;
  if (!args.quiet) options.on_progress = print_progress;
  io::RunOutput run;
  if (args.dump_qp.empty()) {
    run = io::run_scenario(scenario, args.controller, options);
  } else {
    // The run, then its replay with the dump, so that the dump's work is not timed as control.
    const auto dump_progress = [](const sim::SimulationProgress& p) {
      if (p.wall_seconds >= 2.0)
        std::fprintf(stderr, "[cdpr] QP dump: %3.0f %% (t = %.2f of %.2f s, %.1f s wall)\n",
                     100.0 * p.fraction, p.time, p.duration, p.wall_seconds);
    };
    run = io::run_scenario_with_qp_dump(
        scenario, args.controller, {args.dump_qp, args.dump_from, args.dump_to}, options,
        args.quiet ? std::function<void(const sim::SimulationProgress&)>{} : dump_progress);
  }
  io::write_run(args.out, run);
  if (args.replay)
    io::write_replay((std::filesystem::path(args.out) / "replay.html").string(), scenario,
                     {io::replay_run(run)});
  print_run_warnings(args.scenario, args.controller, run.metrics,
                     scenario.simulation.control_period);
  if (run.result.status != sim::SimulationStatus::completed) {
    std::fprintf(stderr,
                 "cdpr: %s: %s stopped at t = %g s: %s (partial results in %s, marked "
                 "complete=false)\n",
                 args.scenario.c_str(), args.controller.c_str(), run.result.stop_time,
                 run.result.message.c_str(), args.out.c_str());
    return kExitDiverged;
  }
  if (!args.quiet) {
    const sim::Metrics& m = run.metrics;
    std::fprintf(stderr,
                 "%s: max e_trans %.3f mm, rms %.3f mm, max tension %.0f N, max rate %.0f N/s, "
                 "energy %.1f J, step %.1f us median -> %s\n",
                 args.controller.c_str(), 1e3 * m.max_translation_error,
                 1e3 * m.rms_translation_error, m.max_tension, m.max_tension_rate, m.energy,
                 m.control_time_us.median, args.out.c_str());
  }
  return kExitOk;
}

}  // namespace cdpr::cli
