// Hostile input through the command line: malformed, hostile and infeasible robot and scenario
// files and arguments. Every one must end with a non-zero status below 128 (no crash), within a
// time limit (no hang), with at most two lines on stderr, and leave nothing in the output folder
// that looks like a complete result. Then a diverging run, whose partial results are marked and
// whose tensions stay finite and inside the limits.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/paths.hpp"
#include "support/short_loops.hpp"

namespace {
namespace fs = std::filesystem;

// A whole closed loop through the CLI takes seconds in Release and minutes under the sanitizers.
constexpr int kTimeoutSeconds = cdpr::test::kShortLoops ? 400 : 60;
constexpr int kTimedOut = 124;  // coreutils timeout(1)

struct Output {
  int status = -1;  // exit status; 128 + signal when killed
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path work_root() {
  return fs::temp_directory_path() / ("cdpr_robust_" + std::to_string(::getpid()));
}

fs::path case_dir(const std::string& name) {
  const fs::path d = work_root() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

//! Runs the CLI under timeout(1), arguments already shell-quoted.
Output run(const std::string& args) {
  const fs::path dir = work_root();
  fs::create_directories(dir);
  const std::string cmd =
      "timeout -k 5 " + std::to_string(kTimeoutSeconds) + " " + quote(CDPR_CLI_PATH) + " " + args +
      " </dev/null >" + quote((dir / "stdout").string()) + " 2>" + quote((dir / "stderr").string());
  const int raw = std::system(cmd.c_str());
  Output o;
  if (WIFEXITED(raw)) o.status = WEXITSTATUS(raw);
  if (WIFSIGNALED(raw)) o.status = 128 + WTERMSIG(raw);
  o.out = slurp(dir / "stdout");
  o.err = slurp(dir / "stderr");
  return o;
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

const std::string& robot_text() {
  static const std::string text = slurp(cdpr::test::example_robot());
  return text;
}

const std::string& scenario_text() {
  static const std::string text = slurp(cdpr::test::example_scenario());
  return text;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the example file";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

//! The example scenario pointing at robot.yaml beside it.
std::string scenario_with_local_robot(std::string scenario = scenario_text()) {
  return replaced(std::move(scenario), "../robots/hephaestus_standin.yaml", "robot.yaml");
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

//! No result in `out` that looks complete: no timeseries.csv, no metrics.json saying complete.
void expect_no_complete_result(const fs::path& out) {
  if (!fs::exists(out)) return;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    EXPECT_NE(name, "timeseries.csv") << entry.path();
    EXPECT_NE(name, "metrics.csv") << entry.path();
    EXPECT_NE(name, "report.md") << entry.path();
    if (name == "metrics.json") {
      const auto j = nlohmann::json::parse(slurp(entry.path()), nullptr, false);
      EXPECT_FALSE(j.is_object() && j.value("complete", false)) << entry.path();
    }
  }
}

//! The common contract of a refused input.
void expect_clean_refusal(const Output& o, const fs::path& out, const std::string& must_mention,
                          const std::string& label) {
  SCOPED_TRACE(label);
  EXPECT_NE(o.status, 0) << o.err;
  EXPECT_NE(o.status, kTimedOut) << "hang";
  EXPECT_LT(o.status, 128) << "killed by a signal: " << o.err;
  EXPECT_GE(o.status, 1);
  EXPECT_GE(count_lines(o.err), 1) << "no error message";
  EXPECT_LE(count_lines(o.err), 2) << o.err;
  EXPECT_EQ(o.err.rfind("cdpr: ", 0), 0u) << o.err;
  if (!must_mention.empty()) {
    EXPECT_NE(o.err.find(must_mention), std::string::npos) << o.err;
  }
  expect_no_complete_result(out);
}

struct FileCase {
  std::string name;
  std::string robot;         //!< robot.yaml beside the scenario ("" = the example robot)
  std::string scenario;      //!< scenario.yaml ("" = the example scenario on robot.yaml)
  std::string controller;    //!< "" = smc
  std::string must_mention;  //!< a substring of the error (the field, usually)
  int status = 2;            //!< expected exit status
};

void run_file_case(const FileCase& c) {
  const fs::path dir = case_dir(c.name);
  write(dir / "robot.yaml", c.robot.empty() ? robot_text() : c.robot);
  write(dir / "scenario.yaml", c.scenario.empty() ? scenario_with_local_robot() : c.scenario);
  const fs::path out = dir / "out";
  const Output o = run("simulate " + quote((dir / "scenario.yaml").string()) + " --controller " +
                       (c.controller.empty() ? "smc" : c.controller) + " --out " +
                       quote(out.string()) + " --quiet");
  expect_clean_refusal(o, out, c.must_mention, c.name);
  EXPECT_EQ(o.status, c.status) << c.name << ": " << o.err;
  std::error_code ignored;
  fs::remove_all(dir, ignored);  // some cases are large (a 17 MiB file)
}

std::string billion_laughs(const std::string& key) {
  std::string text = "a: &a [\"lol\", \"lol\", \"lol\", \"lol\", \"lol\", \"lol\", \"lol\"]\n";
  const std::string names = "abcdefghij";
  for (std::size_t i = 1; i < names.size(); ++i) {
    text += std::string(1, names[i]) + ": &" + names[i] + " [";
    for (int k = 0; k < 9; ++k) text += std::string(k ? ", " : "") + "*" + names[i - 1];
    text += "]\n";
  }
  return text + key + ": [*j, *j, *j, *j, *j, *j, *j, *j, *j]\n";
}

TEST(RobustnessRobotFiles, EveryBadRobotIsRefusedInOneLine) {
  const std::string r = robot_text();
  std::string binary;
  for (int i = 0; i < 512; ++i) binary += static_cast<char>((i * 37 + 11) % 256);
  const std::vector<FileCase> cases = {
      {"missing_mass", replaced(r, "  mass: 1000.0\n", ""), "", "", "platform.mass"},
      {"mistyped_mass", replaced(r, "mass: 1000.0", "mass: heavy"), "", "", "platform.mass"},
      {"quoted_number", replaced(r, "mass: 1000.0", "mass: \"1000\""), "", "", "platform.mass"},
      {"nan_mass", replaced(r, "mass: 1000.0", "mass: .nan"), "", "", "platform.mass"},
      {"infinite_gravity", replaced(r, "gravity: 9.81", "gravity: .inf"), "", "", "gravity"},
      {"overflowing_number", replaced(r, "mass: 1000.0", "mass: 1e999"), "", "", "platform.mass"},
      {"five_cables", r.substr(0, r.find("  - {anchor: [4.0, -7.0,  0.0]")), "", "", "cables"},
      {"negative_mass", replaced(r, "mass: 1000.0", "mass: -1000.0"), "", "", "platform.mass"},
      {"non_pd_inertia", replaced(r, "[400.0, 100.0, 400.0]", "[[1, 2, 0], [2, 1, 0], [0, 0, 1]]"),
       "", "", "platform.inertia"},
      {"min_equals_max", replaced(r, "{min: 100.0, max: 14000.0}", "{min: 500.0, max: 500.0}"), "",
       "", "tension.max"},
      {"unknown_key", replaced(r, "gravity: 9.81", "gravity: 9.81\ncolour: blue"), "", "",
       "colour"},
      {"repeated_key", replaced(r, "gravity: 9.81", "gravity: 9.81\ngravity: 1.62"), "", "",
       "gravity"},
      {"billion_laughs", billion_laughs("cables"), "", "", "robot.yaml"},
      {"deep_nesting", "name: " + std::string(20000, '[') + std::string(20000, ']') + "\n", "", "",
       "robot.yaml"},
      {"huge_numbers", replaced(r, "mass: 1000.0", "mass: 1e308"), "", "", "weight"},
      {"binary_junk", binary, "", "", "robot.yaml"},
      {"empty_file", " ", "", "", "robot.yaml"},
      {"stray_comma", ",0,", "", "", "YAML syntax"},  // yaml-cpp 0.7's LoadAll loops on it
      {"two_documents", r + "---\n" + r, "", "", "YAML syntax"},
      {"oversized_file", r + std::string(17u << 20, '#') + "\n", "", "", "MiB"},
  };
  for (const FileCase& c : cases) run_file_case(c);
}

TEST(RobustnessScenarioFiles, EveryBadScenarioIsRefusedInOneLine) {
  const std::string s = scenario_with_local_robot();
  const std::vector<FileCase> cases = {
      {"negative_period", "", replaced(s, "control_period: 0.001", "control_period: -0.001"), "",
       "control_period"},
      {"zero_jerk", "", replaced(s, "max_jerk: 1.0", "max_jerk: 0"), "", "trajectory.max_jerk"},
      {"horizon_zero", "", replaced(s, "horizon: 20", "horizon: 0"), "mpc",
       "controllers.mpc.horizon"},
      {"horizon_too_large_for_memory", "", replaced(s, "horizon: 20", "horizon: 9000"), "mpc",
       "controllers.mpc.horizon"},
      {"endless_hold", "", replaced(s, "hold: 1.0", "hold: 1.0e12"), "", "control_period"},
      {"unplannable_goal", "", replaced(s, "goal:  [2.0,  0.0, 4.5", "goal:  [1e308, -1e308, 4.5"),
       "", "trajectory"},
      {"missing_robot", "", replaced(s, "robot: robot.yaml", "robot: nowhere.yaml"), "", "robot"},
      {"robot_is_a_directory", "", replaced(s, "robot: robot.yaml", "robot: ."), "", "robot"},
      {"robot_is_an_endless_device", "", replaced(s, "robot: robot.yaml", "robot: /dev/zero"), "",
       "not a file"},
      {"missing_trajectory", "",
       s.substr(0, s.find("trajectory:")) + s.substr(s.find("disturbances:")), "", "trajectory"},
      {"scenario_billion_laughs", "", "robot: robot.yaml\n" + billion_laughs("disturbances"), "",
       "scenario.yaml"},
      {"empty_scenario", "", "\n", "", "scenario.yaml"},
      {"unconfigured_controller", "",
       s.substr(0, s.find("  pid_plus:")) + s.substr(s.find("  smc:")), "pid_plus",
       "controllers.pid_plus"},
      {"unknown_controller", "", "", "lqr", "lqr"},
      {"bad_wrench_weights", "",
       replaced(s, "wrench_weights: [1.0, 1.0", "wrench_weights: [-1.0, 1.0"), "",
       "tension_distribution.wrench_weights"},
      {"nul_in_robot_path", "", replaced(s, "robot: robot.yaml", "robot: \"robot\\0.yaml\""), "",
       "robot"},
      {"infeasible_goal_above_anchors", "",
       replaced(s, "goal:  [2.0,  0.0, 4.5", "goal:  [2.0,  0.0, 16.0"), "", "pre-flight"},
      {"infeasible_goal_outside_the_frame", "",
       replaced(s, "goal:  [2.0,  0.0, 4.5", "goal:  [9.0,  0.0, 4.5"), "", "infeasible"},
  };
  for (const FileCase& c : cases) run_file_case(c);
}

// Issue #27: misuse that once gave an internal message (exit 1) or a hang.
TEST(RobustnessScenarioFiles, AbsurdMagnitudesAreRefusedNamingTheField) {
  const std::string s = scenario_with_local_robot();
  const std::string as_built = slurp(cdpr::test::source_dir() + "/scenarios/paper_as_built.yaml");
  const std::string plant = as_built.substr(as_built.find("plant:"));
  const std::vector<FileCase> cases = {
      // Once "compute_cable_state: cable 0 has zero length" (exit 1).
      {"kalman_force_sigma_1e300", "",
       replaced(
           s, "max_tension_rate: 8.0e5}",
           "max_tension_rate: 8.0e5, estimator: kalman, kalman: {initial_force_sigma: 1e300}}"),
       "mpc", "controllers.mpc.kalman.initial_force_sigma"},
      // Once "RateLimitedSolver::solve: g is not finite" (exit 1).
      {"weight_pose_1e308", "", replaced(s, "weight_pose: 6.0e9", "weight_pose: 1e308"), "mpc",
       "controllers.mpc.weight_pose"},
      // Once a hang with nothing on stderr: over a million sub-steps per control period.
      {"drum_inertia_1e-15", "", s + replaced(plant, "inertia: 0.01", "inertia: 1.0e-15"), "smc",
       "plant.winches.inertia"},
      {"robot_name_not_utf8", replaced(robot_text(), "name: ", "name: \"Co\xff\xfeGi\xfd\" #"), "",
       "", "name"},
  };
  for (const FileCase& c : cases) run_file_case(c);
}

TEST(RobustnessArguments, OutputPathsInTheWayAreNamedWithTheRealReason) {
  const fs::path dir = case_dir("out_in_the_way");
  const std::string scenario = quote(cdpr::test::example_scenario());
  write(dir / "a_file", "not a folder\n");
  // A folder where timeseries.csv goes: once "cannot rename into place (Success)".
  fs::create_directories(dir / "out" / "timeseries.csv" / "keep");
  const Output blocked = run("simulate " + scenario + " --controller smc --quiet --out " +
                             quote((dir / "out").string()));
  expect_clean_refusal(blocked, dir / "none", "timeseries.csv", "folder_in_the_way");
  EXPECT_EQ(blocked.status, 2) << blocked.err;
  EXPECT_EQ(blocked.err.find("Success"), std::string::npos) << blocked.err;
  EXPECT_NE(blocked.err.find("folder in the way"), std::string::npos) << blocked.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json"));
  // --out naming an existing file: refused before the run, as bad input.
  const Output file = run("simulate " + scenario + " --controller smc --quiet --out " +
                          quote((dir / "a_file").string()));
  expect_clean_refusal(file, dir / "none", "an existing file", "out_is_a_file");
  EXPECT_EQ(file.status, 2) << file.err;
}

TEST(RobustnessRobotFiles, NonUtf8CasprNameIsRefusedAndNothingWritten) {
  // Once written as a robot file (exit 0) that then broke inspect, compare and workspace (exit 1
  // with the JSON library's message) and left a workspace.csv without its summary.json.
  const fs::path dir = case_dir("caspr_not_utf8");
  const std::string caspr = cdpr::test::source_dir() + "/tests/io/data/caspr/";
  write(dir / "bodies.xml", replaced(slurp(caspr + "CoGiRo_bodies.xml"), "name=\"CoGiRo\"",
                                     "name=\"Co\xff\xfeGi\xfd\""));
  const fs::path robot = dir / "robot.yaml";
  const Output o = run("import caspr " + quote((dir / "bodies.xml").string()) + " " +
                       quote(caspr + "CoGiRo_cables.xml") + " --out " + quote(robot.string()));
  expect_clean_refusal(o, dir / "none", "link_rigid@name", "import");
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("bodies.xml"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("UTF-8"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(robot));
  // The same name in a robot file: workspace refuses it before writing anything.
  write(robot, replaced(robot_text(), "name: ", "name: \"Co\xff\xfeGi\xfd\" #"));
  const fs::path out = dir / "workspace";
  const Output w =
      run("workspace " + quote(robot.string()) +
          " --box 1 3 -1 1 3 5 --step 1 --no-figures --quiet --out " + quote(out.string()));
  expect_clean_refusal(w, out, "name", "workspace");
  EXPECT_EQ(w.status, 2) << w.err;
  EXPECT_FALSE(fs::exists(out / "workspace.csv"));
}

TEST(RobustnessScenarioFiles, InfeasibleTaskNamesTheScenarioTimeAndPose) {
  const fs::path dir = case_dir("infeasible_message");
  write(dir / "robot.yaml", robot_text());
  write(dir / "high.yaml",
        replaced(scenario_with_local_robot(), "goal:  [2.0,  0.0, 4.5", "goal:  [2.0,  0.0, 16.0"));
  const fs::path out = dir / "out";
  for (const char* command : {"simulate", "compare"}) {
    const std::string extra = std::string(command) == "simulate" ? " --controller mpc" : "";
    const Output o = run(std::string(command) + " " + quote((dir / "high.yaml").string()) + extra +
                         " --out " + quote(out.string()) + " --quiet");
    expect_clean_refusal(o, out, "high.yaml", command);
    EXPECT_EQ(o.status, 2) << o.err;
    EXPECT_NE(o.err.find("refused at t = "), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("pose"), std::string::npos) << o.err;
    EXPECT_NE(o.err.find("--force"), std::string::npos) << o.err;
  }
}

TEST(RobustnessArguments, BadArgumentsAreRefusedInOneLine) {
  const fs::path dir = case_dir("arguments");
  const std::string scenario = quote(cdpr::test::example_scenario());
  const fs::path out = dir / "out";
  write(dir / "a_file", "not a folder\n");
  struct ArgCase {
    std::string name, args, must_mention;
  };
  const std::vector<ArgCase> cases = {
      {"no_subcommand", "", ""},
      {"missing_out", "simulate " + scenario + " --controller smc", "--out"},
      {"missing_scenario", "simulate --controller smc --out " + quote(out.string()), ""},
      {"scenario_is_a_directory",
       "simulate " + quote(dir.string()) + " --controller smc --out " + quote(out.string()),
       "directory"},
      {"scenario_missing",
       "simulate " + quote((dir / "none.yaml").string()) + " --controller smc --out " +
           quote(out.string()),
       "none.yaml"},
      {"dump_qp_without_mpc",
       "simulate " + scenario + " --controller smc --dump-qp " + quote((dir / "q").string()) +
           " --out " + quote(out.string()),
       "--dump-qp"},
      {"unwritable_out_folder",
       "simulate " + scenario + " --controller smc --quiet --out " +
           quote((dir / "a_file" / "sub").string()),
       "a_file"},
      {"compare_unknown_controller",
       "compare " + scenario + " --controllers smc lqr --no-figures --out " + quote(out.string()),
       "lqr"},
      {"inspect_non_finite_pose",
       "inspect " + quote(cdpr::test::example_robot()) + " --pose 2 0 nan 0 0 0", ""},
      {"inspect_short_pose", "inspect " + quote(cdpr::test::example_robot()) + " --pose 2 0 5", ""},
  };
  for (const ArgCase& c : cases) {
    const Output o = run(c.args);
    expect_clean_refusal(o, out, c.must_mention, c.name);
  }
}

TEST(RobustnessPreflight, ThinMarginWarnsOnceAndRuns) {
  // The paper's printed CoM offset [0 5 0] m: feasible, but only ~160 N of static capacity margin.
  const fs::path dir = case_dir("thin_margin");
  write(dir / "robot.yaml", replaced(robot_text(), "com: [0.0, 0.5, 0.0]", "com: [0.0, 5.0, 0.0]"));
  write(dir / "scenario.yaml", scenario_with_local_robot());
  const fs::path out = dir / "out";
  const Output o = run("simulate " + quote((dir / "scenario.yaml").string()) +
                       " --controller smc --quiet --out " + quote(out.string()));
  EXPECT_TRUE(o.status == 0 || o.status == 3) << o.err;
  ASSERT_GE(count_lines(o.err), 1);
  const std::string first = o.err.substr(0, o.err.find('\n'));
  EXPECT_EQ(first.rfind("cdpr: warning: ", 0), 0u) << first;
  EXPECT_NE(first.find("thin static tension margin"), std::string::npos) << first;
  EXPECT_NE(first.find("268 N"), std::string::npos) << "min-norm headroom of the issue: " << first;
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
}

TEST(RobustnessPreflight, ForceRunsARefusedTaskWithAWarning) {
  const fs::path dir = case_dir("force");
  write(dir / "robot.yaml", robot_text());
  write(dir / "high.yaml",
        replaced(scenario_with_local_robot(), "goal:  [2.0,  0.0, 4.5", "goal:  [2.0,  0.0, 16.0"));
  const fs::path out = dir / "out";
  const Output o = run("simulate " + quote((dir / "high.yaml").string()) +
                       " --controller smc --quiet --force --out " + quote(out.string()));
  EXPECT_NE(o.status, 2) << o.err;
  EXPECT_LT(o.status, 128) << o.err;
  EXPECT_EQ(o.err.rfind("cdpr: warning: ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find("running anyway (--force)"), std::string::npos) << o.err;
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
}

// Splits one CSV line.
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

struct TimeseriesCheck {
  std::size_t rows = 0;
  double last_time = -1.0;
};

// Numerical safety end to end: every sample finite, every tension within [100, 14000] N.
TimeseriesCheck check_timeseries(const fs::path& csv_path) {
  TimeseriesCheck out;
  std::ifstream csv(csv_path);
  std::string line;
  EXPECT_TRUE(std::getline(csv, line)) << csv_path;
  const std::vector<std::string> header = split(line);
  std::vector<std::size_t> tension_columns;
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i].rfind("tension_", 0) == 0 && header[i] != "tension_case")
      tension_columns.push_back(i);
  EXPECT_EQ(tension_columns.size(), 8u);
  int bad = 0;
  while (std::getline(csv, line) && bad < 5) {
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) {
      ADD_FAILURE() << "row " << out.rows << " has " << cells.size() << " cells";
      ++bad;
      continue;
    }
    for (std::size_t j = 0; j <= 14; ++j)  // t, pose, reference, errors
      if (!std::isfinite(std::stod(cells[j]))) {
        ADD_FAILURE() << "row " << out.rows << " " << header[j] << " = " << cells[j];
        ++bad;
      }
    for (std::size_t c : tension_columns) {
      const double tau = std::stod(cells[c]);
      if (!(std::isfinite(tau) && tau >= 100.0 - 1e-9 && tau <= 14000.0 + 1e-9)) {
        ADD_FAILURE() << "row " << out.rows << " " << header[c] << " = " << cells[c];
        ++bad;
      }
    }
    out.last_time = std::stod(cells[0]);
    ++out.rows;
  }
  return out;
}

std::string pid_gains_times_1000(std::string scenario) {
  return replaced(std::move(scenario), "pid_plus: {kp: 71400.0, ki: 71400.0, kd: 71400.0}",
                  "pid_plus: {kp: 71400000.0, ki: 71400000.0, kd: 71400000.0}");
}

TEST(RobustnessDivergence, PidGainsTimesThousandSaturateButStayInsideTheLimits) {
  // PID+ with gains ×1000 on the paper task: the tensions chatter between the limits (bang-bang),
  // which keeps the platform within centimetres of the path, so the run completes.
  const fs::path dir = case_dir("pid_x1000");
  write(dir / "robot.yaml", robot_text());
  write(dir / "scenario.yaml", pid_gains_times_1000(scenario_with_local_robot()));
  const fs::path out = dir / "out";
  const Output o = run("simulate " + quote((dir / "scenario.yaml").string()) +
                       " --controller pid_plus --quiet --out " + quote(out.string()));
  ASSERT_EQ(o.status, 0) << o.err;
  const auto metrics = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_TRUE(metrics["complete"].get<bool>());
  EXPECT_NEAR(metrics["max_tension"].get<double>(), 14000.0, 1e-6);  // saturated
  EXPECT_NEAR(metrics["min_tension"].get<double>(), 100.0, 1e-6);
  EXPECT_LT(metrics["max_translation_error"].get<double>(), 0.1);  // within centimetres
  const TimeseriesCheck ts = check_timeseries(out / "timeseries.csv");
  EXPECT_EQ(ts.rows, metrics["samples"].get<std::size_t>());
  // The saturation is counted and said, not reported as fine.
  const auto saturated = metrics["saturated_steps"].get<std::size_t>();
  EXPECT_GE(saturated, ts.rows / 10);
  EXPECT_NE(o.err.find("cdpr: warning: "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("pid_plus: saturated in " + std::to_string(saturated) + " of "),
            std::string::npos)
      << o.err;
}

TEST(RobustnessDivergence, DivergingRunStopsEarlyMarkedIncompleteWithSafeTensions) {
  // PID+ ×1000 forced onto a task the robot cannot hold (the goal above the top drawing points):
  // the platform sags away from the reference until the divergence guard stops the run.
  const fs::path dir = case_dir("diverging");
  write(dir / "robot.yaml", robot_text());
  write(dir / "scenario.yaml", replaced(pid_gains_times_1000(scenario_with_local_robot()),
                                        "goal:  [2.0,  0.0, 4.5", "goal:  [2.0,  0.0, 16.0"));
  const fs::path out = dir / "out";
  const Output o = run("simulate " + quote((dir / "scenario.yaml").string()) +
                       " --controller pid_plus --quiet --force --out " + quote(out.string()));
  ASSERT_EQ(o.status, 3) << o.err;
  // The --force, saturation and on-tau_max warnings, the stop (no "tracking lost": it diverged).
  EXPECT_LE(count_lines(o.err), 4) << o.err;
  EXPECT_EQ(o.err.find("tracking lost"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("stopped at t = "), std::string::npos) << o.err;

  const auto metrics = nlohmann::json::parse(slurp(out / "metrics.json"));
  EXPECT_FALSE(metrics["complete"].get<bool>());
  EXPECT_EQ(metrics["status"].get<std::string>(), "diverged");
  const double stop_time = metrics["stop_time"].get<double>();
  char when[64];
  std::snprintf(when, sizeof when, "stopped at t = %g s", stop_time);
  EXPECT_NE(o.err.find(when), std::string::npos) << o.err;
  for (auto it = metrics.begin(); it != metrics.end(); ++it)
    if (it->is_number()) {
      EXPECT_TRUE(std::isfinite(it->get<double>())) << it.key();
    }
  const TimeseriesCheck ts = check_timeseries(out / "timeseries.csv");
  EXPECT_EQ(ts.rows, metrics["samples"].get<std::size_t>());
  EXPECT_NEAR(ts.last_time, stop_time, 1e-9);
}

}  // namespace
