// MPC step costs on recorded states of the paper scenario (docs/performance.md).
//
// The closed loop (stand-in robot, Δt = 1 ms, N = 20, sim::simulate with 10 RK4 sub-steps) is
// run once and its measured states recorded; every benchmark iteration replays them through a
// fresh MpcController (reset, then step on each recorded state, in order, so that the hot start
// sees what it sees in the loop) and times each step. Steps 2.0–2.4 s (the gust and what follows)
// are the "disturbance" phase, all others "calm". Counters: median, p99 (nearest rank) and max
// per step in µs, mean and max QP iterations; least_*: the same of each step's least time over
// the replays (what is left when the machine's pre-emptions are taken out). Scenarios ("strong" 0 /
// 1 / 2): the paper's gust (55, 55, 550 N for 0.1 s, scenarios/paper_disturbance.yaml), the
// committed one where the tension and rate limits bind (8 kN along +x for 0.2 s,
// scenarios/paper_disturbance_strong.yaml), and the paper's gust measured by a noisy sensor
// (scenarios/paper_noisy.yaml: 0.1 mm and 0.1 mrad white noise on the pose, velocities estimated
// from it, seed 1), so that the working set moves on every step.
//
// Noisy (BM_MpcStepNoisy, scenarios/paper_noisy.yaml): the paper scenario measured with 100 µm /
// 100 µrad white pose noise and filtered-difference velocities (seed 1), recorded with and replayed
// through the paper's MPC (/0) or the MPC with its Kalman filter (/1, the scenario's settings).
// BM_MpcStepAsBuilt: profile: as_built on the ladder's winch rung, recorded and replayed.
// BM_MpcObserverUpdate: one tick of the filter alone (discretise, predict, Riccati step, correct).
//
// Also: condensing (the QP build), model evaluation (discretisation), tension distribution, the
// QP solve alone on recorded QPs, and scaling with N ∈ {10, 20, 30, 50} and m ∈ {6, 8, 12}.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

#include "cdpr/control/mpc.hpp"
#include "cdpr/control/mpc_as_built.hpp"
#include "cdpr/control/mpc_prediction.hpp"
#include "cdpr/control/mpc_time_varying_prediction.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/rate_limited_solver.hpp"
#include "cdpr/sim/actuator.hpp"
#include "cdpr/sim/random_source.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/robot_as_built.hpp"
#include "cdpr/sim/sensor.hpp"
#include "cdpr/sim/simulation.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "control/mpc_test_support.hpp"

namespace {

using namespace cdpr;
using clock_type = std::chrono::steady_clock;

constexpr double kPeriod = 1e-3;
constexpr double kGustStart = 2.0, kDisturbanceEnd = 2.4;
// The recorded closed loops (the `strong` argument of the benchmarks).
constexpr int kPaper = 0, kStrong = 1, kPaperNoisy = 2;
// scenarios/paper_noisy.yaml's sensing: σ of the pose noise, m and rad.
constexpr double kPositionNoise = 1e-4, kOrientationNoise = 1e-4;

struct Stats {
  double median = 0, p99 = 0, max = 0;
};

Stats statistics(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.p99 =
      v[std::min(n - 1, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1)];
  s.max = v.back();
  return s;
}

void report(benchmark::State& st, const std::vector<double>& us, const std::string& prefix = "") {
  const Stats s = statistics(us);
  st.counters[prefix + "median_us"] = s.median;
  st.counters[prefix + "p99_us"] = s.p99;
  st.counters[prefix + "max_us"] = s.max;
  st.counters[prefix + "steps"] = static_cast<double>(us.size());
}

//! Records (t, state) of every control step of a closed loop.
class Recorder final : public control::Controller {
 public:
  explicit Recorder(control::MpcController& mpc) : mpc_(mpc) {}
  std::string_view name() const override { return "recorder"; }
  double control_period() const override { return mpc_.control_period(); }
  void reset(double t0, const control::PlatformState& s, const trajectory::Trajectory& r) override {
    mpc_.reset(t0, s, r);
    initial = s;
  }
  void step(double t, const control::PlatformState& s, const trajectory::Trajectory& r,
            VectorX& tau, control::ControlDiagnostics& d) override {
    times.push_back(t);
    states.push_back(s);
    mpc_.step(t, s, r, tau, d);
  }
  std::vector<double> times;
  std::vector<control::PlatformState> states;
  control::PlatformState initial;

 private:
  control::MpcController& mpc_;
};

struct Recording {
  std::shared_ptr<const model::RobotModel> robot;
  trajectory::LineTrajectory ref{test::paper_trajectory()};
  std::vector<double> times;
  std::vector<control::PlatformState> states;
  control::PlatformState initial;
};

//! The closed loop of the paper scenario (kPaper), the strong one (kStrong) or the paper one
//! with a noisy sensor (kPaperNoisy), recorded: the states the MPC was given (measured ones
//! with noise, as io::run_scenario builds the loop from the scenario's `plant`).
const Recording& recording(int strong, std::shared_ptr<const model::RobotModel> robot = nullptr,
                           int horizon = 20, double duration = -1.0, double gust_start = kGustStart,
                           bool cache = true) {
  static Recording cached[3];
  const int slot = std::clamp(strong, 0, 2);
  if (cache && !cached[slot].times.empty()) return cached[slot];
  static Recording scratch;
  Recording& rec = cache ? cached[slot] : scratch;
  rec = Recording{};
  rec.robot = robot ? robot : test::standin_robot();
  control::MpcSettings settings;
  settings.horizon = horizon;
  control::MpcController mpc(rec.robot, settings, kPeriod);
  Recorder recorder(mpc);
  sim::SimulationConfig config;
  config.control_period = kPeriod;
  config.substeps = 10;
  config.duration = duration;
  if (strong == kStrong)
    config.disturbances.push_back({gust_start, 0.2, (Vector6() << 8000, 0, 0, 0, 0, 0).finished()});
  else
    config.disturbances.push_back(
        {gust_start, 0.1, (Vector6() << 55, 55, 550, 0, 0, 0).finished()});
  if (strong == kPaperNoisy) {
    sim::PlantSettings plant;
    plant.sensing = sim::SensingSettings{kPositionNoise, kOrientationNoise, 50.0};
    plant.seed = 1;
    sim::RobotAsBuilt as_built(plant, rec.robot, kPeriod);
    sim::simulate(as_built.loop(), rec.ref, recorder, config);
  } else {
    sim::simulate(*rec.robot, rec.ref, recorder, config);
  }
  rec.times = std::move(recorder.times);
  rec.states = std::move(recorder.states);
  rec.initial = recorder.initial;
  return rec;
}

//! CPU time of this thread, µs: unlike wall time it does not count the time the (shared, 2-core)
//! machine ran something else, so the two together tell preemption from work.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * static_cast<double>(ts.tv_sec) + 1e-3 * static_cast<double>(ts.tv_nsec);
}

struct Replay {
  std::vector<double> calm_us, disturbance_us, all_us;
  std::vector<double> calm_cpu_us, disturbance_cpu_us, all_cpu_us;
  double iterations_sum = 0;
  int iterations_max = 0, unsolved = 0;
  double iterations_max_t = 0, slowest_t = 0, slowest_us = 0;  //!< s, when the extremes happened
  std::vector<double> iterations;                              //!< per step
  double kkt_max = 0;
  qp::RateLimitedSolver::Stats factor;  //!< the reduced factor's work over the whole replay
};

//! Replays the recording through a fresh controller, timing every step (its wall time, the
//! whole of step(): linearise, build, solve, apply).
Replay replay(const Recording& rec, const control::MpcSettings& settings, double from = -1.0,
              double to = 1e9) {
  control::MpcController mpc(rec.robot, settings, kPeriod);
  Replay out;
  out.all_us.reserve(rec.times.size());
  VectorX tau(rec.robot->num_cables());
  control::ControlDiagnostics d;
  mpc.reset(0.0, rec.initial, rec.ref);
  for (std::size_t k = 0; k < rec.times.size(); ++k) {
    const double t = rec.times[k];
    if (t > to) break;
    const double cpu_start = thread_cpu_us();
    const auto start = clock_type::now();
    mpc.step(t, rec.states[k], rec.ref, tau, d);
    const double us = std::chrono::duration<double, std::micro>(clock_type::now() - start).count();
    const double cpu = thread_cpu_us() - cpu_start;
    if (t < from) continue;
    const bool gust = t >= kGustStart && t < kDisturbanceEnd;
    out.all_us.push_back(us);
    out.all_cpu_us.push_back(cpu);
    (gust ? out.disturbance_us : out.calm_us).push_back(us);
    (gust ? out.disturbance_cpu_us : out.calm_cpu_us).push_back(cpu);
    out.iterations_sum += d.qp_iterations;
    out.iterations.push_back(d.qp_iterations);
    if (d.qp_iterations > out.iterations_max) out.iterations_max_t = t;
    out.iterations_max = std::max(out.iterations_max, d.qp_iterations);
    if (us > out.slowest_us) out.slowest_us = us, out.slowest_t = t;
    if (d.qp_status != qp::Status::solved) ++out.unsolved;
    out.kkt_max = std::max(out.kkt_max, d.kkt_residual);
  }
  out.factor = mpc.rate_solver_stats();
  return out;
}

void replay_benchmark(benchmark::State& st, int strong, const control::MpcSettings& settings) {
  const Recording& rec = recording(strong);
  Replay last;
  // Per step, the least wall time over the benchmark's replays: a step the VM pre-empted in one
  // replay is rarely pre-empted in all, so these percentiles show the work, not the machine.
  std::vector<double> least;
  for (auto _ : st) {
    last = replay(rec, settings);
    benchmark::DoNotOptimize(last.all_us.data());
    if (least.empty()) least = last.all_us;
    for (std::size_t k = 0; k < least.size() && k < last.all_us.size(); ++k)
      least[k] = std::min(least[k], last.all_us[k]);
  }
  report(st, last.calm_us, "calm_");
  report(st, last.disturbance_us, "dist_");
  report(st, last.calm_cpu_us, "calm_cpu_");
  report(st, last.disturbance_cpu_us, "dist_cpu_");
  report(st, last.all_us, "all_");
  report(st, least, "least_");
  st.counters["iter_mean"] = last.iterations_sum / static_cast<double>(last.all_us.size());
  st.counters["iter_median"] = statistics(last.iterations).median;
  st.counters["iter_p99"] = statistics(last.iterations).p99;
  st.counters["iter_max"] = last.iterations_max;
  st.counters["iter_max_at_s"] = last.iterations_max_t;
  st.counters["slowest_at_s"] = last.slowest_t;
  st.counters["unsolved"] = last.unsolved;
  st.counters["kkt_max"] = last.kkt_max;
  const double steps = static_cast<double>(last.all_us.size());
  st.counters["refactor_per_step"] = static_cast<double>(last.factor.refactorizations) / steps;
  st.counters["pcg_per_step"] = static_cast<double>(last.factor.pcg_iterations) / steps;
  st.counters["updates_per_step"] =
      static_cast<double>(last.factor.appends + last.factor.removals) / steps;
}

control::MpcSettings with_solver(control::MpcQpSolver solver) {
  control::MpcSettings settings;
  settings.solver = solver;
  return settings;
}
//! The MPC variants (docs/mpc.md) on the same recorded states as the paper's MPC.
control::MpcSettings variant(control::MpcPredictionModel model, control::MpcTensionReference ref,
                             double weight_tension_rate = 0.0) {
  control::MpcSettings settings;
  settings.prediction_model = model;
  settings.tension_reference = ref;
  settings.weight_tension_rate = weight_tension_rate;
  return settings;
}

void BM_MpcStepPaper(benchmark::State& st) {
  replay_benchmark(st, 0, with_solver(control::MpcQpSolver::rate_limited));
}
void BM_MpcStepStrongGust(benchmark::State& st) {
  replay_benchmark(st, 1, with_solver(control::MpcQpSolver::rate_limited));
}
void BM_MpcStepPaperNoisy(benchmark::State& st) {
  replay_benchmark(st, kPaperNoisy, with_solver(control::MpcQpSolver::rate_limited));
}
void BM_MpcStepPaperDenseSolver(benchmark::State& st) {
  replay_benchmark(st, 0, with_solver(control::MpcQpSolver::dense));
}
// model: ltv (N = 20, m = 8): target median <= 100 µs per step (docs/mpc.md).
void BM_MpcStepPaperLtv(benchmark::State& st) {
  replay_benchmark(st, 0,
                   variant(control::MpcPredictionModel::ltv, control::MpcTensionReference::zero));
}
void BM_MpcStepPaperStaticReference(benchmark::State& st) {
  replay_benchmark(
      st, 0, variant(control::MpcPredictionModel::lti, control::MpcTensionReference::static_pose));
}
void BM_MpcStepPaperLtvStaticRate(benchmark::State& st) {
  replay_benchmark(
      st, 0,
      variant(control::MpcPredictionModel::ltv, control::MpcTensionReference::static_pose, 1e-9));
}
//! scenarios/paper_noisy.yaml's MPC: the paper's, or with the Kalman filter tuned to the sensor.
control::MpcSettings noisy_settings(bool estimator) {
  control::MpcSettings s;
  if (!estimator) return s;
  s.estimator = control::MpcEstimator::kalman;
  s.observer.position_noise = 1e-4;
  s.observer.orientation_noise = 1e-4;
  s.observer.force_rate = 200.0;
  s.observer.moment_rate = 200.0;
  return s;
}

//! The paper scenario with the noisy sensor of scenarios/paper_noisy.yaml, recorded with
//! `settings`.
const Recording& noisy_recording(bool estimator) {
  static Recording cached[2];
  Recording& rec = cached[estimator ? 1 : 0];
  if (!rec.times.empty()) return rec;
  rec.robot = test::standin_robot();
  control::MpcController mpc(rec.robot, noisy_settings(estimator), kPeriod);
  Recorder recorder(mpc);
  sim::SimulationConfig config;
  config.control_period = kPeriod;
  config.substeps = 10;
  config.disturbances.push_back({kGustStart, 0.1, (Vector6() << 55, 55, 550, 0, 0, 0).finished()});
  sim::RigidPlant plant(*rec.robot);
  sim::IdealActuator actuator;
  sim::SensingSettings sensing;
  sensing.position_noise = 1e-4;
  sensing.orientation_noise = 1e-4;
  sim::NoisySensor sensor(sensing, kPeriod, sim::stage_generator(1, sim::RandomStage::sensing));
  sim::Loop loop{&plant, &actuator, &sensor, 0};
  sim::simulate(loop, rec.ref, recorder, config);
  rec.times = std::move(recorder.times);
  rec.states = std::move(recorder.states);
  rec.initial = recorder.initial;
  return rec;
}

void BM_MpcStepNoisy(benchmark::State& st) {
  const bool estimator = st.range(0) != 0;
  const Recording& rec = noisy_recording(estimator);
  Replay last;
  // Per step, the least of its times over the replays: preemption of a shared machine hits one
  // replay of a step, not all three, so the largest of these minima is the worst step's own cost.
  std::vector<double> least;
  for (auto _ : st) {
    last = replay(rec, noisy_settings(estimator));
    benchmark::DoNotOptimize(last.all_us.data());
    if (least.empty()) least = last.all_us;
    for (std::size_t k = 0; k < least.size(); ++k) least[k] = std::min(least[k], last.all_us[k]);
  }
  report(st, last.all_us, "all_");
  report(st, least, "least_");
  report(st, last.all_cpu_us, "all_cpu_");
  st.counters["iter_mean"] = last.iterations_sum / static_cast<double>(last.all_us.size());
  st.counters["iter_max"] = last.iterations_max;
  st.counters["unsolved"] = last.unsolved;
  const double steps = static_cast<double>(last.all_us.size());
  st.counters["refactor_per_step"] = static_cast<double>(last.factor.refactorizations) / steps;
  st.counters["pcg_per_step"] = static_cast<double>(last.factor.pcg_iterations) / steps;
  st.counters["updates_per_step"] =
      static_cast<double>(last.factor.appends + last.factor.removals) / steps;
}
BENCHMARK(BM_MpcStepNoisy)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// profile: as_built on the ladder's winch rung (docs/mpc.md, "The MPC as built"): elastic cables
// (EA 2e6 N) on winches with friction, 10 µm / 10 µrad noise, one period of delay; the rule picks
// N = 20 and the delay-aware filter, dynamic reference and drive stage run every step.
control::MpcSettings as_built_settings(const model::RobotModel& robot) {
  control::AsBuiltKnowledge k;
  k.has_winches = true;
  k.winch.cable_stiffness = VectorX::Constant(robot.num_cables(), 2e6);
  k.winch.viscous_friction = 0.05;
  k.winch.coulomb_friction = 0.5;
  k.position_noise = k.orientation_noise = 1e-5;
  k.delay_steps = 1;
  return control::as_built_mpc_settings(robot, test::paper_trajectory().start, k, kPeriod);
}

const Recording& as_built_recording() {
  static Recording rec;
  if (!rec.times.empty()) return rec;
  rec.robot = test::standin_robot();
  control::MpcController mpc(rec.robot, as_built_settings(*rec.robot), kPeriod);
  Recorder recorder(mpc);
  sim::PlantSettings plant;
  plant.cables = sim::CableSettings{VectorX::Constant(rec.robot->num_cables(), 2e6), 2e3};
  sim::WinchSettings winches;
  winches.viscous_friction = 0.05;
  winches.coulomb_friction = 0.5;
  winches.max_torque = 1000.0;
  plant.winches = winches;
  plant.sensing = sim::SensingSettings{1e-5, 1e-5, 50.0};
  plant.delay_steps = 1;
  plant.seed = 1;
  sim::RobotAsBuilt robot(plant, rec.robot, kPeriod);
  sim::SimulationConfig config;
  config.control_period = kPeriod;
  config.substeps = 10;
  config.disturbances.push_back({kGustStart, 0.1, (Vector6() << 55, 55, 550, 0, 0, 0).finished()});
  sim::simulate(robot.loop(), rec.ref, recorder, config);
  rec.times = std::move(recorder.times);
  rec.states = std::move(recorder.states);
  rec.initial = recorder.initial;
  return rec;
}

void BM_MpcStepAsBuilt(benchmark::State& st) {
  const Recording& rec = as_built_recording();
  const control::MpcSettings settings = as_built_settings(*rec.robot);
  Replay last;
  std::vector<double> least;
  for (auto _ : st) {
    last = replay(rec, settings);
    benchmark::DoNotOptimize(last.all_us.data());
    if (least.empty()) least = last.all_us;
    for (std::size_t k = 0; k < least.size(); ++k) least[k] = std::min(least[k], last.all_us[k]);
  }
  report(st, last.all_us, "all_");
  report(st, least, "least_");
  report(st, last.all_cpu_us, "all_cpu_");
  st.counters["horizon"] = settings.horizon;
  st.counters["iter_mean"] = last.iterations_sum / static_cast<double>(last.all_us.size());
  st.counters["iter_max"] = last.iterations_max;
  st.counters["unsolved"] = last.unsolved;
  st.counters["kkt_max"] = last.kkt_max;
}
BENCHMARK(BM_MpcStepAsBuilt)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_MpcObserverUpdate(benchmark::State& st) {
  const Recording& rec = noisy_recording(true);
  control::MpcObserver observer(*rec.robot, noisy_settings(true).observer, kPeriod);
  observer.reset(rec.initial);
  const VectorX tau = VectorX::Constant(rec.robot->num_cables(), 2000.0);
  std::size_t k = 0;
  for (auto _ : st) {
    // The recorded measurements in turn; restart (from the first one) at the end.
    if (++k == rec.states.size()) {
      k = 1;
      observer.reset(rec.initial);
    }
    observer.update(rec.states[k], tau);
    benchmark::DoNotOptimize(observer.state().data());
  }
}
BENCHMARK(BM_MpcObserverUpdate)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_MpcStepPaper)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_MpcStepStrongGust)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_MpcStepPaperNoisy)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_MpcStepPaperDenseSolver)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_MpcStepPaperLtv)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_MpcStepPaperStaticReference)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_MpcStepPaperLtvStaticRate)->Unit(benchmark::kMillisecond)->Iterations(3);

// The 400 consecutive steps 1.9–2.3 s around the paper's gust (the window the real-time targets are
// measured on).
void BM_MpcStep400AroundGust(benchmark::State& st) {
  const Recording& rec = recording(static_cast<int>(st.range(0)));
  Replay last;
  for (auto _ : st) last = replay(rec, control::MpcSettings{}, 1.9, 2.2995);
  report(st, last.all_us);
  report(st, last.all_cpu_us, "cpu_");
  st.counters["iter_max"] = last.iterations_max;
}
BENCHMARK(BM_MpcStep400AroundGust)
    ->ArgName("strong")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

// The QP solve alone on the recorded QPs of the gust (hot-started in sequence, as in the loop).
void BM_QpAloneOnRecordedGust(benchmark::State& st) {
  const Recording& rec = recording(static_cast<int>(st.range(0)));
  control::MpcController mpc(rec.robot, control::MpcSettings{}, kPeriod);
  std::vector<qp::Problem> problems;
  VectorX tau(8);
  control::ControlDiagnostics d;
  mpc.reset(0.0, rec.initial, rec.ref);
  for (std::size_t k = 0; k < rec.times.size() && rec.times[k] < 2.3; ++k) {
    mpc.step(rec.times[k], rec.states[k], rec.ref, tau, d);
    if (rec.times[k] >= 1.9) problems.push_back(mpc.last_problem());
  }
  qp::RateLimitedSolver solver(20, 8);
  qp::Result r;
  std::vector<double> us;
  std::vector<int> histogram(8, 0);
  double iterations = 0;
  for (auto _ : st) {
    us.clear();
    iterations = 0;
    std::fill(histogram.begin(), histogram.end(), 0);
    solver.solve(problems.front(), r);
    for (const qp::Problem& p : problems) {
      const auto start = clock_type::now();
      solver.solve_shifted(p, r, 0);
      us.push_back(std::chrono::duration<double, std::micro>(clock_type::now() - start).count());
      iterations += r.iterations;
      ++histogram[static_cast<std::size_t>(std::min(r.iterations, 7))];
    }
  }
  report(st, us);
  st.counters["iter_mean"] = iterations / static_cast<double>(problems.size());
  for (std::size_t i = 0; i < histogram.size(); ++i)
    st.counters["iter" + std::to_string(i) + (i == 7 ? "+" : "")] = histogram[i];
}
BENCHMARK(BM_QpAloneOnRecordedGust)
    ->ArgName("strong")
    ->Arg(0)
    ->Arg(1)
    ->Arg(kPaperNoisy)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

// The strong gust's recovery (1.9-2.6 s) QP by QP, hot-started in sequence as in the loop: each
// QP's least time over the repetitions, so the slowest one (81 working-set changes at
// t = 2.459 s) is measured without the machine's pre-emptions.
void BM_QpAloneStrongRecovery(benchmark::State& st) {
  const Recording& rec = recording(kStrong);
  control::MpcSettings settings;
  control::MpcController mpc(rec.robot, settings, kPeriod);
  std::vector<qp::Problem> problems;
  std::vector<double> times;
  VectorX tau(8);
  control::ControlDiagnostics d;
  mpc.reset(0.0, rec.initial, rec.ref);
  for (std::size_t k = 0; k < rec.times.size() && rec.times[k] < 2.6; ++k) {
    mpc.step(rec.times[k], rec.states[k], rec.ref, tau, d);
    if (rec.times[k] >= 1.9) problems.push_back(mpc.last_problem()), times.push_back(rec.times[k]);
  }
  std::vector<double> least(problems.size(), 1e30);
  std::vector<int> iterations(problems.size(), 0);
  double kkt_max = 0;
  int unsolved = 0;
  for (auto _ : st) {
    qp::RateLimitedSolver solver(20, 8);
    qp::Result r;
    solver.solve(problems.front(), r);
    for (std::size_t k = 0; k < problems.size(); ++k) {
      const auto start = clock_type::now();
      solver.solve_shifted(problems[k], r, settings.warm_start_shift);
      const double us =
          std::chrono::duration<double, std::micro>(clock_type::now() - start).count();
      least[k] = std::min(least[k], us);
      iterations[k] = r.iterations;
      kkt_max = std::max(kkt_max, r.kkt.max_relative());
      if (r.status != qp::Status::solved) ++unsolved;
    }
  }
  const auto worst = std::max_element(least.begin(), least.end()) - least.begin();
  const auto most = std::max_element(iterations.begin(), iterations.end()) - iterations.begin();
  st.counters["least_max_us"] = least[static_cast<std::size_t>(worst)];
  st.counters["least_max_at_s"] = times[static_cast<std::size_t>(worst)];
  st.counters["least_max_iter"] = iterations[static_cast<std::size_t>(worst)];
  st.counters["iter_max"] = iterations[static_cast<std::size_t>(most)];
  st.counters["iter_max_at_s"] = times[static_cast<std::size_t>(most)];
  st.counters["least_median_us"] = statistics(least).median;
  st.counters["kkt_max"] = kkt_max;
  st.counters["unsolved"] = unsolved;
}
BENCHMARK(BM_QpAloneStrongRecovery)->Unit(benchmark::kMillisecond)->Iterations(50);

// Condensing: model, prediction, H and g at one state (what MpcController::step builds).
void BM_MpcBuild(benchmark::State& st) {
  const int N = static_cast<int>(st.range(0));
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  control::Discretizer discretizer(*robot, kPeriod);
  control::DiscreteModel dm = discretizer.make_model();
  control::CondensedPrediction prediction(8, N);
  MatrixX H(8 * N, 8 * N);
  VectorX g(8 * N), free(12 * N), residual(12 * N);
  control::MpcState weights;
  weights << Vector6::Constant(6e9), Vector6::Constant(1e-2);
  const control::PlatformState s = test::state_at(ref.sample(1.0).pose, ref.sample(1.0).velocity);
  for (auto _ : st) {
    discretizer.discretize(s, dm);
    prediction.update(dm);
    prediction.free_response(control::mpc_state(s), free);
    residual = free;
    prediction.hessian(weights, 2e-5, H);
    prediction.gradient(weights, residual, g);
    benchmark::DoNotOptimize(H.data());
    benchmark::DoNotOptimize(g.data());
  }
}
BENCHMARK(BM_MpcBuild)
    ->ArgName("N")
    ->Arg(10)
    ->Arg(20)
    ->Arg(30)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);

// LTV condensing alone (N = 20, m = 8): E's row blocks, H through the cost-to-go, g; the stage
// models given (what the per-stage cache hands over).
void BM_MpcBuildLtv(benchmark::State& st) {
  const int N = static_cast<int>(st.range(0));
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  control::Discretizer discretizer(*robot, kPeriod);
  std::vector<control::DiscreteModel> models;
  std::vector<const control::DiscreteModel*> stages;
  for (int k = 0; k < N; ++k) {
    models.push_back(discretizer.make_model());
    discretizer.discretize(control::reference_state(ref.sample(1.0 + k * kPeriod)), models.back());
  }
  for (const control::DiscreteModel& m : models) stages.push_back(&m);
  control::TimeVaryingPrediction prediction(8, N);
  MatrixX H(8 * N, 8 * N);
  VectorX g(8 * N), free(12 * N);
  control::MpcState weights;
  weights << Vector6::Constant(6e9), Vector6::Constant(1e-2);
  const control::MpcState y0 = control::mpc_state(control::reference_state(ref.sample(1.0)));
  for (auto _ : st) {
    prediction.update(stages.data());
    prediction.free_response(y0, Vector6::Zero(), free);
    prediction.hessian(weights, 2e-5, H);
    prediction.gradient(weights, free, g);
    benchmark::DoNotOptimize(H.data());
    benchmark::DoNotOptimize(g.data());
  }
}
BENCHMARK(BM_MpcBuildLtv)
    ->ArgName("N")
    ->Arg(10)
    ->Arg(20)
    ->Arg(30)
    ->Arg(50)
    ->Unit(benchmark::kMicrosecond);

// What the LTV per-stage cache saves: discretising all N − 1 reference stages every step (no
// cache) against the one entering the horizon (the cache), N = 20.
void BM_MpcLtvStageModels(benchmark::State& st) {
  const int discretised = static_cast<int>(st.range(0));
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  control::Discretizer discretizer(*robot, kPeriod);
  control::DiscreteModel dm = discretizer.make_model();
  double t = 1.0;
  for (auto _ : st) {
    for (int k = 1; k <= discretised; ++k) {
      discretizer.discretize(control::reference_state(ref.sample(t + k * kPeriod)), dm);
      benchmark::DoNotOptimize(dm.B.data());
    }
    t += kPeriod;
  }
}
BENCHMARK(BM_MpcLtvStageModels)->ArgName("stages")->Arg(1)->Arg(19)->Unit(benchmark::kMicrosecond);

// Model evaluation: the discrete model (cable state, dynamics, M⁻¹) at one state.
void BM_MpcDiscretize(benchmark::State& st) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  control::Discretizer discretizer(*robot, kPeriod);
  control::DiscreteModel dm = discretizer.make_model();
  const control::PlatformState s = test::state_at(ref.sample(2.0).pose, ref.sample(2.0).velocity);
  for (auto _ : st) {
    discretizer.discretize(s, dm);
    benchmark::DoNotOptimize(dm.B.data());
  }
}
BENCHMARK(BM_MpcDiscretize)->Unit(benchmark::kMicrosecond);

// Tension distribution (the MPC's start-up tension; the other controllers' every step).
void BM_TensionDistribution(benchmark::State& st) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  tension::TensionDistributor distributor(*robot);
  const model::CableState cables =
      model::cable_state(*robot, model::PlatformPose::from_vector(ref.sample(2.0).pose));
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(*robot, model::PlatformPose::from_vector(ref.sample(2.0).pose),
                                  terms);
  VectorX tau(8);
  for (auto _ : st) {
    distributor.solve(cables.wrench_matrix, -terms.gravity_wrench, tau);
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_TensionDistribution)->Unit(benchmark::kMicrosecond);

//! The stand-in robot with m cables: the first m of its 8 (m ≤ 8) or the 8 plus copies of the
//! first ones with anchors moved 1 m along x and attachments halved in x (m > 8), so the QP has
//! m·N variables.
std::shared_ptr<const model::RobotModel> robot_with(int m) {
  model::RobotDescription d = test::standin_description();
  if (m < 8) {
    // Keep a spread set: drop lower cables first (the upper ones hold the weight).
    std::vector<model::CableDescription> kept(d.cables.begin(), d.cables.begin() + 4);
    for (int i = 4; i < m; ++i) kept.push_back(d.cables[static_cast<std::size_t>(i)]);
    d.cables = kept;
  }
  for (int i = 8; i < m; ++i) {
    model::CableDescription c = d.cables[static_cast<std::size_t>(i - 8)];
    c.anchor_world.x() += i % 2 ? -1.0 : 1.0;
    c.attachment_platform.x() *= 0.5;  // distinct attachment points (the model requires them)
    d.cables.push_back(c);
  }
  return std::make_shared<const model::RobotModel>(d);
}

// Scaling: 400 steps of a closed loop with the paper's gust at 0.1 s (0.0–0.4 s), per N and m.
void BM_MpcScaling(benchmark::State& st) {
  const int N = static_cast<int>(st.range(0)), m = static_cast<int>(st.range(1));
  const Recording& rec = recording(0, robot_with(m), N, 0.3995, 0.1, false);
  control::MpcSettings settings;
  settings.horizon = N;
  Replay last;
  for (auto _ : st) last = replay(rec, settings);
  report(st, last.all_us);
  report(st, last.all_cpu_us, "cpu_");
  st.counters["iter_max"] = last.iterations_max;
  st.counters["unsolved"] = last.unsolved;
}
BENCHMARK(BM_MpcScaling)
    ->ArgNames({"N", "m"})
    ->Args({10, 8})
    ->Args({20, 8})
    ->Args({30, 8})
    ->Args({50, 8})
    ->Args({20, 6})
    ->Args({20, 12})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
