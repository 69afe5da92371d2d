#pragma once
//! `cdpr prediction`: the open-loop prediction error of the MPC's LTI and LTV models against the
//! nonlinear plant over the horizon, along the MPC's closed-loop run (sim/prediction_error.hpp;
//! docs/prediction.md).
#include <functional>
#include <string>

#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "cdpr/sim/prediction_error.hpp"

namespace cdpr::io {

struct PredictionOptions {
  int every = 10;  //!< one sample every `every` control steps (>= 1)
  std::function<void(const sim::SimulationProgress&)> on_progress;
};

struct PredictionRun {
  std::string scenario;  //!< the scenario file
  std::string plant;     //!< the loop's plant, in words (for the report)
  RunOutput run;         //!< the MPC's closed loop (the scenario's plant, as `cdpr simulate`)
  sim::PredictionErrorRecord errors;
};

//! Runs the scenario's MPC in its closed loop with a sim::PredictionErrorObserver (the MPC's own
//! robot model, horizon and control period, the scenario's RK4 sub-steps). Throws InputError when
//! the scenario has no MPC or `every` < 1 (field `--every`).
PredictionRun run_prediction(const Scenario& scenario, const PredictionOptions& options = {});

//! prediction.csv: `t, model, stage, e_trans, e_rot`, a row per sample, model (lti, then ltv)
//! and stage 1 … N; numbers in shortest round-trip form.
std::string prediction_csv(const sim::PredictionErrorRecord& errors);

//! samples.csv: a row per sample: `t`, the true pose `x … yaw`, `speed_ref`, `speed` (m/s),
//! `angular_speed_ref`, `angular_speed` (rad/s).
std::string prediction_samples_csv(const sim::PredictionErrorRecord& errors);

//! report.md: what was measured, per model the mean and max errors at stages 1, N/2 and N, and
//! where the LTI model breaks down (by speed, the worst sample, against the tracking error);
//! the same for the sweep when given.
std::string prediction_report(const PredictionRun& run, const PredictionRun* sweep);

//! summary.json: what the figures need besides the CSVs (horizon, Δt, every, scenario names).
std::string prediction_summary_json(const PredictionRun& run, const PredictionRun* sweep);

//! The files `cdpr prediction` writes (figures aside), for removing an earlier run's first.
inline constexpr const char* kPredictionOutputs[] = {"prediction.csv",
                                                     "samples.csv",
                                                     "summary.json",
                                                     "report.md",
                                                     "sweep/prediction.csv",
                                                     "sweep/samples.csv",
                                                     "fig_error_vs_stage.png",
                                                     "fig_error_vs_stage.svg",
                                                     "fig_error_vs_speed.png",
                                                     "fig_error_vs_speed.svg",
                                                     "fig_error_vs_position.png",
                                                     "fig_error_vs_position.svg"};

//! Writes DIR/prediction.csv, samples.csv, summary.json (and DIR/sweep/… for a sweep), then
//! DIR/report.md last, each atomically.
void write_prediction(const std::string& dir, const PredictionRun& run, const PredictionRun* sweep);

}  // namespace cdpr::io
