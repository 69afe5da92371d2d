// solve() must not touch the heap for problems of the constructed size. Proof: the counting
// allocator of support/allocation_counter.hpp sees every heap allocation while armed.
#include <gtest/gtest.h>

#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/rate_limited_solver.hpp"
#include "qp_problems.hpp"
#include "support/allocation_counter.hpp"

namespace cdpr::qp {
namespace {

using DenseSolverNoAllocation = cdpr::test::AllocationTest;
using cdpr::test::allocations_during;

TEST_F(DenseSolverNoAllocation, TheCounterSeesEigenAndNewAllocations) {
  // Positive control: without it a broken counter would make the real test pass vacuously.
  EXPECT_GE(allocations_during([] {
              VectorX v(100);
              v.setOnes();
              EXPECT_EQ(v.sum(), 100.0);
            }),
            1);
  EXPECT_GE(allocations_during([] {
              int* volatile p = new int(3);
              delete p;
            }),
            1);
}

TEST_F(DenseSolverNoAllocation, MpcLikeSolvesAllocateNothing) {
  test::MpcLikeQp mpc = test::mpc_like_qp(5);
  DenseSolver solver(160, 160, 0);  // compute_certificate on: the certificate is included
  Result res;
  ASSERT_EQ(solver.solve(mpc.problem, res), Status::solved);  // sizes the result once
  ActiveSet guess = solver.active_set();
  test::advance_mpc(mpc, res.x);
  EXPECT_EQ(allocations_during([&] { solver.solve(mpc.problem, res); }), 0);
  EXPECT_EQ(res.status, Status::solved);
  EXPECT_EQ(allocations_during([&] { solver.solve(mpc.problem, guess, res); }), 0);
  EXPECT_EQ(res.status, Status::solved);
}

TEST_F(DenseSolverNoAllocation, RateLimitedHotStartsUnderNoiseAllocateNothing) {
  // Noisy gradients on the MPC-like QP: hot starts with many working-set changes, through the
  // partial gradient updates, per-chain re-cuts and factor edits a noisy MPC step takes.
  test::MpcLikeQp mpc = test::mpc_like_qp(9);
  ASSERT_TRUE(RateLimitedSolver::has_rate_structure(mpc.problem, 8));
  RateLimitedSolver solver(20, 8);
  Result res;
  ASSERT_EQ(solver.solve(mpc.problem, res), Status::solved);
  const VectorX g0 = mpc.problem.g;
  test::Rng rng(19);
  int changes = 0;
  for (int k = 0; k < 10; ++k) {
    mpc.problem.g = g0 + 0.2 * g0.lpNorm<Eigen::Infinity>() * rng.normal_vector(160);
    EXPECT_EQ(allocations_during([&] { solver.solve_shifted(mpc.problem, res, 0); }), 0) << k;
    EXPECT_EQ(res.status, Status::solved) << k;
    changes += res.iterations;
  }
  EXPECT_GT(changes, 50) << "the sequence should change many constraints";
}

TEST_F(DenseSolverNoAllocation, TensionSolvesAllocateNothing) {
  const test::TensionQp t = test::tension_qp(2, true);
  DenseSolver exact(8, 0, 6), fallback(8, 0, 0);
  Result a, b;
  exact.solve(t.exact, a);
  fallback.solve(t.fallback, b);
  EXPECT_EQ(allocations_during([&] {
              exact.solve(t.exact, a);
              fallback.solve(t.fallback, b);
            }),
            0);
  EXPECT_TRUE(a.solved());
  EXPECT_TRUE(b.solved());
}

TEST_F(DenseSolverNoAllocation, InfeasibleAndFailedSolvesAllocateNothing) {
  test::PlantedOptions o;
  o.n = 20;
  o.m = 30;
  o.p = 3;
  const auto planted = test::planted_qp(4, o);
  Problem pr = planted.problem;
  DenseSolver solver(20, 30, 3);
  Result res;
  solver.solve(pr, res);
  pr.lA(0) = pr.uA(0) + 1.0;
  pr.lA(0) = test::kInf;  // keep it a valid, infeasible problem: a·x ≥ huge
  pr.lA(0) = 1e6;
  pr.uA(0) = test::kInf;
  pr.lb.setConstant(-1.0);
  pr.ub.setConstant(1.0);
  EXPECT_EQ(allocations_during([&] { solver.solve(pr, res); }), 0);
  EXPECT_EQ(res.status, Status::infeasible);
  pr.H(0, 0) = -1.0;
  EXPECT_EQ(allocations_during([&] { solver.solve(pr, res); }), 0);
  EXPECT_EQ(res.status, Status::numerical_failure);
}

}  // namespace
}  // namespace cdpr::qp
