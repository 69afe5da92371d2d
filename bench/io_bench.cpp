// The replay page of a 6 s run (strong-gust scenario, 1 kHz, m = 8): choosing the samples it keeps,
// and writing the whole page (data + the embedded three.js template). Page sizes are counters.
#include <benchmark/benchmark.h>

#include "cdpr/io/replay.hpp"
#include "cdpr/io/study.hpp"

namespace {

using namespace cdpr;

struct StrongRun {
  io::Scenario scenario;
  io::RunOutput run;
};

const StrongRun& strong_run(const char* controller) {
  static const io::Scenario scenario =
      io::load_scenario(std::string(CDPR_SOURCE_DIR) + "/scenarios/paper_disturbance_strong.yaml");
  static const StrongRun pid{scenario, io::run_scenario(scenario, "pid_plus")};
  static const StrongRun smc{scenario, io::run_scenario(scenario, "smc")};
  return std::string_view(controller) == "smc" ? smc : pid;
}

void BM_ReplaySampleIndices(benchmark::State& state, const char* controller) {
  const StrongRun& s = strong_run(controller);
  const sim::Record& record = s.run.result.record;
  std::size_t kept = 0;
  for (auto _ : state) {
    kept = io::replay_sample_indices(record, record.tensions, s.scenario.simulation.disturbances)
               .size();
    benchmark::DoNotOptimize(kept);
  }
  state.counters["samples"] = static_cast<double>(record.size());
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK_CAPTURE(BM_ReplaySampleIndices, pid_plus, "pid_plus")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReplaySampleIndices, smc, "smc")->Unit(benchmark::kMillisecond);

void BM_ReplayHtml(benchmark::State& state) {
  const StrongRun& pid = strong_run("pid_plus");
  const StrongRun& smc = strong_run("smc");
  std::vector<io::ReplayRun> runs = {io::replay_run(pid.run)};
  if (state.range(0) == 2) runs.push_back(io::replay_run(smc.run));
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = io::replay_html(pid.scenario, runs).size();
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["page_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_ReplayHtml)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
