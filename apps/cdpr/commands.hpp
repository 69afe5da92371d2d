#pragma once
// The cdpr subcommands. Each returns the process exit status; errors propagate as exceptions and
// main() turns them into one line on stderr.
#include <string>
#include <vector>

namespace cdpr::sim {
struct SimulationProgress;
struct Metrics;
}  // namespace cdpr::sim

namespace cdpr::cli {

//! Prints a progress line to stderr, only once a run has taken more than 2 s of wall time.
void print_progress(const sim::SimulationProgress& progress);

struct InspectArgs {
  std::string robot;
  std::vector<double> pose;
  std::string plant;  // --plant SCENARIO: its plant's cable–drum modes, the as-built MPC's rule
};
int run_inspect(const InspectArgs& args);

struct SimulateArgs {
  std::string scenario, controller, out;
  std::string dump_qp;
  double dump_from = -1e300, dump_to = 1e300;
  bool quiet = false;
  bool force = false;  // run even when the pre-flight check refuses the task
  bool replay = true;  // write replay.html
};
int run_simulate(const SimulateArgs& args);

struct CompareArgs {
  std::string scenario, out;
  std::vector<std::string> controllers;  // empty: all the scenario configures
  bool quiet = false;
  bool force = false;
  bool figures = true;
  bool replay = true;  // write replay.html
};
int run_compare(const CompareArgs& args);

struct ImportCasprArgs {
  std::string bodies, cables, out;
  std::string cable_set;  // empty: the cables file's default_cable_set
};
int run_import_caspr(const ImportCasprArgs& args);

struct LadderArgs {
  std::vector<std::string> scenarios;
  std::string out;
  std::vector<std::string> controllers;  // empty: all each scenario configures
  bool quiet = false;
  bool force = false;
  bool figures = true;
};
int run_ladder(const LadderArgs& args);

struct CampaignArgs {
  std::string campaign, out;
  int jobs = 0;  // 0: every core
  bool resume = false;
  std::string shard;   // "I/K" or empty
  long long run = -1;  // >= 0: only that run, with its full outputs
  bool quiet = false;
  bool figures = true;
};
int run_campaign(const CampaignArgs& args);

}  // namespace cdpr::cli

namespace cdpr::io {
struct Scenario;
}

namespace cdpr::cli {

//! The pre-flight check (analysis::preflight) of a scenario before any run: prints one line on
//! stderr for a thin margin (a warning) or a refusal, and returns false when the task is refused
//! and `force` is not set (the caller then exits with kExitBadInput without running anything).
bool preflight_allows_run(const io::Scenario& scenario, const std::string& scenario_file,
                          bool force);

//! Prints each sim::run_warnings line of a finished run as "cdpr: warning: FILE: CONTROLLER: …".
void print_run_warnings(const std::string& scenario_file, const std::string& controller,
                        const sim::Metrics& metrics, double control_period);
//! Runs `python -m MODULE DIR` with the project's python/ folder on PYTHONPATH (the figures of
//! compare and workspace); returns its exit status (127 when python cannot be started).
int run_python_module(const std::string& module, const std::string& dir);

struct WorkspaceArgs {
  std::string robot, out;
  std::vector<double> box;              // XMIN XMAX YMIN YMAX ZMIN ZMAX (m)
  double step = 0.0;                    // m
  std::vector<double> orientation;      // ROLL PITCH YAW (rad), fixed
  std::vector<double> orientation_box;  // RMIN RMAX PMIN PMAX YMIN YMAX (rad), a grid
  double angle_step = 0.0;              // rad, of orientation_box
  std::vector<double> external_wrench_min, external_wrench_max;  // N, N·m
  double moment_length = 1.0;                                    // m
  int threads = 0;
  bool figures = true;
  bool quiet = false;
};
int run_workspace(const WorkspaceArgs& args);

struct PredictionArgs {
  std::string scenario, out;
  std::string sweep;  // a second scenario: the error over the workspace (empty: none)
  int every = 10;     // one sample every `every` control steps
  bool quiet = false;
  bool force = false;
  bool figures = true;
};
int run_prediction(const PredictionArgs& args);

//! Exit statuses.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // I/O or internal error
inline constexpr int kExitBadInput = 2;  // a bad file, field or argument
inline constexpr int kExitDiverged = 3;  // a simulation stopped early (partial results marked)

}  // namespace cdpr::cli
