// MPC step costs on the paper scenario: building the QP (model, prediction, H, g) and solving it
// cold, warm, and with the tensions scaled to kN (the scaling question of docs/mpc.md).
#include <benchmark/benchmark.h>

#include "../tests/control/mpc_test_support.hpp"
#include "cdpr/control/mpc.hpp"
#include "cdpr/control/mpc_prediction.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

namespace {

using namespace cdpr;

struct Fixture {
  std::shared_ptr<const model::RobotModel> robot = test::standin_robot();
  trajectory::LineTrajectory ref{test::paper_trajectory()};
  control::MpcController mpc{robot, control::MpcSettings{}, 1e-3};
  control::PlatformState state;
  qp::Problem problem;  //!< the QP at the state below
  qp::ActiveSet warm;   //!< the active set of the step before

  //! Runs the MPC on the linear model up to t_stop, pushing the platform at t_push.
  explicit Fixture(double t_stop, double offset_z) {
    state = test::state_at(ref.sample(0.0).pose, TwistVector::Zero());
    mpc.reset(0.0, state, ref);
    VectorX tau;
    control::ControlDiagnostics d;
    test::RigidState plant{state.pose.position_world, state.pose.rotation, state.twist};
    qp::DenseSolver probe(160, 160, 0);
    qp::Result r;
    for (double t = 0.0; t < t_stop; t += 1e-3) {
      state = test::to_platform_state(plant);
      mpc.step(t, state, ref, tau, d);
      test::rk4_step(*robot, plant, tau, Vector6::Zero(), 1e-3);
    }
    probe.solve(mpc.last_problem(), r);
    warm = probe.active_set();
    plant.position.z() -= offset_z;  // a push: many constraints become active
    state = test::to_platform_state(plant);
    mpc.step(t_stop, state, ref, tau, d);
    problem = mpc.last_problem();
  }
};

void BM_MpcBuild(benchmark::State& st) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  control::Discretizer discretizer(*robot, 1e-3);
  control::DiscreteModel dm = discretizer.make_model();
  control::CondensedPrediction prediction(8, 20);
  MatrixX H(160, 160);
  VectorX g(160), free(240), residual(240);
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
BENCHMARK(BM_MpcBuild)->Unit(benchmark::kMicrosecond);

void solve(benchmark::State& st, double offset_z, bool warm, double scale) {
  Fixture f(1.0, offset_z);
  qp::Problem p = f.problem;
  // Variables in units of `scale` N: H·s², g·s, bounds/s.
  p.H *= scale * scale;
  p.g *= scale;
  p.lb /= scale;
  p.ub /= scale;
  p.lA /= scale;
  p.uA /= scale;
  qp::DenseSolver solver(160, 160, 0);
  qp::Result r;
  for (auto _ : st) {
    if (warm)
      solver.solve(p, f.warm, r);
    else
      solver.solve(p, r);
    benchmark::DoNotOptimize(r.x.data());
  }
  st.counters["iterations"] = r.iterations;
  st.counters["kkt"] = r.kkt.max_relative();
  st.counters["solved"] = r.solved() ? 1 : 0;
  st.counters["tau0_N"] = r.x[0] * scale;
}

void BM_SolveCalmCold(benchmark::State& st) { solve(st, 0.0, false, 1.0); }
void BM_SolveCalmWarm(benchmark::State& st) { solve(st, 0.0, true, 1.0); }
void BM_SolveCalmColdKiloNewton(benchmark::State& st) { solve(st, 0.0, false, 1e3); }
void BM_SolvePushCold(benchmark::State& st) { solve(st, 0.01, false, 1.0); }
void BM_SolvePushWarm(benchmark::State& st) { solve(st, 0.01, true, 1.0); }
void BM_SolvePushColdKiloNewton(benchmark::State& st) { solve(st, 0.01, false, 1e3); }
BENCHMARK(BM_SolveCalmCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolveCalmWarm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolveCalmColdKiloNewton)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolvePushCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolvePushWarm)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolvePushColdKiloNewton)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
