#include "cdpr/io/prediction.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "commands.hpp"

namespace cdpr::cli {
namespace fs = std::filesystem;

int run_prediction(const PredictionArgs& args) {
  // Every input is checked before anything runs or any file is touched.
  if (args.every < 1)
    throw InputError("--every", std::to_string(args.every), "an integer >= 1 (control steps)");
  const io::Scenario scenario = io::load_scenario(args.scenario);
  (void)io::make_controller(scenario, "mpc");  // no MPC: one line naming controllers.mpc
  std::unique_ptr<io::Scenario> sweep;
  if (!args.sweep.empty()) {
    sweep = std::make_unique<io::Scenario>(io::load_scenario(args.sweep));
    (void)io::make_controller(*sweep, "mpc");
  }
  if (!preflight_allows_run(scenario, args.scenario, args.force)) return kExitBadInput;
  if (sweep && !preflight_allows_run(*sweep, args.sweep, args.force)) return kExitBadInput;
  io::create_output_folder(args.out);
  std::error_code ec;
  // An earlier run's results must not pass for this one's if this one fails or is killed.
  for (const char* stale : io::kPredictionOutputs) fs::remove(fs::path(args.out) / stale, ec);

  const auto progress_for = [&](const char* label) {
    return [label, quiet = args.quiet](const sim::SimulationProgress& p) {
      if (quiet || p.wall_seconds < 2.0) return;
      std::fprintf(stderr, "[cdpr] prediction (%s): %3.0f %% (t = %.2f of %.2f s, %.1f s wall)\n",
                   label, 100.0 * p.fraction, p.time, p.duration, p.wall_seconds);
    };
  };
  io::PredictionOptions options;
  options.every = args.every;
  options.on_progress = progress_for("run");
  const io::PredictionRun run = io::run_prediction(scenario, options);
  print_run_warnings(args.scenario, "mpc", run.run.metrics, scenario.simulation);
  std::unique_ptr<io::PredictionRun> sweep_run;
  if (sweep) {
    options.on_progress = progress_for("sweep");
    sweep_run = std::make_unique<io::PredictionRun>(io::run_prediction(*sweep, options));
    print_run_warnings(args.sweep, "mpc", sweep_run->run.metrics, sweep->simulation);
  }
  io::write_prediction(args.out, run, sweep_run.get());

  bool complete = true;
  for (const io::PredictionRun* r :
       {&run, static_cast<const io::PredictionRun*>(sweep_run.get())}) {
    if (r == nullptr || r->run.result.status == sim::SimulationStatus::completed) continue;
    complete = false;
    std::fprintf(stderr,
                 "cdpr: %s: mpc stopped at t = %g s: %s (prediction errors up to there in %s)\n",
                 r->scenario.c_str(), r->run.result.stop_time, r->run.result.message.c_str(),
                 args.out.c_str());
  }
  if (!args.quiet) {
    const sim::PredictionErrorRecord& e = run.errors;
    double lti = 0.0, ltv = 0.0;
    for (const sim::PredictionSample& s : e.samples) {
      lti = std::max(lti, s.lti.translation[e.horizon - 1]);
      ltv = std::max(ltv, s.ltv.translation[e.horizon - 1]);
    }
    std::fprintf(stderr,
                 "prediction: %zu samples, last stage (%.3g s ahead): max e_trans LTI %.3g mm, "
                 "LTV %.3g mm -> %s/report.md\n",
                 e.samples.size(), e.horizon * e.time_step, 1e3 * lti, 1e3 * ltv, args.out.c_str());
  }
  if (args.figures) {
    const int rc = run_python_module("cdpr_prediction", args.out);
    if (rc != 0) {
      std::fprintf(stderr,
                   "cdpr: %s: the prediction figures could not be made (python exit %d); the "
                   "results are in %s/prediction.csv and report.md\n",
                   args.out.c_str(), rc, args.out.c_str());
      return kExitFailure;
    }
  }
  return complete ? kExitOk : kExitDiverged;
}

}  // namespace cdpr::cli
