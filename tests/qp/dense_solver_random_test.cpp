// Seeded random sweeps: planted optima (x* known by construction), degenerate problems and
// infeasible ones. Every answer is checked by the independent KKT certificate.
#include <gtest/gtest.h>

#include <string>

#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/kkt.hpp"
#include "qp_problems.hpp"

namespace cdpr::qp {
namespace {

constexpr double kCertificateTolerance = 1e-9;

::testing::AssertionResult certified(const Problem& pr, const Result& res) {
  if (res.status != Status::solved)
    return ::testing::AssertionFailure() << "status " << to_string(res.status);
  const KktCertificate c = kkt_certificate(pr, res);  // recomputed, not the solver's copy
  if (!(c.max_relative() <= kCertificateTolerance))
    return ::testing::AssertionFailure()
           << "KKT relative " << c.max_relative() << " (stationarity " << c.stationarity
           << ", primal " << c.primal_residual << ", dual " << c.dual_residual
           << ", complementarity " << c.complementarity << ", scales " << c.scale_primal << ", "
           << c.scale_dual << ")";
  return ::testing::AssertionSuccess();
}

double relative_x_error(const VectorX& x, const VectorX& x_star) {
  return (x - x_star).lpNorm<Eigen::Infinity>() / std::max(1.0, x_star.lpNorm<Eigen::Infinity>());
}

struct Sweep {
  const char* name;
  test::PlantedOptions options;
};

TEST(DenseSolverRandom, PlantedOptimaAreFoundAndCertified) {
  std::vector<Sweep> sweeps;
  {
    test::PlantedOptions o;
    sweeps.push_back({"bounds only", o});
    sweeps.back().options.m = 0;
    sweeps.back().options.p = 0;
  }
  {
    test::PlantedOptions o;
    o.n = 15;
    o.m = 10;
    o.p = 3;
    sweeps.push_back({"bounds, rows, equalities", o});
  }
  {
    test::PlantedOptions o;
    o.n = 30;
    o.m = 40;
    o.p = 5;
    o.active_fraction = 0.35;
    o.condition = 1e6;
    sweeps.push_back({"ill-conditioned, more rows than variables", o});
  }
  {
    test::PlantedOptions o;
    o.n = 12;
    o.m = 8;
    o.p = 2;
    o.zero_multiplier_fraction = 0.5;
    sweeps.push_back({"active with zero multiplier", o});
  }
  {
    test::PlantedOptions o;
    o.n = 12;
    o.m = 6;
    o.p = 3;
    o.duplicate_rows = 4;
    o.redundant_equalities = 2;
    sweeps.push_back({"duplicate rows and redundant equalities", o});
  }
  int solved = 0;
  for (const Sweep& sweep : sweeps) {
    for (unsigned seed = 1; seed <= 40; ++seed) {
      SCOPED_TRACE(std::string(sweep.name) + ", seed " + std::to_string(seed));
      const auto planted = test::planted_qp(seed, sweep.options);
      const Problem& pr = planted.problem;
      DenseSolver solver(pr.num_variables(), pr.num_rows(), pr.num_equalities());
      Result res;
      solver.solve(pr, res);
      ASSERT_TRUE(certified(pr, res));
      // Strict convexity makes x* unique; its accuracy is bounded by the conditioning.
      EXPECT_LT(relative_x_error(res.x, planted.x_star), 1e-13 * sweep.options.condition + 1e-12);
      EXPECT_NEAR(res.kkt.max_relative(), kkt_certificate(pr, res).max_relative(), 1e-15);
      ++solved;
    }
  }
  EXPECT_EQ(solved, 200);
}

TEST(DenseSolverRandom, RandomFeasibleProblemsAreCertified) {
  for (unsigned seed = 1; seed <= 60; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    test::RandomOptions o;
    o.n = 5 + static_cast<int>(seed % 25);
    o.m = static_cast<int>(seed % 17) * 2;
    o.p = static_cast<int>(seed % 4);
    o.condition = seed % 3 == 0 ? 1e8 : 1e2;
    o.gradient_scale = seed % 2 == 0 ? 100.0 : 3.0;
    const Problem pr = test::random_qp(seed, o);
    DenseSolver solver(o.n, o.m, o.p);
    Result res;
    solver.solve(pr, res);
    EXPECT_TRUE(certified(pr, res));
  }
}

TEST(DenseSolverRandom, ParallelRowsWithTighterBoundsSwapTheActiveRow) {
  // Row 1 is row 0 scaled by 3 with a slightly tighter bound: the solver first activates the
  // most violated one, and when the other turns out tighter it must drop and exchange.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    test::Rng rng(seed);
    const int n = 6;
    Problem pr = Problem::zeros(n, 3, 0);
    pr.H = test::random_spd(rng, n, 10.0);
    pr.g = 10.0 * rng.normal_vector(n);
    pr.A.row(0) = rng.normal_matrix(1, n);
    pr.A.row(1) = 3.0 * pr.A.row(0);
    pr.A.row(2) = -pr.A.row(0);  // opposite normal: a second way to write the same bound
    const double unconstrained = pr.A.row(0).dot(-pr.H.llt().solve(pr.g));
    pr.uA(0) = unconstrained - 1.0;
    pr.uA(1) = 3.0 * (unconstrained - 1.0 - 0.1 * rng.uniform());
    pr.lA(2) = -(unconstrained - 1.0);
    DenseSolver solver(n, 3, 0);
    Result res;
    solver.solve(pr, res);
    ASSERT_TRUE(certified(pr, res));
    EXPECT_NEAR(pr.A.row(1).dot(res.x), pr.uA(1), 1e-10 * std::abs(pr.uA(1)) + 1e-12);
  }
}

TEST(DenseSolverRandom, InfeasibleProblemsAreDetected) {
  int detected = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    test::RandomOptions o;
    o.n = 8 + static_cast<int>(seed % 10);
    o.m = 6;
    o.p = 2;
    Problem pr = test::random_qp(seed, o);
    test::Rng rng(seed + 1000);
    switch (seed % 4) {
      case 0: {  // a row that contradicts the box: a·x ≥ Σ|a_j|·max(|lb|,|ub|) + 1
        pr.lb.setConstant(-1.0);
        pr.ub.setConstant(1.0);
        pr.Aeq.setZero();
        pr.beq.setZero();
        pr.lA(0) = pr.A.row(0).cwiseAbs().sum() + 1.0;
        pr.uA(0) = kInfinity * 10.0;
        break;
      }
      case 1: {  // two rows asking a·x ≥ 1 and a·x ≤ −1 (written with different scalings)
        pr.A.row(1) = -2.0 * pr.A.row(0);
        pr.lA(0) = 1.0;
        pr.uA(0) = test::kInf;
        pr.lA(1) = 2.0;
        pr.uA(1) = test::kInf;
        break;
      }
      case 2: {  // equalities inconsistent with each other (same normal, different value)
        pr.Aeq.row(1) = pr.Aeq.row(0);
        pr.beq(1) = pr.beq(0) + 1.0;
        break;
      }
      default: {  // three rows whose sum contradicts: a, b, −(a+b) all ≥ 1
        pr.A.row(2) = -(pr.A.row(0) + pr.A.row(1));
        pr.lA.head(3).setConstant(1.0);
        pr.uA.head(3).setConstant(test::kInf);
        break;
      }
    }
    DenseSolver solver(o.n, o.m, o.p);
    Result res;
    EXPECT_EQ(solver.solve(pr, res), Status::infeasible);
    detected += res.status == Status::infeasible;
  }
  EXPECT_EQ(detected, 40);
}

TEST(DenseSolverRandom, TensionDistributionProblemsAreCertified) {
  for (unsigned seed = 1; seed <= 50; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const test::TensionQp t = test::tension_qp(seed, true);
    DenseSolver exact(8, 0, 6), fallback(8, 0, 0);
    Result res;
    exact.solve(t.exact, res);
    EXPECT_TRUE(certified(t.exact, res));
    EXPECT_LT((t.exact.Aeq * res.x - t.exact.beq).lpNorm<Eigen::Infinity>(),
              1e-9 * t.exact.beq.lpNorm<Eigen::Infinity>());
    // Unreachable wrench: the exact QP is infeasible, the fallback (ill-conditioned H, two
    // eigenvalues ~1e-9 of the others) still gives a certified answer.
    const test::TensionQp far = test::tension_qp(seed, false);
    EXPECT_EQ(exact.solve(far.exact, res), Status::infeasible);
    fallback.solve(far.fallback, res);
    EXPECT_TRUE(certified(far.fallback, res));
  }
}

}  // namespace
}  // namespace cdpr::qp
