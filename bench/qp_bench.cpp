// Time per solve of cdpr's dense QP solver on the problems the controller solves:
//   - the n = 160 condensed MPC QP (8 tensions × horizon 20, 320 bounds, 160 rate rows) right
//     after a disturbance, cold and warm-started from the active set of the previous step;
//   - the same with qp::RateLimitedSolver (the MPC's default): cold, and hot-started from the
//     previous step's answer (BM_RateLimited160*);
//   - the n = 8 tension distribution QP (H = I, 6 equalities, bounds) and its fallback.
#include <benchmark/benchmark.h>

#include "qp/qp_problems.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/rate_limited_solver.hpp"

namespace {

using namespace cdpr::qp;

void report(benchmark::State& state, const Result& res, int active) {
  state.counters["iterations"] = res.iterations;
  state.counters["active"] = active;
  state.counters["solved"] = res.solved() ? 1 : 0;
}

// Disturbance step from scratch: the active set grows from 0 to ~155 constraints.
void BM_Mpc160Cold(benchmark::State& state) {
  const test::MpcLikeQp mpc = test::mpc_like_qp(static_cast<unsigned>(state.range(0)));
  Settings s;
  s.compute_certificate = false;
  DenseSolver solver(160, 160, 0, s);
  Result res;
  for (auto _ : state) {
    solver.solve(mpc.problem, res);
    benchmark::DoNotOptimize(res.x.data());
  }
  report(state, res, solver.active_set().size());
}
BENCHMARK(BM_Mpc160Cold)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// A later receding-horizon step, warm-started from the shifted active set of the step before
// (what the MPC does every control period), against the same step solved cold.
struct MpcSequence {
  test::MpcLikeQp mpc;
  ActiveSet guess;
};

MpcSequence mpc_after(int steps) {
  MpcSequence seq{test::mpc_like_qp(11), {}};
  DenseSolver solver(160, 160, 0);
  Result res;
  for (int k = 0; k < steps; ++k) {
    solver.solve(seq.mpc.problem, res);
    const ActiveSet& last = solver.active_set();
    seq.guess = last;
    for (int j = 0; j + 1 < 20; ++j) {
      seq.guess.bounds.segment(8 * j, 8) = last.bounds.segment(8 * (j + 1), 8);
      seq.guess.rows.segment(8 * j, 8) = last.rows.segment(8 * (j + 1), 8);
    }
    cdpr::qp::test::advance_mpc(seq.mpc, res.x);
  }
  return seq;
}

void BM_Mpc160Step(benchmark::State& state) {
  const MpcSequence seq = mpc_after(static_cast<int>(state.range(0)));
  const bool warm = state.range(1) != 0;
  Settings s;
  s.compute_certificate = false;
  DenseSolver solver(160, 160, 0, s);
  Result res;
  for (auto _ : state) {
    if (warm)
      solver.solve(seq.mpc.problem, seq.guess, res);
    else
      solver.solve(seq.mpc.problem, res);
    benchmark::DoNotOptimize(res.x.data());
  }
  report(state, res, solver.active_set().size());
}
BENCHMARK(BM_Mpc160Step)
    ->ArgNames({"step", "warm"})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Unit(benchmark::kMicrosecond);

void BM_RateLimited160Cold(benchmark::State& state) {
  const test::MpcLikeQp mpc = test::mpc_like_qp(static_cast<unsigned>(state.range(0)));
  RateLimitedSolver solver(20, 8);
  Result res;
  for (auto _ : state) {
    solver.solve(mpc.problem, res);
    benchmark::DoNotOptimize(res.x.data());
  }
  report(state, res, solver.active_set().size());
  state.counters["kkt"] = res.kkt.max_relative();
}
BENCHMARK(BM_RateLimited160Cold)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// Step `step` of the receding-horizon sequence, hot-started from step − 1's answer (shifted by
// `shift` stages) as the MPC does; each benchmark iteration restores that starting answer.
void BM_RateLimited160Step(benchmark::State& state) {
  const int steps = static_cast<int>(state.range(0));
  const int shift = static_cast<int>(state.range(1));
  test::MpcLikeQp mpc = test::mpc_like_qp(11);
  RateLimitedSolver solver(20, 8);
  Result res;
  cdpr::VectorX previous;
  ActiveSet previous_set;
  for (int k = 0; k < steps; ++k) {
    solver.solve_shifted(mpc.problem, res, shift);
    previous = res.x;
    previous_set = solver.active_set();
    test::advance_mpc(mpc, res.x);
  }
  if (shift == 1) {  // the textbook shift: stage k+1 → k, the last stage repeated
    const cdpr::VectorX x = previous;
    const ActiveSet w = previous_set;
    previous.head(152) = x.tail(152);
    previous_set.bounds.head(152) = w.bounds.tail(152);
    previous_set.rows.head(152) = w.rows.tail(152);
  }
  for (auto _ : state) {
    solver.solve(mpc.problem, previous, previous_set, res);
    benchmark::DoNotOptimize(res.x.data());
  }
  report(state, res, solver.active_set().size());
}
BENCHMARK(BM_RateLimited160Step)
    ->ArgNames({"step", "shift"})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({10, 0})
    ->Args({10, 1})
    ->Unit(benchmark::kMicrosecond);

void BM_Tension8(benchmark::State& state) {
  const test::TensionQp t = test::tension_qp(3, true);
  Settings s;
  s.compute_certificate = false;
  DenseSolver solver(8, 0, 6, s);
  Result res;
  for (auto _ : state) {
    solver.solve(t.exact, res);
    benchmark::DoNotOptimize(res.x.data());
  }
  report(state, res, solver.active_set().size());
}
BENCHMARK(BM_Tension8)->Unit(benchmark::kMicrosecond);

void BM_Tension8Fallback(benchmark::State& state) {
  const test::TensionQp t = test::tension_qp(3, false);
  Settings s;
  s.compute_certificate = false;
  DenseSolver solver(8, 0, 0, s);
  Result res;
  for (auto _ : state) {
    solver.solve(t.fallback, res);
    benchmark::DoNotOptimize(res.x.data());
  }
  report(state, res, solver.active_set().size());
}
BENCHMARK(BM_Tension8Fallback)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
