// Workspace analysis speed: the capacity margin of one pose (hyperplane shifting, C(m, 5) facets)
// and whole grids over CoGiRo's frame (8 cables), on 1 and 2 threads, with and without the
// min-norm static tensions. items_per_second = poses/s (wall); the CPU time per pose is
// cpu_time / items.
#include <benchmark/benchmark.h>

#include "cdpr/analysis/capacity_margin.hpp"
#include "cdpr/analysis/workspace.hpp"
#include "cdpr/io/robot_file.hpp"

namespace {

using namespace cdpr;

const model::RobotModel& cogiro() {
  static const model::RobotModel robot =
      io::load_robot(std::string(CDPR_SOURCE_DIR) + "/robots/cogiro.yaml");
  return robot;
}

void BM_CapacityMarginOnePose(benchmark::State& state) {
  const model::RobotModel& robot = cogiro();
  analysis::CapacityMarginData data(robot);
  PoseVector x;
  x << 1.0, -0.5, 2.0, 0.05, -0.02, 0.1;
  const model::PlatformPose pose = model::PlatformPose::from_vector(x);
  for (auto _ : state) {
    const analysis::CapacityMarginResult r = analysis::capacity_margin(robot, pose, {}, data);
    benchmark::DoNotOptimize(r.margin);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CapacityMarginOnePose);

// A 0.2 m grid over CoGiRo's frame (74 x 54 x 26 ≈ 104 000 poses).
analysis::WorkspaceGrid cogiro_grid() {
  analysis::WorkspaceGrid grid;
  grid.axes = {analysis::GridAxis{-7.3, 7.3, 0.2}, analysis::GridAxis{-5.3, 5.3, 0.2},
               analysis::GridAxis{0.1, 5.1, 0.2},  analysis::GridAxis{0.0, 0.0, 1.0},
               analysis::GridAxis{0.0, 0.0, 1.0},  analysis::GridAxis{0.0, 0.0, 1.0}};
  return grid;
}

// Arguments: threads, static tensions (0/1).
void BM_WorkspaceGrid(benchmark::State& state) {
  const model::RobotModel& robot = cogiro();
  const analysis::WorkspaceGrid grid = cogiro_grid();
  analysis::WorkspaceSettings settings;
  settings.threads = static_cast<int>(state.range(0));
  settings.static_tensions = state.range(1) != 0;
  for (auto _ : state) {
    const analysis::WorkspaceResult r = analysis::analyse_workspace(robot, grid, settings);
    benchmark::DoNotOptimize(r.feasible);
  }
  state.SetItemsProcessed(state.iterations() * grid.size());
}
BENCHMARK(BM_WorkspaceGrid)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "tensions"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
