#pragma once
//! Running scenarios and writing their results: what `cdpr simulate` and `cdpr compare` do, as a
//! library API (so bindings and scripts call exactly the same thing).
#include <functional>
#include <string>
#include <vector>

#include "cdpr/io/scenario_file.hpp"
#include "cdpr/sim/record.hpp"

namespace cdpr::io {

struct RunOptions {
  std::function<void(const sim::SimulationProgress&)> on_progress;  //!< see SimulationConfig
  //! Called after every MPC step with (t, problem, result) when the controller is the MPC
  //! (the QP dump uses it). Empty: not called.
  std::function<void(double, const qp::Problem&, const qp::Result&)> on_mpc_qp;
};

struct RunOutput {
  std::string controller;
  sim::SimulationResult result;
  sim::Metrics metrics;
};

//! Builds the controller, the trajectory and runs the closed loop of the scenario.
RunOutput run_scenario(const Scenario& scenario, const std::string& controller,
                       const RunOptions& options = {});

//! Writes DIR/timeseries.csv and DIR/metrics.json (atomically; creates DIR).
void write_run(const std::string& dir, const RunOutput& run);

//! metrics.csv of a study: a row per controller.
std::string metrics_csv(const std::vector<RunOutput>& runs);

//! scenario.json: what the report needs to describe the scenario (see python/cdpr_study).
std::string scenario_json(const Scenario& scenario, double trajectory_duration);

//! The folder holding the cdpr_study Python package (installed copy first, else the source tree).
std::string study_python_dir();

}  // namespace cdpr::io
