#pragma once
// The cdpr subcommands. Each returns the process exit status; errors propagate as exceptions and
// main() turns them into one line on stderr.
#include <string>
#include <vector>

namespace cdpr::sim {
struct SimulationProgress;
}

namespace cdpr::cli {

//! Prints a progress line to stderr, only once a run has taken more than 2 s of wall time.
void print_progress(const sim::SimulationProgress& progress);

struct InspectArgs {
  std::string robot;
  std::vector<double> pose;
};
int run_inspect(const InspectArgs& args);

struct SimulateArgs {
  std::string scenario, controller, out;
  std::string dump_qp;
  double dump_from = -1e300, dump_to = 1e300;
  bool quiet = false;
  bool force = false;  // run even when the pre-flight check refuses the task
};
int run_simulate(const SimulateArgs& args);

struct CompareArgs {
  std::string scenario, out;
  std::vector<std::string> controllers;  // empty: all the scenario configures
  bool quiet = false;
  bool force = false;
  bool figures = true;
};
int run_compare(const CompareArgs& args);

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

//! Runs `python -m MODULE DIR` (the cdpr_study package on PYTHONPATH); returns its exit status.
int run_python_module(const std::string& module, const std::string& dir);

}  // namespace cdpr::cli

namespace cdpr::io {
struct Scenario;
}

namespace cdpr::cli {

//! The pre-flight check (sim::preflight) of a scenario before any run: prints one line on stderr
//! for a thin margin (a warning) or a refusal, and returns false when the task is refused and
//! `force` is not set (the caller then exits with kExitBadInput without running anything).
bool preflight_allows_run(const io::Scenario& scenario, const std::string& scenario_file,
                          bool force);

//! Exit statuses.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // I/O or internal error
inline constexpr int kExitBadInput = 2;  // a bad file, field or argument
inline constexpr int kExitDiverged = 3;  // a simulation stopped early (partial results marked)

}  // namespace cdpr::cli
