// qp::RateLimitedSolver against an independent truth: qp::DenseSolver (Goldfarb–Idnani dual
// active set, a different algorithm on the same canonical problem) and the KKT certificate of
// qp::kkt_certificate, on seeded random problems of the class, the n = 160 MPC stand-in, its
// receding-horizon sequence, and degenerate cases.
#include "cdpr/qp/rate_limited_solver.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "cdpr/core/error.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/kkt.hpp"
#include "qp_problems.hpp"

namespace cdpr::qp {
namespace {

using test::Rng;

//! Bounds + first-difference rows around a random feasible point x_f, with a gradient that
//! pulls far outside (so that many constraints bind). previous = x_{−1}; `rate_scale` scales
//! x_f's stage-to-stage changes and the rate windows (< 1: tighter rates, more active rows).
Problem rate_problem(unsigned seed, int N, int m, double pull = 3.0, double equal_chance = 0.0,
                     double rate_scale = 1.0) {
  Rng rng(seed);
  const int n = N * m;
  Problem p = Problem::zeros(n, n, 0);
  p.H = test::random_spd(rng, n, 1e3);
  VectorX xf(n), previous(m);
  for (int i = 0; i < m; ++i) previous(i) = rng.uniform(-1.0, 1.0);
  for (int j = 0; j < n; ++j) {
    const double before = j < m ? previous(j) : xf(j - m);
    xf(j) = before + rate_scale * rng.uniform(-0.3, 0.3);
  }
  for (int j = 0; j < n; ++j) {
    p.lb(j) = xf(j) - rng.uniform(0.0, 1.0);
    p.ub(j) = xf(j) + rng.uniform(0.0, 1.0);
    if (rng.chance(0.1)) p.lb(j) = -test::kInf;
    if (rng.chance(0.1)) p.ub(j) = test::kInf;
    if (rng.chance(equal_chance)) p.lb(j) = p.ub(j) = xf(j);
    p.A(j, j) = 1.0;
    if (j >= m) p.A(j, j - m) = -1.0;
    const double diff = j < m ? xf(j) : xf(j) - xf(j - m);
    const double r = rate_scale * rng.uniform(0.3, 0.6);
    const double centre = j < m ? previous(j) : 0.0;
    p.lA(j) = std::min(centre - r, diff);
    p.uA(j) = std::max(centre + r, diff);
    if (rng.chance(equal_chance)) p.lA(j) = p.uA(j) = diff;
  }
  p.g = -p.H * (xf + pull * rng.normal_vector(n));
  return p;
}

double relative_difference(const VectorX& a, const VectorX& b) {
  return (a - b).lpNorm<Eigen::Infinity>() /
         std::max(1.0, std::max(a.lpNorm<Eigen::Infinity>(), b.lpNorm<Eigen::Infinity>()));
}

void expect_same_as_dense(const Problem& p, int N, int m, const char* what) {
  ASSERT_TRUE(RateLimitedSolver::has_rate_structure(p, m)) << what;
  DenseSolver dense(p.num_variables(), p.num_rows(), 0);
  Result reference, answer;
  ASSERT_EQ(dense.solve(p, reference), Status::solved) << what;
  RateLimitedSolver solver(N, m);
  ASSERT_EQ(solver.solve(p, answer), Status::solved) << what;
  EXPECT_LT(relative_difference(answer.x, reference.x), 1e-9) << what;
  // The solver's own certificate, and one recomputed from scratch.
  EXPECT_LT(answer.kkt.max_relative(), 1e-9) << what;
  EXPECT_LT(kkt_certificate(p, answer).max_relative(), 1e-9) << what;
  EXPECT_NEAR(answer.objective, reference.objective,
              1e-9 * std::max(1.0, std::abs(reference.objective)))
      << what;
}

TEST(RateLimitedSolver, MatchesTheDenseSolverOnRandomProblems) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    Rng dims(seed + 1000);
    const int N = dims.integer(1, 12), m = dims.integer(1, 6);
    const Problem p = rate_problem(seed, N, m, dims.uniform(0.5, 5.0));
    expect_same_as_dense(p, N, m, ("seed " + std::to_string(seed)).c_str());
  }
}

TEST(RateLimitedSolver, MatchesTheDenseSolverOnTheMpcStandIn) {
  for (unsigned seed : {1u, 2u, 3u, 11u}) {
    const test::MpcLikeQp mpc = test::mpc_like_qp(seed);
    expect_same_as_dense(mpc.problem, 20, 8, ("mpc seed " + std::to_string(seed)).c_str());
  }
}

TEST(RateLimitedSolver, DegenerateTiesAndZeroRates) {
  // Equal bounds (lb = ub) and zero-width rate rows (lA = uA) on a fifth of the constraints:
  // chains are fixed from both ends, multipliers of either sign are valid.
  for (unsigned seed = 50; seed < 65; ++seed) {
    const Problem p = rate_problem(seed, 6, 3, 3.0, 0.2);
    expect_same_as_dense(p, 6, 3, ("tie seed " + std::to_string(seed)).c_str());
  }
  // r = 0 everywhere: every chain is one segment fixed by the stage-0 row, x = x_{−1}.
  Problem p = rate_problem(70, 5, 2);
  for (int j = 0; j < 10; ++j) {
    p.lb(j) = -10.0;
    p.ub(j) = 10.0;
    p.lA(j) = p.uA(j) = j < 2 ? 0.25 * (j + 1) : 0.0;
  }
  RateLimitedSolver solver(5, 2);
  Result r;
  ASSERT_EQ(solver.solve(p, r), Status::solved);
  for (int k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(r.x(2 * k), 0.25);
    EXPECT_DOUBLE_EQ(r.x(2 * k + 1), 0.5);
  }
  EXPECT_LT(r.kkt.max_relative(), 1e-9);
  // A chain pinned at both ends: x_{−1} + Σ r exactly reaches an upper bound that is also a
  // lower bound further on.
  Problem q = rate_problem(71, 4, 1, 10.0);
  q.lA << 0.0, 1.0, 1.0, 1.0;
  q.uA << 0.0, 1.0, 1.0, 1.0;
  q.lb << -1.0, 1.0, -5.0, 3.0;
  q.ub << 0.0, 1.0, 5.0, 3.0;
  expect_same_as_dense(q, 4, 1, "pinned chain");
}

TEST(RateLimitedSolver, ReportsInfeasibleLimits) {
  RateLimitedSolver solver(4, 2);
  Result r;
  // Stage-0 rate window outside the bounds.
  Problem p = rate_problem(80, 4, 2);
  p.lA(1) = p.ub(1) + 1.0;
  p.uA(1) = p.lA(1) + 0.5;
  EXPECT_EQ(solver.solve(p, r), Status::infeasible);
  // Each bound and row admissible alone, but the rates cannot reach the later bound in time.
  Problem q = rate_problem(81, 4, 2);
  for (int j = 0; j < 8; ++j) {
    q.lb(j) = -1.0;
    q.ub(j) = 1.0;
    q.lA(j) = -0.1;
    q.uA(j) = 0.1;
  }
  q.lb(6) = 0.9;  // stage 3, chain 0: four rises of 0.1 from x_{−1} = 0 reach 0.4 at most
  EXPECT_EQ(solver.solve(q, r), Status::infeasible);
  q.lb(6) = 0.4;  // exactly reachable: one point
  EXPECT_EQ(solver.solve(q, r), Status::solved);
  EXPECT_NEAR(r.x(6), 0.4, 1e-12);
  EXPECT_LT(r.kkt.max_relative(), 1e-9);
}

TEST(RateLimitedSolver, IterationCapReturnsAFeasiblePoint) {
  const test::MpcLikeQp mpc = test::mpc_like_qp(2);
  Result full;
  RateLimitedSolver reference(20, 8);
  ASSERT_EQ(reference.solve(mpc.problem, full), Status::solved);
  ASSERT_GT(full.iterations, 5);
  for (int cap : {1, 2, 5, full.iterations - 1}) {
    Settings s;
    s.max_iterations = cap;
    RateLimitedSolver capped(20, 8, s);
    Result r;
    EXPECT_EQ(capped.solve(mpc.problem, r), Status::iteration_limit) << cap;
    EXPECT_EQ(r.iterations, cap);
    // Primal feasible to rounding: the documented early exit.
    EXPECT_LT(r.kkt.primal_residual / r.kkt.scale_primal, 1e-12) << cap;
    // A primal method only descends: never worse than its feasible start... and not better
    // than the optimum.
    EXPECT_GE(r.objective, full.objective - 1e-9 * std::abs(full.objective)) << cap;
  }
}

TEST(RateLimitedSolver, HotStartGivesTheSameAnswerInFewerIterations) {
  test::MpcLikeQp mpc = test::mpc_like_qp(11);
  RateLimitedSolver hot(20, 8), cold(20, 8);
  DenseSolver dense(160, 160, 0);
  Result rh, rc, rd;
  int hot_total = 0, cold_total = 0;
  for (int step = 0; step < 30; ++step) {
    ASSERT_EQ(hot.solve_shifted(mpc.problem, rh), Status::solved) << step;
    ASSERT_EQ(cold.solve(mpc.problem, rc), Status::solved) << step;
    ASSERT_EQ(dense.solve(mpc.problem, rd), Status::solved) << step;
    EXPECT_LT(relative_difference(rh.x, rd.x), 1e-9) << step;
    EXPECT_LT(relative_difference(rc.x, rd.x), 1e-9) << step;
    EXPECT_LT(rh.kkt.max_relative(), 1e-9) << step;
    if (step > 0) {
      hot_total += rh.iterations;
      cold_total += rc.iterations;
    }
    test::advance_mpc(mpc, rh.x);
  }
  EXPECT_LT(hot_total * 4, cold_total) << "hot " << hot_total << ", cold " << cold_total;
}

// The reduced factor persists across solves (docs/performance.md): an earlier step's factor
// preconditions CG on this step's reduced Hessian, and working-set changes edit it. Each path
// is checked against the dense solver on every QP, and the work counters show it was taken.

TEST(RateLimitedSolver, SlowlyChangingHessiansReuseTheFactor) {
  Rng rng(404);
  const int N = 10, m = 4;
  Problem p = rate_problem(404, N, m, 0.05);
  const MatrixX H0 = p.H;
  const MatrixX dH = test::random_spd(rng, N * m, 10.0);
  RateLimitedSolver solver(N, m);
  DenseSolver dense(N * m, N * m, 0);
  Result answer, reference;
  const int steps = 40;
  for (int step = 0; step < steps; ++step) {
    // Relative changes of 1e-5 per step, as the MPC's H sees at 1 kHz.
    p.H = H0 + (1e-5 * step) * H0.norm() / dH.norm() * dH;
    p.g += 1e-3 * rng.normal_vector(N * m);
    ASSERT_EQ(solver.solve_shifted(p, answer, 0), Status::solved) << step;
    ASSERT_EQ(dense.solve(p, reference), Status::solved) << step;
    EXPECT_LT(relative_difference(answer.x, reference.x), 1e-9) << step;
    EXPECT_LT(kkt_certificate(p, answer).max_relative(), 1e-9) << step;
  }
  const RateLimitedSolver::Stats& work = solver.stats();
  EXPECT_GT(work.pcg_iterations, steps - 1);
  EXPECT_LT(work.refactorizations, steps / 4) << "the factor was not reused";
}

TEST(RateLimitedSolver, HessianJumpsFallBackToAFreshFactor) {
  // Unrelated Hessians on consecutive solves: CG preconditioned with the old factor cannot
  // converge in its few iterations, the solver refactorises and is still exact.
  Rng rng(405);
  const int N = 8, m = 3;
  Problem p = rate_problem(405, N, m, 2.0);
  RateLimitedSolver solver(N, m);
  DenseSolver dense(N * m, N * m, 0);
  Result answer, reference;
  for (int step = 0; step < 10; ++step) {
    p.H = test::random_spd(rng, N * m, 1e4);
    ASSERT_EQ(solver.solve_shifted(p, answer, 0), Status::solved) << step;
    ASSERT_EQ(dense.solve(p, reference), Status::solved) << step;
    EXPECT_LT(relative_difference(answer.x, reference.x), 1e-9) << step;
    EXPECT_LT(kkt_certificate(p, answer).max_relative(), 1e-9) << step;
  }
  EXPECT_GE(solver.stats().refactorizations, 10);
}

TEST(RateLimitedSolver, ManyWorkingSetChangesEditTheFactor) {
  // One solver across unrelated problems of one size, each hot-started from the last answer:
  // dozens of constraints enter and leave, and the factor is bordered and downdated in place.
  RateLimitedSolver solver(12, 5);
  DenseSolver dense(60, 60, 0);
  Result answer, reference;
  long long changes = 0;
  for (unsigned seed = 500; seed < 530; ++seed) {
    const Problem p = rate_problem(seed, 12, 5, 4.0, seed % 3 == 0 ? 0.1 : 0.0);
    ASSERT_EQ(solver.solve_shifted(p, answer, 0), Status::solved) << seed;
    ASSERT_EQ(dense.solve(p, reference), Status::solved) << seed;
    EXPECT_LT(relative_difference(answer.x, reference.x), 1e-9) << seed;
    EXPECT_LT(kkt_certificate(p, answer).max_relative(), 1e-9) << seed;
    changes += answer.iterations;
  }
  const RateLimitedSolver::Stats& work = solver.stats();
  EXPECT_GT(changes, 100);
  EXPECT_GT(work.appends, 30);
  EXPECT_GT(work.removals, 30);
}

TEST(RateLimitedSolver, HotStartsFarFromTheAnswerDropManyConstraintsExactly) {
  // Hot-started from an answer with many active constraints onto the same limits with a
  // gradient whose minimiser is the interior point x_f: nearly every constraint must leave, most
  // of them with steps that nothing blocks, which is where the solver drops several at once.
  // Every answer must still be the dense solver's, with a certificate from scratch.
  const int N = 20, m = 8;
  RateLimitedSolver solver(N, m);
  DenseSolver dense(N * m, N * m, 0);
  Result answer, reference;
  int changes = 0;
  for (unsigned seed = 700; seed < 706; ++seed) {
    const Problem pulled = rate_problem(seed, N, m, 4.0);
    const Problem interior = rate_problem(seed, N, m, 0.0);  // same H and limits, g = −H·x_f
    ASSERT_EQ(solver.solve(pulled, answer), Status::solved) << seed;
    ASSERT_EQ(solver.solve_shifted(interior, answer, 0), Status::solved) << seed;
    ASSERT_EQ(dense.solve(interior, reference), Status::solved) << seed;
    EXPECT_LT(relative_difference(answer.x, reference.x), 1e-9) << seed;
    EXPECT_LT(kkt_certificate(interior, answer).max_relative(), 1e-9) << seed;
    changes += answer.iterations;
  }
  EXPECT_GT(changes, 6 * 20);
}

TEST(RateLimitedSolver, NoisySequencesNearAVertexStayExact) {
  // The MPC's QP under measurement noise: tight rate windows and a strong pull put nearly every
  // variable on a fixed segment, and a noisy gradient moves tens of constraints per solve (drops
  // and adds that each touch one chain and a few of H's columns). Hot-started in sequence with
  // a slowly changing H, every answer must be the dense solver's, with a certificate from scratch.
  const int N = 20, m = 8, n = N * m;
  Rng rng(606);
  Problem p = rate_problem(606, N, m, 6.0, 0.0, 0.1);  // rate windows a tenth as wide
  const MatrixX H0 = p.H;
  const MatrixX dH = test::random_spd(rng, n, 10.0);
  const VectorX g0 = p.g;
  RateLimitedSolver solver(N, m);
  DenseSolver dense(n, n, 0);
  Result answer, reference;
  int changes = 0, most = 0;
  const int steps = 25;
  for (int step = 0; step < steps; ++step) {
    p.H = H0 + (1e-5 * step) * H0.norm() / dH.norm() * dH;
    p.g = g0 + 0.05 * g0.lpNorm<Eigen::Infinity>() * rng.normal_vector(n);
    ASSERT_EQ(solver.solve_shifted(p, answer, 0), Status::solved) << step;
    ASSERT_EQ(dense.solve(p, reference), Status::solved) << step;
    EXPECT_LT(relative_difference(answer.x, reference.x), 1e-9) << step;
    EXPECT_LT(kkt_certificate(p, answer).max_relative(), 1e-9) << step;
    EXPECT_NEAR(answer.objective, reference.objective,
                1e-9 * std::max(1.0, std::abs(reference.objective)))
        << step;
    if (step > 0) changes += answer.iterations, most = std::max(most, answer.iterations);
  }
  // The sequence is the hard case it is meant to be: many changes per hot-started solve.
  EXPECT_GT(changes, 5 * (steps - 1));
  EXPECT_GT(most, 15);
}

TEST(RateLimitedSolver, GeneralGuessAndStructureCheck) {
  const Problem p = rate_problem(90, 5, 3);
  Result reference, r;
  RateLimitedSolver solver(5, 3);
  ASSERT_EQ(solver.solve(p, reference), Status::solved);
  // Any guess (here infeasible noise with a wrong working set) leads to the same optimum.
  Rng rng(91);
  ActiveSet wrong;
  wrong.bounds = Eigen::VectorXi::Ones(15);
  wrong.rows = -Eigen::VectorXi::Ones(15);
  ASSERT_EQ(solver.solve(p, 10.0 * rng.normal_vector(15), wrong, r), Status::solved);
  EXPECT_LT(relative_difference(r.x, reference.x), 1e-10);
  Problem other = p;
  other.A(7, 1) = 0.5;
  EXPECT_FALSE(RateLimitedSolver::has_rate_structure(other, 3));
  EXPECT_FALSE(RateLimitedSolver::has_rate_structure(p, 5));
  EXPECT_THROW(RateLimitedSolver(4, 3).solve(p, r), ArgumentError);
  EXPECT_THROW(RateLimitedSolver(0, 3), ArgumentError);
}

}  // namespace
}  // namespace cdpr::qp
