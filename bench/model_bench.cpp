// Per-step model costs for the example robot (8 cables): cable state and dynamics terms.
#include <benchmark/benchmark.h>

#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"

namespace {

using namespace cdpr;

const model::RobotModel& example_robot() {
  static const model::RobotModel robot =
      io::load_robot(std::string(CDPR_SOURCE_DIR) + "/robots/hephaestus_standin.yaml");
  return robot;
}

model::PlatformPose bench_pose() {
  PoseVector x;
  x << 2.0, -1.0, 4.0, 0.02, -0.01, 0.03;
  return model::PlatformPose::from_vector(x);
}

void BM_ComputeCableState(benchmark::State& state) {
  const model::RobotModel& robot = example_robot();
  const model::PlatformPose pose = bench_pose();
  model::CableState cables = model::make_cable_state(robot);
  for (auto _ : state) {
    model::compute_cable_state(robot, pose, cables);
    benchmark::DoNotOptimize(cables.wrench_matrix.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ComputeCableState);

void BM_ComputeDynamics(benchmark::State& state) {
  const model::RobotModel& robot = example_robot();
  const model::PlatformPose pose = bench_pose();
  TwistVector twist;
  twist << 0.1, 0.2, -0.1, 0.01, 0.02, -0.03;
  model::DynamicsTerms terms;
  for (auto _ : state) {
    model::compute_dynamics(robot, pose, twist, terms);
    benchmark::DoNotOptimize(terms.mass_matrix.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ComputeDynamics);

void BM_ForwardDynamics(benchmark::State& state) {
  const model::RobotModel& robot = example_robot();
  TwistVector twist;
  twist << 0.1, 0.2, -0.1, 0.01, 0.02, -0.03;
  model::DynamicsTerms terms;
  model::compute_dynamics(robot, bench_pose(), twist, terms);
  Vector6 wrench;
  wrench << 55.0, 55.0, 9810.0 + 550.0, 0.0, 0.0, 0.0;
  for (auto _ : state) {
    Vector6 accel = model::forward_dynamics(terms, wrench);
    benchmark::DoNotOptimize(accel.data());
  }
}
BENCHMARK(BM_ForwardDynamics);

}  // namespace

BENCHMARK_MAIN();
