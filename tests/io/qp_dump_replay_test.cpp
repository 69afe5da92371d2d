// The QP dump is made on a replay of the run (io::run_scenario_with_qp_dump), so that its work is
// not timed as control. What that must keep: the run it returns is a run without the dump, bit
// for bit; the dump holds exactly the lines a dump made inside that run would hold; and the solve
// times it reports are those of the timed run, not of the replay.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cdpr/core/error.hpp"
#include "cdpr/io/qp_dump.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "support/paths.hpp"
#include "support/short_loops.hpp"

namespace {
namespace fs = std::filesystem;

constexpr double kFrom = 0.05, kTo = 0.08;  // s

//! The old way, inside the run: the line of every tick in the window, formatted at the tick.
class InlineDump final : public cdpr::sim::TickObserver {
 public:
  void on_tick(const cdpr::sim::Tick& tick) override {
    if (tick.time < kFrom - 1e-12 || tick.time > kTo + 1e-12) return;
    std::string line;
    cdpr::io::append_qp_dump_line(line, tick.time, *tick.controller->last_qp_problem(),
                                  *tick.controller->last_qp_result());
    lines.push_back(line);
  }
  std::vector<std::string> lines;
};

//! The solve time of each tick of a run, and the size of a file at the run's last tick.
class SolveTimes final : public cdpr::sim::TickObserver {
 public:
  explicit SolveTimes(fs::path watched = {}) : watched_(std::move(watched)) {}
  void on_tick(const cdpr::sim::Tick& tick) override {
    times.push_back(tick.controller->last_qp_result()->solve_time_us);
    if (tick.index == tick.last_index && !watched_.empty())
      watched_size_at_end = static_cast<long long>(fs::file_size(watched_));
  }
  std::vector<double> times;
  long long watched_size_at_end = -1;

 private:
  fs::path watched_;
};

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line + "\n");
  return lines;
}

//! A dump line without its solve time (the one field that is a wall time).
nlohmann::json without_solve_time(const std::string& line) {
  nlohmann::json j = nlohmann::json::parse(line);
  j.erase("solve_time_us");
  return j;
}

TEST(QpDumpReplay, TimedRunIsARunWithoutDumpAndDumpIsTheInlineOne) {
  cdpr::io::Scenario scenario = cdpr::io::load_scenario(cdpr::test::example_scenario());
  scenario.simulation.duration = cdpr::test::loop_seconds(0.3, 0.1);
  const fs::path dir =
      fs::temp_directory_path() / ("cdpr_dump_replay_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path dump = dir / "qp.jsonl";

  const cdpr::io::RunOutput plain = cdpr::io::run_scenario(scenario, "mpc");
  InlineDump inline_dump;
  cdpr::io::RunOptions inline_options;
  inline_options.observers.push_back(&inline_dump);
  (void)cdpr::io::run_scenario(scenario, "mpc", inline_options);

  // The writer's temporary file (PATH.tmp-PID, qp_dump.hpp): still empty when the timed run
  // ends, although the window lies in it — no dump work happened during the timed run.
  SolveTimes timed_solves(dump.string() + ".tmp-" + std::to_string(::getpid()));
  cdpr::io::RunOptions options;
  options.observers.push_back(&timed_solves);
  const cdpr::io::RunOutput dumped =
      cdpr::io::run_scenario_with_qp_dump(scenario, "mpc", {dump.string(), kFrom, kTo}, options);

  // The returned run is the plain run: same samples, same tensions, bit for bit.
  ASSERT_EQ(dumped.result.record.size(), plain.result.record.size());
  for (std::size_t k = 0; k < plain.result.record.size(); ++k)
    ASSERT_TRUE(dumped.result.record.tensions[k] == plain.result.record.tensions[k]) << "k = " << k;
  // The caller's observers saw the timed run once, not the replay.
  ASSERT_EQ(timed_solves.times.size(), plain.result.record.size());
  EXPECT_EQ(timed_solves.watched_size_at_end, 0);

  const std::vector<std::string> lines = read_lines(dump);
  ASSERT_EQ(lines.size(), inline_dump.lines.size());
  ASSERT_EQ(lines.size(), 31u);  // 1 ms steps from 0.05 s to 0.08 s
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(without_solve_time(lines[i]), without_solve_time(inline_dump.lines[i])) << i;
    // The solve time is the timed run's at that step (the replay's would be another wall time).
    const nlohmann::json j = nlohmann::json::parse(lines[i]);
    const auto k = static_cast<std::size_t>(std::llround(j["t"].get<double>() / 1e-3));
    EXPECT_EQ(j["solve_time_us"].get<double>(), timed_solves.times[k]) << "t = " << j["t"];
  }
  fs::remove_all(dir);
}

TEST(QpDumpReplay, BadPathFailsBeforeTheRun) {
  cdpr::io::Scenario scenario = cdpr::io::load_scenario(cdpr::test::example_scenario());
  SolveTimes ticks;
  cdpr::io::RunOptions options;
  options.observers.push_back(&ticks);
  EXPECT_THROW((void)cdpr::io::run_scenario_with_qp_dump(
                   scenario, "mpc", {"/nonexistent-folder/qp.jsonl", 0.0, 1.0}, options),
               cdpr::Error);
  EXPECT_TRUE(ticks.times.empty());
}

}  // namespace
