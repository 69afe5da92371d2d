// Campaign throughput: one run of the tiny test campaign (a short CoGiRo move, PID+ and SMC) per
// iteration — the runs per second a core sustains, beside the pool's and the store's costs:
//   BM_CampaignRun        execute_run alone (parse the variant, simulate, format the row)
//   BM_CampaignVariant    building and parsing the variant scenario only (the campaign's overhead)
//   BM_CampaignStoreAppend  one durable append (write + fdatasync) to runs.csv
#include <benchmark/benchmark.h>

#include <filesystem>

#include "cdpr/campaign/results_store.hpp"
#include "cdpr/campaign/run_row.hpp"
#include "cdpr/io/campaign_file.hpp"
#include "cdpr/io/scenario_file.hpp"

namespace {

const cdpr::io::Campaign& tiny() {
  static const cdpr::io::Campaign c = cdpr::io::load_campaign(
      std::string(CDPR_SOURCE_DIR) + "/tests/campaign/data/tiny_campaign.yaml");
  return c;
}

void BM_CampaignRun(benchmark::State& state) {
  std::size_t run = 0;
  for (auto _ : state) {
    const cdpr::campaign::RunResult r = cdpr::campaign::execute_run(tiny(), run);
    benchmark::DoNotOptimize(r.row.data());
    run = (run + 1) % tiny().run_count();
  }
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CampaignRun)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_CampaignVariant(benchmark::State& state) {
  std::size_t run = 0;
  for (auto _ : state) {
    const cdpr::io::Scenario s =
        cdpr::io::parse_scenario(tiny().variant_scenario_yaml(run), "bench", tiny().scenario_dir());
    benchmark::DoNotOptimize(&s);
    run = (run + 1) % tiny().run_count();
  }
}
BENCHMARK(BM_CampaignVariant)->Unit(benchmark::kMicrosecond);

void BM_CampaignStoreAppend(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "cdpr_campaign_bench_store";
  std::filesystem::remove_all(dir);
  const std::size_t fields = cdpr::campaign::runs_csv_fields(tiny());
  std::string row = "0";
  for (std::size_t i = 1; i < fields; ++i) row += ",0.123456789012345";
  for (auto _ : state) {
    state.PauseTiming();
    cdpr::campaign::ResultsStore store(dir.string(), tiny(), false);
    state.ResumeTiming();
    for (std::size_t run = 0; run < tiny().run_count(); ++run)
      store.append({run, std::to_string(run) + row.substr(1), false, 0.0, 0.0}, "bench");
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(tiny().run_count()));
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_CampaignStoreAppend)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
