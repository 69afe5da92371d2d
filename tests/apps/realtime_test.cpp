// `cdpr run` against `cdpr robot-sim` over loopback (docs/deployment.md): the paper scenario with
// the MPC completes and tracks like `cdpr simulate`; killing the robot or interrupting the runner
// ends in the documented safe stop. No timing is asserted (CI is a loaded 2-core machine): the
// counters are only required to be reported. Both ends wait generously for each other at start.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/paths.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

//! Starts the CLI with `args`, stdout and stderr into files of `dir` named `tag`.
pid_t spawn_cli(const std::vector<std::string>& args, const fs::path& dir, const std::string& tag) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string out = (dir / (tag + ".out")).string(), err = (dir / (tag + ".err")).string();
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> all{CDPR_CLI_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, CDPR_CLI_PATH, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int wait_exit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

//! Waits (up to 120 s) until `file` contains `text`.
bool wait_for_text(const fs::path& file, const std::string& text) {
  for (int i = 0; i < 1200; ++i) {
    if (slurp(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

//! A loopback port of this test process: four per pid (offset 0..3), so parallel tests differ.
std::string robot_url(int offset) {
  return "udp://127.0.0.1:" + std::to_string(20000 + (::getpid() % 10000) * 4 + offset);
}

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("cdpr_realtime_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(CliRealtime, RunAndRobotSimCompleteThePaperScenarioWithTheMpc) {
  const fs::path dir = temp_dir("complete");
  const std::string scenario = cdpr::test::example_scenario();
  const std::string url = robot_url(0);
#ifdef CDPR_TEST_SHORT_LOOPS
  const std::string controller = "pid_plus";  // a sanitized MPC cannot keep 1 kHz: the chain only
#else
  const std::string controller = "mpc";
#endif
  const pid_t sim_pid = spawn_cli({"simulate", scenario, "--controller", controller, "--out",
                                   (dir / "simulate").string(), "--quiet", "--no-replay"},
                                  dir, "simulate");
  ASSERT_EQ(wait_exit(sim_pid), 0);
  const pid_t robot = spawn_cli(
      {"robot-sim", scenario, "--listen", url, "--out", (dir / "robot").string()}, dir, "robot");
  ASSERT_GT(robot, 0);
  // k = 2000 periods (2 s): this machine can stall a process for ~100 ms under load, which must
  // not end the run here (the kill test below checks the safe stop with k = 10).
  const pid_t runner = spawn_cli(
      {"run", scenario, "--controller", controller, "--robot", url, "--out", (dir / "run").string(),
       "--startup-timeout", "120", "--max-missed-periods", "2000"},
      dir, "run");
  ASSERT_GT(runner, 0);
  const int run_exit = wait_exit(runner);
  const int robot_exit = wait_exit(robot);
  ASSERT_EQ(run_exit, 0) << slurp(dir / "run.err");
  ASSERT_EQ(robot_exit, 0) << slurp(dir / "robot.err");

  const auto rt = nlohmann::json::parse(slurp(dir / "run" / "realtime.json"));
  EXPECT_EQ(rt["stop_reason"], "completed");
  EXPECT_GT(rt["periods"].get<long long>(), 0);
  for (const char* key : {"deadline_misses", "lost_packets", "late_packets"})
    EXPECT_GE(rt[key].get<long long>(), 0) << key;
  for (const char* key : {"compute_us", "jitter_us"})
    for (const char* stat : {"median", "p99", "max"})
      EXPECT_TRUE(rt[key][stat].is_number()) << key << "." << stat;

  const auto ideal = nlohmann::json::parse(slurp(dir / "simulate" / "metrics.json"));
  const auto remote = nlohmann::json::parse(slurp(dir / "robot" / "metrics.json"));
  EXPECT_TRUE(remote["complete"].get<bool>());
  const double e_ideal = ideal["max_translation_error"], e_remote = remote["max_translation_error"];
  std::cout << "[ measured ] max e_trans: simulate " << 1e3 * e_ideal << " mm, run+robot-sim "
            << 1e3 * e_remote << " mm (" << e_remote / e_ideal << "x); periods " << rt["periods"]
            << ", deadline misses " << rt["deadline_misses"] << ", lost " << rt["lost_packets"]
            << ", late " << rt["late_packets"] << ", compute_us " << rt["compute_us"].dump()
            << ", jitter_us " << rt["jitter_us"].dump() << "\n";
  // The target is 2x (docs/deployment.md has the measurement: 1.0-1.4x). A loaded CI machine
  // that stalls the runner holds the robot on its last command for a while (a 100 ms hold on the
  // paper's path costs about a millimetre), so the bound is tolerant: 5x, or 2 mm.
#ifndef CDPR_TEST_SHORT_LOOPS  // a sanitized MPC is too slow for 1 kHz: only completion counts
  EXPECT_LE(e_remote, std::max(5.0 * e_ideal, 2e-3));
#endif
  fs::remove_all(dir);
}

TEST(CliRealtime, KillingTheRobotTriggersTheSafeStop) {
  const fs::path dir = temp_dir("kill");
  const std::string scenario = cdpr::test::example_scenario();
  const std::string url = robot_url(1);
  const pid_t robot = spawn_cli(
      {"robot-sim", scenario, "--listen", url, "--out", (dir / "robot").string()}, dir, "robot");
  const pid_t runner = spawn_cli({"run", scenario, "--controller", "mpc", "--robot", url, "--out",
                                  (dir / "run").string(), "--max-missed-periods", "10"},
                                 dir, "run");
  ASSERT_GT(robot, 0);
  ASSERT_GT(runner, 0);
  ASSERT_TRUE(wait_for_text(dir / "robot.err", "connected; running")) << slurp(dir / "robot.err");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // mid-run: the run lasts 6 s
  ::kill(robot, SIGKILL);
  wait_exit(robot);
  ASSERT_EQ(wait_exit(runner), 4) << slurp(dir / "run.err");
  const std::string err = slurp(dir / "run.err");
  EXPECT_NE(err.find("cdpr: safe stop: no measurement for 10 periods\n"), std::string::npos) << err;
  const auto rt = nlohmann::json::parse(slurp(dir / "run" / "realtime.json"));
  EXPECT_EQ(rt["stop_reason"], "safe stop: no measurement for 10 periods");
  EXPECT_GT(rt["periods"].get<long long>(), 0);
  EXPECT_GT(rt["safe_stop"]["commands"].get<long long>(), 1);  // the hold, then the ramp
  EXPECT_TRUE(rt["safe_stop"]["feasible"].get<bool>());
  fs::remove_all(dir);
}

TEST(CliRealtime, SigintStopsTheRunnerSafely) {
  const fs::path dir = temp_dir("sigint");
  const std::string scenario = cdpr::test::example_scenario();
  const std::string url = robot_url(2);  // robot_url(0..1) belong to the tests above
  const pid_t robot = spawn_cli(
      {"robot-sim", scenario, "--listen", url, "--out", (dir / "robot").string()}, dir, "robot");
  const pid_t runner = spawn_cli({"run", scenario, "--controller", "pid_plus", "--robot", url,
                                  "--out", (dir / "run").string(), "--max-missed-periods", "2000"},
                                 dir, "run");
  ASSERT_GT(robot, 0);
  ASSERT_GT(runner, 0);
  ASSERT_TRUE(wait_for_text(dir / "robot.err", "connected; running")) << slurp(dir / "robot.err");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(runner, SIGINT);
  ASSERT_EQ(wait_exit(runner), 4) << slurp(dir / "run.err");
  // The robot saw the safe stop's commands, then the goodbye: it ends early, results marked.
  EXPECT_EQ(wait_exit(robot), 3) << slurp(dir / "robot.err");
  const auto rt = nlohmann::json::parse(slurp(dir / "run" / "realtime.json"));
  EXPECT_EQ(rt["stop_reason"], "safe stop: signal SIGINT");
  const auto remote = nlohmann::json::parse(slurp(dir / "robot" / "metrics.json"));
  EXPECT_FALSE(remote["complete"].get<bool>());
  fs::remove_all(dir);
}

}  // namespace

namespace {

TEST(CliRealtime, BadAddressesAndASilentRobotAreErrorsNotSafeStops) {
  const fs::path dir = temp_dir("errors");
  const std::string scenario = cdpr::test::example_scenario();
  // A bad address: exit 2 with one line naming the option.
  pid_t p = spawn_cli({"run", scenario, "--controller", "mpc", "--robot", "http://127.0.0.1:1",
                       "--out", (dir / "run").string()},
                      dir, "bad");
  EXPECT_EQ(wait_exit(p), 2);
  EXPECT_NE(slurp(dir / "bad.err").find("--robot: got http://127.0.0.1:1"), std::string::npos);
  // Nobody answers the start requests: exit 1 after the timeout, no realtime.json.
  p = spawn_cli({"run", scenario, "--controller", "mpc", "--robot", robot_url(3), "--out",
                 (dir / "run").string(), "--startup-timeout", "0.3"},
                dir, "silent");
  EXPECT_EQ(wait_exit(p), 1);
  EXPECT_NE(slurp(dir / "silent.err").find("no measurement within 0.3 s"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "run" / "realtime.json"));
  fs::remove_all(dir);
}

}  // namespace
