// The QP the MPC layer will solve: n = 160 (8 tensions × horizon 20), H = K_U + ΓᵀK_YΓ with
// entries over many decades, 320 tension bounds and 160 two-sided rate rows. Solved after a
// disturbance (many active constraints) and along a receding-horizon run with warm starts.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <string>

#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/kkt.hpp"
#include "qp_problems.hpp"

namespace cdpr::qp {
namespace {

TEST(DenseSolverMpcLike, DisturbanceStepIsSolvedAccurately) {
  for (unsigned seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    // Half the seeds use a light platform and heavier pose weight: H then spans ~10 decades.
    test::MpcLikeOptions o;
    if (seed % 2 == 0) {
      o.mass = 2.0;
      o.weight_pose = 6e12;
    }
    const test::MpcLikeQp mpc = test::mpc_like_qp(seed, o);
    const Problem& pr = mpc.problem;
    ASSERT_EQ(pr.num_variables(), 160);
    ASSERT_EQ(pr.num_rows(), 160);
    const Eigen::SelfAdjointEigenSolver<MatrixX> eig(pr.H);
    const double condition = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
    EXPECT_GT(condition, seed % 2 == 0 ? 1e7 : 1e3);  // badly scaled, as the real MPC
    DenseSolver solver(160, 160, 0);
    Result res;
    ASSERT_EQ(solver.solve(pr, res), Status::solved);
    const KktCertificate c = kkt_certificate(pr, res);
    EXPECT_LT(c.max_relative(), 1e-9) << "stationarity " << c.stationarity << " primal "
                                      << c.primal_residual << " compl " << c.complementarity;
    // Many constraints bind after the disturbance.
    EXPECT_GT(solver.active_set().size(), 40);
    std::printf("seed %u: cond(H) %.2e, %d active, %d iterations, %.0f us, KKT %.1e\n", seed,
                condition, solver.active_set().size(), res.iterations, res.solve_time_us,
                c.max_relative());
  }
}

TEST(DenseSolverMpcLike, RecedingHorizonWarmStartKeepsTheOptimumWithFewerIterations) {
  test::MpcLikeQp mpc = test::mpc_like_qp(11);
  DenseSolver cold(160, 160, 0), warm(160, 160, 0);
  Result rc, rw;
  ActiveSet guess;
  int cold_total = 0, warm_total = 0;
  for (int step = 0; step < 30; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    ASSERT_EQ(cold.solve(mpc.problem, rc), Status::solved);
    if (step == 0) {
      ASSERT_EQ(warm.solve(mpc.problem, rw), Status::solved);
    } else {
      ASSERT_EQ(warm.solve(mpc.problem, guess, rw), Status::solved);
      cold_total += rc.iterations;
      warm_total += rw.iterations;
    }
    EXPECT_LT(kkt_certificate(mpc.problem, rw).max_relative(), 1e-9);
    EXPECT_LT((rw.x - rc.x).lpNorm<Eigen::Infinity>(), 1e-6 * rc.x.lpNorm<Eigen::Infinity>());
    EXPECT_NEAR(rw.objective, rc.objective, 1e-9 * std::abs(rc.objective) + 1e-9);
    // Shift the active set by one stage for the next step (the last stage repeats).
    const ActiveSet& last = warm.active_set();
    guess = last;
    for (int k = 0; k + 1 < 20; ++k) {
      guess.bounds.segment(8 * k, 8) = last.bounds.segment(8 * (k + 1), 8);
      guess.rows.segment(8 * k, 8) = last.rows.segment(8 * (k + 1), 8);
    }
    test::advance_mpc(mpc, rw.x);
  }
  std::printf("29 receding-horizon steps: %d iterations cold, %d warm\n", cold_total, warm_total);
  EXPECT_LT(warm_total, cold_total);
}

}  // namespace
}  // namespace cdpr::qp
