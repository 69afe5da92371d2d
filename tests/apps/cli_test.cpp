// End-to-end tests of the cdpr command line: what a user (and the contract checker) sees.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/paths.hpp"

namespace {
namespace fs = std::filesystem;

struct Output {
  int status = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

//! Runs the CLI with arguments (already shell-quoted), capturing stdout and stderr.
Output run(const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / ("cdpr_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = std::string("'") + CDPR_CLI_PATH + "' " + args + " >'" +
                          (dir / "out").string() + "' 2>'" + (dir / "err").string() + "'";
  const int raw = std::system(cmd.c_str());
  Output o;
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  o.out = slurp(dir / "out");
  o.err = slurp(dir / "err");
  return o;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cdpr_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

//! A CSV of numbers with a header (non-numeric cells, like tension_case, read as NaN).
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "no column " << name;
    return static_cast<std::size_t>(it - header.begin());
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  return cells;
}

Table read_table(const fs::path& path) {
  std::ifstream in(path);
  Table table;
  std::string line;
  std::getline(in, line);
  table.header = split(line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (const std::string& cell : split(line)) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      row.push_back(end != cell.c_str() && *end == '\0' ? v : std::nan(""));
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

TEST(CliSimulate, StepsOnTheBoundsAndTheRateCapAreCountedAndWarned) {
  // The shipped strong gust: the MPC sits on 14 kN and on its 800 kN/s cap, with no fallback
  // and no clipping ("0 saturated" was all metrics.json said). Counted again here from the
  // time series' commands (shortest round-trip numbers: the same doubles).
  const fs::path out = temp_dir("limits");
  const Output o = run("simulate '" + cdpr::test::source_dir() +
                       "/scenarios/paper_disturbance_strong.yaml' --controller mpc --out '" +
                       out.string() + "' --no-replay --quiet");
  ASSERT_EQ(o.status, 0) << o.err;
  const auto m = nlohmann::json::parse(slurp(out / "metrics.json"));
  const Table t = read_table(out / "timeseries.csv");
  const double tau_min = 100.0, tau_max = 14000.0, cap = 8.0e5 * 1e-3;
  std::size_t bound = 0, on_max = 0, rate = 0;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    bool low = false, high = false, capped = false;
    for (int i = 1; i <= 8; ++i) {
      const double tau = t.rows[k][t.column("tension_" + std::to_string(i))];
      low = low || tau <= tau_min + 1e-9 * tau_max;
      high = high || tau >= tau_max - 1e-9 * tau_max;
      if (k > 0) {
        const double before = t.rows[k - 1][t.column("tension_" + std::to_string(i))];
        capped = capped || std::abs(tau - before) >= cap * (1.0 - 1e-9);
      }
    }
    bound += low || high;
    on_max += high;
    rate += capped;
  }
  EXPECT_EQ(m["bound_steps"].get<std::size_t>(), bound);
  EXPECT_EQ(m["tension_max_steps"].get<std::size_t>(), on_max);
  EXPECT_EQ(m["rate_limited_steps"].get<std::size_t>(), rate);
  EXPECT_GT(on_max, t.rows.size() / 100);  // 9 % of the run on τmax
  EXPECT_GT(rate, 0u);
  EXPECT_EQ(m["saturated_steps"].get<std::size_t>(), 0u);
  EXPECT_NE(o.err.find("cdpr: warning: "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("sat on tau_max in " + std::to_string(on_max) + " of "), std::string::npos)
      << o.err;
}

TEST(CliInspect, PrintsTheContractJsonAndStaticTensionsHold) {
  const Output o = run("inspect '" + cdpr::test::example_robot() + "' --pose 2 -1 4 0 0 0");
  ASSERT_EQ(o.status, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  ASSERT_EQ(j["lengths"].size(), 8u);
  ASSERT_EQ(j["wrench_matrix"].size(), 6u);
  ASSERT_EQ(j["wrench_matrix"][0].size(), 8u);
  ASSERT_EQ(j["mass_matrix"].size(), 6u);
  ASSERT_EQ(j["gravity_wrench"].size(), 6u);
  ASSERT_EQ(j["static_tensions"].size(), 8u);
  ASSERT_TRUE(j["feasible"].is_boolean());
  EXPECT_TRUE(j["feasible"].get<bool>());
  // Independent truths: l_1 = |A_1 − (p + b_1)| for the identity orientation; W τ = −g.
  const Eigen::Vector3d a1(0.0, -7.0, 13.0), p(2.0, -1.0, 4.0), b1(-0.5, -1.0, -0.5);
  EXPECT_NEAR(j["lengths"][0].get<double>(), (a1 - p - b1).norm(), 1e-12);
  EXPECT_NEAR(j["gravity_wrench"][2].get<double>(), -1000.0 * 9.81, 1e-9);
  for (int r = 0; r < 6; ++r) {
    double sum = 0.0;
    for (int c = 0; c < 8; ++c)
      sum += j["wrench_matrix"][r][c].get<double>() * j["static_tensions"][c].get<double>();
    EXPECT_NEAR(sum + j["gravity_wrench"][r].get<double>(), 0.0, 1e-6) << "row " << r;
  }
  for (const auto& t : j["static_tensions"]) {
    EXPECT_GE(t.get<double>(), 100.0 - 1e-9);
    EXPECT_LE(t.get<double>(), 14000.0 + 1e-9);
  }
}

TEST(CliInspect, WithAPlantPrintsTheCableDrumModesAndTheAsBuiltRule) {
  // scenarios/as_built_mpc/paper_as_built.yaml: EA 2e6 N on drums of J/r² = 4 kg. Against a
  // 1000 kg platform each cable–drum mode is near √(EA/l_i / 4 kg)/2π (l_i from `lengths`).
  const std::string scenario =
      (fs::path(cdpr::test::source_dir()) / "scenarios" / "as_built_mpc" / "paper_as_built.yaml")
          .string();
  const Output o = run("inspect '" + cdpr::test::example_robot() +
                       "' --pose 2 -1 4 0 0 0 --plant '" + scenario + "'");
  ASSERT_EQ(o.status, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  ASSERT_EQ(j["cable_drum_modes_hz"].size(), 8u);
  ASSERT_EQ(j["modes_hz"].size(), 14u);
  double shortest = 1e300;
  for (const auto& l : j["lengths"]) shortest = std::min(shortest, l.get<double>());
  const double fastest_alone = std::sqrt(2e6 / shortest / 4.0) / (2.0 * M_PI);
  EXPECT_NEAR(j["cable_drum_modes_hz"][7].get<double>(), fastest_alone, 0.35 * fastest_alone);
  const auto& rule = j["mpc_as_built"];
  EXPECT_NEAR(rule["bandwidth_hz"].get<double>(), j["cable_drum_modes_hz"][0].get<double>() / 6.0,
              1e-9);
  EXPECT_EQ(rule["delay_steps"].get<int>(), 1);
  EXPECT_TRUE(rule["drive"].get<bool>());
  // Without --plant: none of these keys (the contract's output as before).
  const Output plain = run("inspect '" + cdpr::test::example_robot() + "' --pose 2 -1 4 0 0 0");
  EXPECT_FALSE(nlohmann::json::parse(plain.out).contains("cable_drum_modes_hz"));
}

TEST(CliInspect, BadRobotGivesOneLineNamingTheFieldAndExit2) {
  const fs::path d = temp_dir("bad_robot");
  std::string text = slurp(cdpr::test::example_robot());
  text.replace(text.find("mass: 1000.0"), 12, "mass: -1.0");
  std::ofstream(d / "bad.yaml") << text;
  const Output o = run("inspect '" + (d / "bad.yaml").string() + "' --pose 2 0 5 0 0 0");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("platform.mass"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("bad.yaml"), std::string::npos) << o.err;
  EXPECT_TRUE(o.out.empty());
}

TEST(CliInspect, MissingFileAndNonFinitePose) {
  Output o = run("inspect /nonexistent/robot.yaml --pose 0 0 0 0 0 0");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  o = run("inspect '" + cdpr::test::example_robot() + "' --pose 2 0 nan 0 0 0");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("--pose z"), std::string::npos) << o.err;
}

TEST(CliInspect, APoseWhereACableHasZeroLengthIsBadInputNamingPose) {
  // Attachment 1 at (−0.5, −1, −0.5) in the platform frame, anchor 1 at (0, −7, 13): the
  // reference point at (0.5, −6, 13.5) puts them on each other.
  const Output o = run("inspect '" + cdpr::test::example_robot() + "' --pose 0.5 -6 13.5 0 0 0");
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("--pose"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("cable 1 of 8 has zero length"), std::string::npos) << o.err;
  EXPECT_TRUE(o.out.empty());
}

TEST(CliSimulate, WritesTimeseriesAndMetricsWithTheContractColumns) {
  const fs::path d = temp_dir("sim_smc");
  const Output o = run("simulate '" + cdpr::test::example_scenario() +
                       "' --controller smc --out '" + d.string() + "' --quiet");
  ASSERT_EQ(o.status, 0) << o.err;
  std::ifstream csv(d / "timeseries.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(
      header.rfind("t,x,y,z,roll,pitch,yaw,x_ref,y_ref,z_ref,roll_ref,pitch_ref,yaw_ref,e_trans,"
                   "e_rot,tension_1,tension_2,tension_3,tension_4,tension_5,tension_6,tension_7,"
                   "tension_8",
                   0),
      0u)
      << header;
  const auto m = nlohmann::json::parse(slurp(d / "metrics.json"));
  for (const char* key : {"max_translation_error", "rms_translation_error", "max_rotation_error",
                          "rms_rotation_error", "max_tension", "min_tension", "max_tension_rate",
                          "max_rms_tension_rate", "energy"})
    EXPECT_TRUE(m.contains(key) && m[key].is_number()) << key;
  EXPECT_TRUE(m["control_time_us"].contains("median"));
  EXPECT_TRUE(m["complete"].get<bool>());
  EXPECT_LE(m["max_tension"].get<double>(), 14000.0 + 1e-6);
  EXPECT_GE(m["min_tension"].get<double>(), 100.0 - 1e-6);

  // The values, not only the names: every row recomputed from its own columns, and the metrics
  // recomputed from the rows (shortest round-trip numbers, so equal to the last bit or nearly).
  const Table table = read_table(d / "timeseries.csv");
  ASSERT_EQ(table.rows.size(), m["samples"].get<std::size_t>());
  const auto col = [&](const std::string& name) { return table.column(name); };
  const std::size_t t = col("t"), e = col("e_trans"), tau1 = col("tension_1");
  double max_e = 0.0, sum_e2 = 0.0, max_tau = 0.0, min_tau = 1e300;
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    const std::vector<double>& row = table.rows[k];
    EXPECT_NEAR(row[t], 1e-3 * static_cast<double>(k), 1e-9) << "row " << k;
    double d2 = 0.0;
    for (const char* axis : {"x", "y", "z"}) {
      const double diff = row[col(std::string(axis) + "_ref")] - row[col(axis)];
      d2 += diff * diff;
    }
    EXPECT_NEAR(row[e], std::sqrt(d2), 1e-12) << "row " << k;  // e_trans = |p_ref − p|
    max_e = std::max(max_e, row[e]);
    sum_e2 += row[e] * row[e];
    for (std::size_t i = 0; i < 8; ++i) {
      max_tau = std::max(max_tau, row[tau1 + i]);
      min_tau = std::min(min_tau, row[tau1 + i]);
    }
  }
  EXPECT_NEAR(table.rows.back()[t], m["stop_time"].get<double>(), 1e-12);
  EXPECT_EQ(m["max_translation_error"].get<double>(), max_e);
  EXPECT_NEAR(m["rms_translation_error"].get<double>(),
              std::sqrt(sum_e2 / static_cast<double>(table.rows.size())), 1e-15);
  EXPECT_EQ(m["max_tension"].get<double>(), max_tau);
  EXPECT_EQ(m["min_tension"].get<double>(), min_tau);
  // The paper's SMC on the paper's gust: millimetres, and the platform moved along the path.
  EXPECT_GT(max_e, 1e-5);
  EXPECT_LT(max_e, 5e-3);
  EXPECT_NEAR(table.rows.back()[col("y")], 0.0, 1e-3);
  EXPECT_NEAR(table.rows.back()[col("z")], 4.5, 1e-3);
  EXPECT_EQ(m["saturated_steps"].get<std::size_t>(), 0u);
  // No temporary files left behind.
  for (const auto& entry : fs::directory_iterator(d))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST(CliSimulate, UnknownControllerIsABadInput) {
  const fs::path d = temp_dir("sim_bad");
  const Output o = run("simulate '" + cdpr::test::example_scenario() +
                       "' --controller lqr --out '" + d.string() + "'");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("lqr"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "metrics.json"));
}

TEST(CliVersion, PrintsTheProjectVersion) {
  const Output o = run("--version");
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.out, std::string("cdpr ") + CDPR_VERSION_EXPECTED + "\n");
}

// A short real scenario: the paper's robot and gains, a 0.2 m move, a gust, all three controllers.
std::string short_scenario(const std::string& extra_disturbance = "") {
  return "robot: " + cdpr::test::example_robot() +
         "\ncontrol_period: 0.001\n"
         "trajectory:\n  start: [2.0, -1.0, 4.0, 0, 0, 0]\n  goal: [2.0, -0.8, 4.0, 0, 0, 0]\n"
         "  max_velocity: 0.3\n  max_acceleration: 0.3\n  max_jerk: 1.0\n  hold: 0.6\n"
         "disturbances:\n  - {start: 1.2, duration: 0.1, wrench: [55, 55, 550, 0, 0, 0]}\n" +
         extra_disturbance +
         "controllers:\n  pid_plus: {kp: 71400, ki: 71400, kd: 71400}\n"
         "  smc: {ce: 2.0e-3, cd: 36, q: 40, k: 0.2, boundary_translation: 6.0e-4, "
         "boundary_rotation: 0.5}\n"
         "  mpc: {horizon: 20, weight_pose: 6.0e9, weight_velocity: 1.0e-2, weight_tension: "
         "2.0e-5, "
         "max_tension_rate: 8.0e5}\n";
}

TEST(CliCompareEndToEnd, ThePythonStudyReadsTheRealOutputs) {
  const fs::path d = temp_dir("compare_e2e");
  std::ofstream(d / "short.yaml") << short_scenario();
  const fs::path out = d / "out";
  const Output o =
      run("compare '" + (d / "short.yaml").string() + "' --quiet --out '" + out.string() + "'");
  ASSERT_EQ(o.status, 0) << o.err;
  for (const char* file : {"report.md", "metrics.csv", "scenario.json", "fig3_errors.png",
                           "fig4_metrics.png", "fig5_tensions.png", "fig5_tensions.svg"})
    EXPECT_TRUE(fs::is_regular_file(out / file)) << file;
  const std::string report = slurp(out / "report.md");
  // Each run's numbers from the C++ side appear in the report exactly as metrics.json has them.
  for (const char* name : {"pid_plus", "smc", "mpc"}) {
    const auto m = nlohmann::json::parse(slurp(out / name / "metrics.json"));
    const Table rows = read_table(out / "metrics.csv");
    bool found = false;
    for (const std::vector<double>& row : rows.rows)
      if (row[rows.column("max_translation_error")] == m["max_translation_error"].get<double>())
        found = true;
    EXPECT_TRUE(found) << name;
    EXPECT_NE(report.find(std::to_string(m["samples"].get<std::size_t>()) + " steps"),
              std::string::npos)
        << name;
  }
  // The paper's robot and gains: the claims are graded, each with a verdict.
  EXPECT_NE(report.find("## The paper's claims"), std::string::npos);
  EXPECT_EQ(report.find("not graded"), std::string::npos);
  EXPECT_NE(report.find("Summary: "), std::string::npos);
  EXPECT_NE(report.find("claims hold"), std::string::npos);
  EXPECT_EQ(report.find("stopped before"), std::string::npos);
  EXPECT_EQ(report.find("did not complete"), std::string::npos);
}

TEST(CliSimulate, ADisturbanceAfterTheRunsEndIsRefusedNamingIt) {
  const fs::path d = temp_dir("late_gust");
  // The run ends at 0.2/0.3 + 1.3 + 0.6 s ≈ 2.57 s; a gust at 5 s would never act.
  std::ofstream(d / "late.yaml") << short_scenario(
      "  - {start: 5.0, duration: 0.1, wrench: [0, 0, 100, 0, 0, 0]}\n");
  const Output o = run("simulate '" + (d / "late.yaml").string() +
                       "' --controller smc --quiet --out '" + (d / "out").string() + "'");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("disturbances[1].start"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("run's end"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(d / "out" / "metrics.json"));
}

// `cdpr workspace`: the contract's columns and keys, one row per grid pose, and `feasible` the
// same answer as `cdpr inspect` at the same pose (the pose strings of the CSV passed back as-is).
std::vector<std::vector<std::string>> csv_rows(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(CliWorkspace, ContractFilesAndFeasibleAgreesWithInspect) {
  const fs::path d = temp_dir("workspace");
  const Output o = run("workspace '" + cdpr::test::example_robot() +
                       "' --box -4 8 -8 8 -1 15 --step 2 --orientation 0 0 0.1 --no-figures --out '" +
                       d.string() + "'");
  ASSERT_EQ(o.status, 0) << o.err;
  const auto rows = csv_rows(d / "workspace.csv");
  ASSERT_FALSE(rows.empty());
  const std::vector<std::string> header = {"x", "y", "z", "roll", "pitch", "yaw", "feasible",
                                           "capacity_margin", "min_static_tension",
                                           "max_static_tension"};
  EXPECT_EQ(rows[0], header);
  const std::size_t poses = 7 * 9 * 9;
  ASSERT_EQ(rows.size(), poses + 1);
  const auto summary = nlohmann::json::parse(slurp(d / "summary.json"));
  EXPECT_EQ(summary["poses"].get<std::size_t>(), poses);
  std::size_t feasible = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), header.size());
    EXPECT_EQ(rows[i][5], "0.1");
    const bool f = rows[i][6] == "1";
    feasible += f;
    EXPECT_EQ(f, std::stod(rows[i][7]) >= 0.0) << "margin ≥ 0 exactly where feasible, row " << i;
  }
  EXPECT_EQ(summary["feasible"].get<std::size_t>(), feasible);
  EXPECT_GT(feasible, 0u);
  EXPECT_LT(feasible, poses);
  EXPECT_DOUBLE_EQ(summary["feasible_fraction"].get<double>(),
                   static_cast<double>(feasible) / static_cast<double>(poses));
  EXPECT_DOUBLE_EQ(summary["volume"].get<double>(), static_cast<double>(feasible) * 8.0);
  EXPECT_TRUE(fs::exists(d / "report.md"));

  // Every 5th feasible and every 40th infeasible pose through `cdpr inspect`.
  int checked_feasible = 0, checked_infeasible = 0, seen_feasible = 0, seen_infeasible = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& r = rows[i];
    if (r[6] == "1" ? seen_feasible++ % 5 != 0 : seen_infeasible++ % 40 != 0) continue;
    const Output in = run("inspect '" + cdpr::test::example_robot() + "' --pose " + r[0] + " " +
                          r[1] + " " + r[2] + " " + r[3] + " " + r[4] + " " + r[5]);
    if (in.status == 2) continue;  // a cable of zero length there: not a pose inspect can show
    ASSERT_EQ(in.status, 0) << in.err;
    const auto j = nlohmann::json::parse(in.out);
    const bool f = r[6] == "1";
    EXPECT_EQ(j["feasible"].get<bool>(), f) << "pose row " << i << " margin " << r[7];
    ++(f ? checked_feasible : checked_infeasible);
    if (f) {
      double lo = 1e300, hi = -1e300;
      for (const auto& t : j["static_tensions"]) lo = std::min(lo, t.get<double>()), hi = std::max(hi, t.get<double>());
      EXPECT_NEAR(std::stod(r[8]), lo, 1e-6 * hi);
      EXPECT_NEAR(std::stod(r[9]), hi, 1e-6 * hi);
    }
  }
  EXPECT_GT(checked_feasible, 0);
  EXPECT_GT(checked_infeasible, 0);
}

TEST(CliWorkspace, SameResultsWhateverTheThreadCount) {
  const fs::path one = temp_dir("workspace_t1"), two = temp_dir("workspace_t2");
  const std::string common = "workspace '" + cdpr::test::example_robot() +
                             "' --box 0 4 -6 6 1 12 --step 0.5 --no-figures --quiet --out '";
  ASSERT_EQ(run(common + one.string() + "' --threads 1").status, 0);
  ASSERT_EQ(run(common + two.string() + "' --threads 2").status, 0);
  EXPECT_EQ(slurp(one / "workspace.csv"), slurp(two / "workspace.csv"));
  EXPECT_EQ(slurp(one / "summary.json"), slurp(two / "summary.json"));
}

TEST(CliWorkspace, AGustLowersTheMarginAndTheFeasibleCount) {
  const fs::path calm = temp_dir("workspace_calm"), gust = temp_dir("workspace_gust");
  const std::string common = "workspace '" + cdpr::test::example_robot() +
                             "' --box 0 4 -6 6 1 12 --step 1 --no-figures --quiet --out '";
  ASSERT_EQ(run(common + calm.string() + "'").status, 0);
  const Output o = run(common + gust.string() +
                       "' --external-wrench-max 5000 5000 20000 0 0 0 --moment-length 0.5");
  ASSERT_EQ(o.status, 0) << o.err;
  const auto a = csv_rows(calm / "workspace.csv"), b = csv_rows(gust / "workspace.csv");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 1; i < a.size(); ++i)
    EXPECT_LT(std::stod(b[i][7]), std::stod(a[i][7])) << "row " << i;
  const auto sa = nlohmann::json::parse(slurp(calm / "summary.json"));
  const auto sb = nlohmann::json::parse(slurp(gust / "summary.json"));
  EXPECT_LT(sb["feasible"].get<int>(), sa["feasible"].get<int>());
  EXPECT_DOUBLE_EQ(sb["moment_length"].get<double>(), 0.5);
}

TEST(CliWorkspace, OrientationGridAtOnePosition) {
  const fs::path d = temp_dir("workspace_orientation");
  const Output o = run("workspace '" + cdpr::test::example_robot() +
                       "' --box 2 2 0 0 6.5 6.5 --step 0.1 --orientation-box -1 1 -1 1 0 0 "
                       "--angle-step 0.25 --out '" + d.string() + "'");
  ASSERT_EQ(o.status, 0) << o.err;
  const auto rows = csv_rows(d / "workspace.csv");
  ASSERT_EQ(rows.size(), 9u * 9u + 1u);
  // Level is feasible at the centre, a 1 rad tilt is not.
  int level_feasible = -1, tilted_feasible = -1;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (std::stod(rows[i][3]) == 0.0 && std::stod(rows[i][4]) == 0.0) level_feasible = rows[i][6] == "1";
    if (std::stod(rows[i][3]) == -1.0 && std::stod(rows[i][4]) == -1.0) tilted_feasible = rows[i][6] == "1";
  }
  EXPECT_EQ(level_feasible, 1);
  EXPECT_EQ(tilted_feasible, 0);
  EXPECT_TRUE(fs::exists(d / "workspace_slices.png")) << o.err;
}

TEST(CliWorkspace, BadGridsAreBadInputsNamingTheOption) {
  const fs::path d = temp_dir("workspace_bad");
  const std::string robot = "workspace '" + cdpr::test::example_robot() + "' --out '" + d.string() + "' ";
  for (const auto& [args, option] :
       {std::pair{"--box 0 4 -6 6 1 12 --step 0", "--step"},
        std::pair{"--box 4 0 -6 6 1 12 --step 1", "--box XMAX"},
        std::pair{"--box 0 4 -6 6 1 12 --step 1e-5", "--step"},
        std::pair{"--box 0 4 -6 6 1 12 --step 1 --moment-length -1", "--moment-length"},
        std::pair{"--box 0 4 -6 6 1 12 --step 1 --orientation-box 0 1 0 1 0 1", "--angle-step"},
        std::pair{"--box 0 4 -6 6 1 12 --step 1 --external-wrench-min 1 0 0 0 0 0",
                  "--external-wrench-min"}}) {
    const Output o = run(robot + args);
    EXPECT_EQ(o.status, 2) << args << ": " << o.err;
    EXPECT_EQ(count_lines(o.err), 1) << o.err;
    EXPECT_NE(o.err.find(option), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(d / "workspace.csv")) << args;
  }
}

}  // namespace

namespace {

std::string caspr_fixture(const std::string& name) {
  return cdpr::test::source_dir() + "/tests/io/data/caspr/" + name;
}

TEST(CliImportCaspr, WritesARobotFileThatInspects) {
  const fs::path dir = temp_dir("import_caspr");
  const std::string robot = (dir / "cogiro.yaml").string();
  const Output o = run("import caspr '" + caspr_fixture("CoGiRo_bodies.xml") + "' '" +
                       caspr_fixture("CoGiRo_cables.xml") + "' --out '" + robot + "'");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(slurp(robot).find("# Imported by `cdpr import caspr`"), std::string::npos);
  const Output inspect = run("inspect '" + robot + "' --pose 0 0 2 0 0 0");
  ASSERT_EQ(inspect.status, 0) << inspect.err;
  EXPECT_NEAR(nlohmann::json::parse(inspect.out)["gravity_wrench"][2].get<double>(),
              -91.058 * 9.81, 1e-9);
}

TEST(CliImportCaspr, RefusesOtherPulleysAndSeveralLinksInOneLineWithExit2) {
  const fs::path dir = temp_dir("import_caspr_bad");
  const std::string out = (dir / "never.yaml").string();
  // CAROCA's swivel pulleys import (base_rotating_pulley); a pulley kind cdpr does not model is
  // refused by name.
  std::string screw = slurp(caspr_fixture("CAROCA_cables.xml"));
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"<base_rotating_pulley>",
                                                                     "<screw_drive_rotating_pulley>"},
                                 {"</base_rotating_pulley>", "</screw_drive_rotating_pulley>"}})
    for (std::size_t at = screw.find(from); at != std::string::npos; at = screw.find(from, at))
      screw.replace(at, from.size(), to);
  std::ofstream(dir / "screw_cables.xml") << screw;
  for (const std::string& args :
       {"'" + caspr_fixture("CAROCA_bodies.xml") + "' '" + (dir / "screw_cables.xml").string() +
            "' --cable-set with_rotating_pulleys",
        "'" + caspr_fixture("two_links_bodies.xml") + "' '" + caspr_fixture("CoGiRo_cables.xml") + "'",
        "'" + caspr_fixture("CoGiRo_bodies.xml") + "' '" + caspr_fixture("CoGiRo_cables.xml") +
            "' --cable-set nope",
        "'" + caspr_fixture("missing.xml") + "' '" + caspr_fixture("CoGiRo_cables.xml") + "'"}) {
    const Output o = run("import caspr " + args + " --out '" + out + "'");
    EXPECT_EQ(o.status, 2) << args << ": " << o.err;
    EXPECT_EQ(count_lines(o.err), 1) << o.err;
    EXPECT_FALSE(fs::exists(out)) << "nothing half-written";
  }
}

TEST(CliSimulate, WritesTheReplayPageUnlessNoReplay) {
  const fs::path d = temp_dir("sim_replay");
  Output o = run("simulate '" + cdpr::test::example_scenario() + "' --controller pid_plus --out '" +
                 d.string() + "' --quiet");
  ASSERT_EQ(o.status, 0) << o.err;
  const std::string page = slurp(d / "replay.html");
  EXPECT_NE(page.find("id=\"cdpr-state\""), std::string::npos);
  EXPECT_NE(page.find("\"controller\":\"pid_plus\""), std::string::npos);
  const std::string metrics = slurp(d / "metrics.json");
  // --no-replay: no page (an old one is removed), the same results.
  o = run("simulate '" + cdpr::test::example_scenario() + "' --controller pid_plus --out '" +
          d.string() + "' --quiet --no-replay");
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_FALSE(fs::exists(d / "replay.html"));
  const auto before = nlohmann::json::parse(metrics),
             after = nlohmann::json::parse(slurp(d / "metrics.json"));
  EXPECT_EQ(before["max_translation_error"], after["max_translation_error"]);
}

}  // namespace
