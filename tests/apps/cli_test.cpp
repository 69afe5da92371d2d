// End-to-end tests of the cdpr command line: what a user (and the contract checker) sees.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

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
  EXPECT_NE(o.status, 0);
  EXPECT_LE(count_lines(o.err), 3) << o.err;
}

TEST(CliSimulate, WritesTimeseriesAndMetricsWithTheContractColumns) {
  const fs::path d = temp_dir("sim_smc");
  const Output o = run("simulate '" + cdpr::test::example_scenario() + "' --controller smc --out '" +
                       d.string() + "' --quiet");
  ASSERT_EQ(o.status, 0) << o.err;
  std::ifstream csv(d / "timeseries.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,x,y,z,roll,pitch,yaw,x_ref,y_ref,z_ref,roll_ref,pitch_ref,yaw_ref,e_trans,"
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
  // No temporary files left behind.
  for (const auto& entry : fs::directory_iterator(d))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST(CliSimulate, UnknownControllerIsABadInput) {
  const fs::path d = temp_dir("sim_bad");
  const Output o = run("simulate '" + cdpr::test::example_scenario() + "' --controller lqr --out '" +
                       d.string() + "'");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(count_lines(o.err), 1) << o.err;
  EXPECT_NE(o.err.find("lqr"), std::string::npos);
  EXPECT_FALSE(fs::exists(d / "metrics.json"));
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
