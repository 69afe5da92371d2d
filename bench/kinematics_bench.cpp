// Forward kinematics and calibration on the example robot (8 cables), docs/kinematics.md:
//  - warm start: from the pose of one control period ago at 0.3 m/s (0.3 mm, 0.3 mrad away),
//    what the encoder-sensing loop does every tick;
//  - cold start: from default_guess(), what `cdpr fk` without --guess does;
//  - calibration from 50 known poses (anchors and offsets) and from 80 unknown ones.
#include <benchmark/benchmark.h>

#include <random>

#include "cdpr/analysis/calibration.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/forward_kinematics.hpp"

namespace {

using namespace cdpr;

const model::RobotModel& example_robot() {
  static const model::RobotModel robot =
      io::load_robot(std::string(CDPR_SOURCE_DIR) + "/robots/hephaestus_standin.yaml");
  return robot;
}

PoseVector bench_pose() {
  PoseVector x;
  x << 2.0, -1.0, 4.0, 0.02, -0.01, 0.03;
  return x;
}

VectorX noisy_lengths(const model::RobotModel& robot, const PoseVector& x, double sigma,
                      std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  VectorX l = model::cable_state(robot, model::PlatformPose::from_vector(x)).lengths;
  for (Eigen::Index i = 0; i < l.size(); ++i) l[i] += n(rng);
  return l;
}

void BM_ForwardKinematicsWarmStart(benchmark::State& state) {
  const model::RobotModel& robot = example_robot();
  model::ForwardKinematics fk(robot);
  std::mt19937_64 rng(1);
  const VectorX lengths = noisy_lengths(robot, bench_pose(), 10e-6, rng);
  PoseVector previous = bench_pose();
  previous.head<3>() += Vector3(3e-4, 0.0, 0.0);
  previous[5] += 3e-4;
  const model::PlatformPose guess = model::PlatformPose::from_vector(previous);
  int iterations = 0;
  for (auto _ : state) {
    const model::ForwardKinematicsResult& r = fk.solve(lengths, guess);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.pose_vector.data());
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_ForwardKinematicsWarmStart);

void BM_ForwardKinematicsColdStart(benchmark::State& state) {
  const model::RobotModel& robot = example_robot();
  model::ForwardKinematics fk(robot);
  std::mt19937_64 rng(1);
  const VectorX lengths = noisy_lengths(robot, bench_pose(), 10e-6, rng);
  int iterations = 0;
  for (auto _ : state) {
    const model::ForwardKinematicsResult& r = fk.solve(lengths, fk.default_guess(lengths));
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.pose_vector.data());
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_ForwardKinematicsColdStart);

analysis::CalibrationMeasurements measurements(int count, bool known) {
  const model::RobotModel& robot = example_robot();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  analysis::CalibrationMeasurements data;
  data.lengths.resize(count, robot.num_cables());
  MatrixX poses(count, 6);
  for (int j = 0; j < count; ++j) {
    PoseVector x;
    x << 2.0 + 1.5 * u(rng), 4.0 * u(rng), 6.5 + 4.0 * u(rng), 0.3 * u(rng), 0.3 * u(rng),
        0.3 * u(rng);
    poses.row(j) = x.transpose();
    data.lengths.row(j) = noisy_lengths(robot, x, 10e-6, rng).transpose();
  }
  if (known) data.poses = poses;
  return data;
}

void BM_CalibrateKnownPoses50(benchmark::State& state) {
  const analysis::CalibrationMeasurements data = measurements(50, true);
  for (auto _ : state) benchmark::DoNotOptimize(analysis::calibrate(example_robot(), data));
}
BENCHMARK(BM_CalibrateKnownPoses50)->Unit(benchmark::kMillisecond);

void BM_CalibrateUnknownPoses80(benchmark::State& state) {
  const analysis::CalibrationMeasurements data = measurements(80, false);
  analysis::CalibrationSettings settings;
  settings.estimate_offsets = false;
  for (auto _ : state)
    benchmark::DoNotOptimize(analysis::calibrate(example_robot(), data, settings));
}
BENCHMARK(BM_CalibrateUnknownPoses80)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
