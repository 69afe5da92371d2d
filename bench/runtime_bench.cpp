// The real-time runner's parts on this machine: the loop body (ControlCycle::step: decode, the
// MPC's step, the checks, encode) and the wake-up jitter of a 1 kHz loop paced on
// CLOCK_MONOTONIC with absolute deadlines, as `cdpr run`'s safe stop and `cdpr robot-sim` pace
// (counters jitter_median_us, jitter_p99_us, jitter_max_us). SCHED_FIFO is requested first; the
// counter sched_fifo says whether it was granted. docs/deployment.md has the whole chain's numbers.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <vector>

#include "cdpr/io/scenario_file.hpp"
#include "cdpr/runtime/controller_runner.hpp"
#include "cdpr/sim/record.hpp"

namespace {

using namespace cdpr;

void BM_ControlCycleMpc(benchmark::State& state) {
  const io::Scenario scenario =
      io::load_scenario(std::string(CDPR_SOURCE_DIR) + "/scenarios/paper_disturbance.yaml");
  const auto reference = scenario.make_reference();
  auto controller = io::make_controller(scenario, "mpc");
  runtime::ControlCycle cycle(*controller, *reference, scenario.robot, scenario.simulation);
  runtime::Measurement m;
  m.flags = runtime::kHasPose;
  m.cable_count = scenario.robot->num_cables();
  m.pose = reference->sample(0.0).pose;
  cycle.start(m);
  std::array<std::byte, runtime::kMaxPacketSize> wire{};
  runtime::Command command;
  std::uint32_t k = 0;
  for (auto _ : state) {
    m.sequence = k;
    m.time = 1e-3 * (k % 5000);  // along the reference (measured exactly on it)
    m.pose = reference->sample(m.time).pose;
    const std::size_t n = runtime::encode(m, wire);
    runtime::Measurement received;
    runtime::decode(std::span<const std::byte>(wire.data(), n), received);
    benchmark::DoNotOptimize(cycle.step(received, command));
    benchmark::DoNotOptimize(runtime::encode(command, wire));
    ++k;
  }
}
BENCHMARK(BM_ControlCycleMpc)->Unit(benchmark::kMicrosecond);

void BM_WakeUpJitter1kHz(benchmark::State& state) {
  const runtime::RealtimeSetup setup = runtime::request_realtime();
  const long long period = 1000000;  // ns
  std::vector<double> late_us;
  late_us.reserve(static_cast<std::size_t>(state.max_iterations) + 1);
  long long next = 0;
  for (auto _ : state) {
    if (next == 0) next = runtime::monotonic_ns() + period;  // from the loop's first iteration
    runtime::sleep_until_ns(next);
    late_us.push_back(1e-3 * static_cast<double>(runtime::monotonic_ns() - next));
    next += period;
  }
  const sim::TimeStatistics s = sim::time_statistics(late_us);
  state.counters["jitter_median_us"] = s.median;
  state.counters["jitter_p99_us"] = s.p99;
  state.counters["jitter_max_us"] = s.max;
  state.counters["sched_fifo"] = setup.fifo ? 1.0 : 0.0;
}
BENCHMARK(BM_WakeUpJitter1kHz)->Iterations(5000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
