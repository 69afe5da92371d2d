#pragma once
//! Running scenarios and writing their results: what `cdpr simulate`, `cdpr compare` and
//! `cdpr ladder` do, as a library API (so bindings and scripts call exactly the same thing).
#include <functional>
#include <string>
#include <vector>

#include "cdpr/io/scenario_file.hpp"
#include "cdpr/sim/record.hpp"
#include "cdpr/sim/tick_observer.hpp"

namespace cdpr::io {

struct RunOptions {
  std::function<void(const sim::SimulationProgress&)> on_progress;  //!< after each tenth
  std::vector<sim::TickObserver*> observers;  //!< see every tick (e.g. the QP dump)
  //! Asked inside long control periods (every sim::kSubstepsPerPoll sub-steps); may throw.
  sim::SubstepPoll* substep_poll = nullptr;
};

struct RunOutput {
  std::string controller;
  sim::SimulationResult result;
  sim::Metrics metrics;
  int plant_substeps = 0;  //!< integration steps per control period the plant took
};

//! Builds the controller (on the scenario's robot), the trajectory, the loop (the ideal one, or
//! the robot as built of `plant`, seeded by plant.seed) and runs it.
RunOutput run_scenario(const Scenario& scenario, const std::string& controller,
                       const RunOptions& options = {});

//! Writes DIR/timeseries.csv and DIR/metrics.json (atomically; creates DIR).
void write_run(const std::string& dir, const RunOutput& run);

//! metrics.csv of a study: a row per controller.
std::string metrics_csv(const std::vector<RunOutput>& runs);

//! scenario.json: what the report needs to describe the scenario (see python/cdpr_study).
std::string scenario_json(const Scenario& scenario, double trajectory_duration);

//! The controllers a study runs: `requested`, or every one the scenario configures when empty.
//! Throws InputError for an unknown or unconfigured name, or when there is none.
std::vector<std::string> study_controllers(const Scenario& scenario,
                                           const std::vector<std::string>& requested);

struct StudyOptions {
  std::function<void(std::size_t index, std::size_t count, const std::string& controller)>
      on_start;  //!< before each run (index from 1)
  std::function<void(const sim::SimulationProgress&)> on_progress;
  //! After each run, once its files are written (the CLI prints its warnings there).
  std::function<void(const RunOutput& run)> on_run_done;
  bool replay = true;  //!< also write DIR/replay.html with every run (see replay.hpp)
};

//! `cdpr compare` without the figures: each controller's run into DIR/<name>/, then
//! DIR/scenario.json, DIR/metrics.csv and DIR/replay.html (a previous study's report.md,
//! metrics.csv and replay.html are removed first, so they cannot pass for this one's).
std::vector<RunOutput> run_study(const Scenario& scenario, const std::vector<std::string>& names,
                                 const std::string& out_dir, const StudyOptions& options = {});

//! The folder holding the cdpr_study Python package (installed copy first, else the source tree).
std::string study_python_dir();

}  // namespace cdpr::io
