#pragma once
// The cdpr subcommands. Each returns the process exit status; errors propagate as exceptions and
// main() turns them into one line on stderr.
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace cdpr::sim {
struct SimulationProgress;
struct Metrics;
struct SimulationConfig;
}  // namespace cdpr::sim

namespace cdpr::cli {

//! Prints a progress line to stderr, only once a run has taken more than 2 s of wall time.
void print_progress(const sim::SimulationProgress& progress);

struct InspectArgs {
  std::string robot;
  std::vector<double> pose;
  std::optional<double> sag_mass_per_length;  //!< --sag, kg/m
  std::optional<double> sag_stiffness;        //!< --stiffness, N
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
  std::optional<double> tension_min;  // N, --tension-min: replaces every cable's force_min
};
int run_import_caspr(const ImportCasprArgs& args);

struct LadderArgs {
  std::vector<std::string> scenarios;
  std::string out;
  std::vector<std::string> controllers;  // empty: all each scenario configures
  std::string rungs;                     // a LadderRules YAML file; empty: the default rules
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
  bool force = false;  // run what the pre-flight check refuses
};
int run_campaign(const CampaignArgs& args);

}  // namespace cdpr::cli

namespace cdpr::io {
struct Scenario;
struct PlausibilityWarning;
}

namespace cdpr::cli {

//! The pre-flight check (analysis::preflight) of a scenario before any run: prints one line on
//! stderr for a thin margin (a warning) or a refusal, and returns false when the task is refused
//! and `force` is not set (the caller then exits with kExitBadInput without running anything).
bool preflight_allows_run(const io::Scenario& scenario, const std::string& scenario_file,
                          bool force);

//! Prints each plausibility warning (io::plausibility_warnings) as "cdpr: warning: FILE: …".
void print_plausibility_warnings(const std::vector<io::PlausibilityWarning>& warnings);

//! Prints each sim::run_warnings line of a finished run as "cdpr: warning: FILE: CONTROLLER: …".
void print_run_warnings(const std::string& scenario_file, const std::string& controller,
                        const sim::Metrics& metrics, const sim::SimulationConfig& config);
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
  std::optional<double> clearance;  // m: the interference criterion (--clearance D)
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

struct FkArgs {
  std::string robot;
  std::vector<double> lengths;  // m, one per cable
  std::vector<double> guess;    // X Y Z ROLL PITCH YAW (m, rad); empty: the default guess
};
//! Adds `fk` to the command line (apps/cdpr/fk.cpp); returns the subcommand.
CLI::App* add_fk_command(CLI::App& app, FkArgs& args);
int run_fk(const FkArgs& args);

struct CalibrateArgs {
  std::string robot, measurements, out;
  double length_noise = 0.0;  // m; 0: estimated from the residuals
  bool no_offsets = false;    // hold the length offsets at the robot file's values
};
//! Adds `calibrate` to the command line (apps/cdpr/calibrate.cpp); returns the subcommand.
CLI::App* add_calibrate_command(CLI::App& app, CalibrateArgs& args);
int run_calibrate(const CalibrateArgs& args);
struct RunArgs {
  std::string scenario, controller, robot, out;
  int max_missed_periods = 10;    // k: periods without a measurement before the safe stop
  double startup_timeout = 30.0;  // s
  bool quiet = false;
};
int run_realtime(const RunArgs& args);  // `cdpr run`

struct RobotSimArgs {
  std::string scenario, listen, out;
  double startup_timeout = 60.0;  // s
  bool quiet = false;
};
int run_robot_sim(const RobotSimArgs& args);

//! Exit statuses.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // I/O or internal error
inline constexpr int kExitBadInput = 2;  // a bad file, field or argument
inline constexpr int kExitDiverged = 3;  // a simulation stopped early (partial results marked)
inline constexpr int kExitNotConverged = 3;  // fk: no pose meets the lengths (JSON still printed)
inline constexpr int kExitSafeStop = 4;  // `cdpr run` ended in a safe stop

}  // namespace cdpr::cli
