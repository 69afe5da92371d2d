// Cases with answers known in closed form or from an independent linear solve.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "cdpr/core/error.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/kkt.hpp"
#include "qp_problems.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::qp {
namespace {

using cdpr::test::matrices_near;
constexpr double kInfinityValue = std::numeric_limits<double>::infinity();

TEST(DenseSolverAnalytic, UnconstrainedIsTheNewtonPoint) {
  test::Rng rng(1);
  Problem pr = Problem::zeros(5);
  pr.H = test::random_spd(rng, 5, 1e3);
  pr.g = rng.normal_vector(5);
  DenseSolver solver(5, 0, 0);
  Result res;
  ASSERT_EQ(solver.solve(pr, res), Status::solved);
  const VectorX expected = -pr.H.llt().solve(pr.g);
  EXPECT_TRUE(matrices_near(res.x, expected, 1e-12, true));
  EXPECT_EQ(res.iterations, 0);
  EXPECT_NEAR(res.objective, 0.5 * pr.g.dot(expected), 1e-12 * std::abs(res.objective));
  EXPECT_LT(res.kkt.max_relative(), 1e-13);
  EXPECT_EQ(solver.active_set().size(), 0);
}

TEST(DenseSolverAnalytic, OneActiveBoundOnADiagonalProblem) {
  // min ½Σ h_i x_i² + g_i x_i with x_0 ≤ 1: the unconstrained x_0 = −g_0/h_0 = 3 is clipped
  // to 1 with multiplier y = −(h_0·1 + g_0) = 5 (upper side, y > 0); other x_i untouched.
  Problem pr = Problem::zeros(3);
  pr.H.diagonal() << 2.0, 4.0, 1.0;
  pr.g << -6.0, 4.0, 1.0;
  pr.ub(0) = 1.0;
  pr.lb(2) = -5.0;  // inactive
  DenseSolver solver(3, 0, 0);
  Result res;
  ASSERT_EQ(solver.solve(pr, res), Status::solved);
  EXPECT_TRUE(matrices_near(res.x, Vector3(1.0, -1.0, -1.0), 1e-14));
  EXPECT_TRUE(matrices_near(res.y_bounds, Vector3(4.0, 0.0, 0.0), 1e-14));
  EXPECT_EQ(solver.active_set().bounds(0), 1);
  EXPECT_EQ(solver.active_set().bounds(2), 0);
  EXPECT_EQ(res.iterations, 1);
  // The same bound from below (lower side, y < 0).
  pr.ub(0) = kInfinityValue;
  pr.lb(0) = 5.0;
  ASSERT_EQ(solver.solve(pr, res), Status::solved);
  EXPECT_NEAR(res.x(0), 5.0, 1e-14);
  EXPECT_NEAR(res.y_bounds(0), -(2.0 * 5.0 - 6.0), 1e-13);
  EXPECT_EQ(solver.active_set().bounds(0), -1);
}

TEST(DenseSolverAnalytic, EqualityOnlyMatchesTheKktLinearSystem) {
  test::Rng rng(7);
  const int n = 9, p = 4;
  Problem pr = Problem::zeros(n, 0, p);
  pr.H = test::random_spd(rng, n, 1e4);
  pr.g = rng.normal_vector(n);
  pr.Aeq = rng.normal_matrix(p, n);
  pr.beq = rng.normal_vector(p);
  // [H Aeqᵀ; Aeq 0][x; y] = [−g; beq] (y in the convention Hx + g + Aeqᵀy = 0).
  MatrixX K = MatrixX::Zero(n + p, n + p);
  K.topLeftCorner(n, n) = pr.H;
  K.topRightCorner(n, p) = pr.Aeq.transpose();
  K.bottomLeftCorner(p, n) = pr.Aeq;
  VectorX rhs(n + p);
  rhs << -pr.g, pr.beq;
  const VectorX sol = K.fullPivLu().solve(rhs);
  DenseSolver solver(n, 0, p);
  Result res;
  ASSERT_EQ(solver.solve(pr, res), Status::solved);
  EXPECT_TRUE(matrices_near(res.x, sol.head(n), 1e-10, true));
  EXPECT_TRUE(matrices_near(res.y_eq, sol.tail(p), 1e-9, true));
  EXPECT_LT(res.kkt.max_relative(), 1e-12);
}

TEST(DenseSolverAnalytic, TwoDimensionalProblemSolvedByHand) {
  // min ½(x² + y²) − 2x − 2y  s.t.  x + y ≤ 1,  0 ≤ x ≤ 0.25.
  // Unconstrained (2, 2). On x + y = 1: the projection of (2, 2) is (0.5, 0.5), but x ≤ 0.25,
  // so x = 0.25, y = 0.75. Stationarity: x − 2 + y_r + y_b = 0, y − 2 + y_r = 0 → y_r = 1.25,
  // y_b = 0.5 (both upper sides, positive).
  Problem pr = Problem::zeros(2, 1, 0);
  pr.H.setIdentity();
  pr.g << -2.0, -2.0;
  pr.A << 1.0, 1.0;
  pr.uA(0) = 1.0;
  pr.lb(0) = 0.0;
  pr.ub(0) = 0.25;
  DenseSolver solver(2, 1, 0);
  Result res;
  ASSERT_EQ(solver.solve(pr, res), Status::solved);
  EXPECT_NEAR(res.x(0), 0.25, 1e-15);
  EXPECT_NEAR(res.x(1), 0.75, 1e-15);
  EXPECT_NEAR(res.y_rows(0), 1.25, 1e-14);
  EXPECT_NEAR(res.y_bounds(0), 0.5, 1e-14);
  EXPECT_NEAR(res.y_bounds(1), 0.0, 0.0);
  EXPECT_NEAR(res.objective, 0.5 * (0.0625 + 0.5625) - 2.0, 1e-14);
  EXPECT_EQ(solver.active_set().rows(0), 1);
  EXPECT_EQ(solver.active_set().bounds(0), 1);
}

TEST(DenseSolverAnalytic, InfeasibleProblemsReportAStatus) {
  DenseSolver solver(2, 2, 1);
  Result res;
  Problem pr = Problem::zeros(2, 2, 1);
  pr.H.setIdentity();
  // x0 + x1 ≥ 3 and x0 + x1 ≤ 1 (two rows).
  pr.A << 1.0, 1.0, 1.0, 1.0;
  pr.lA(0) = 3.0;
  pr.uA(1) = 1.0;
  EXPECT_EQ(solver.solve(pr, res), Status::infeasible);
  // Rows fine, but the equality x0 − x1 = 10 against boxes |x| ≤ 1.
  pr.lA.setConstant(-kInfinityValue);
  pr.uA.setConstant(kInfinityValue);
  pr.Aeq << 1.0, -1.0;
  pr.beq << 10.0;
  pr.lb.setConstant(-1.0);
  pr.ub.setConstant(1.0);
  EXPECT_EQ(solver.solve(pr, res), Status::infeasible);
  // Crossed bounds are caught before any factorisation.
  pr.beq << 0.0;
  pr.lb(1) = 2.0;
  EXPECT_EQ(solver.solve(pr, res), Status::infeasible);
  pr.lb(1) = -1.0;
  pr.lA(0) = 1.0;
  pr.uA(0) = 0.0;
  EXPECT_EQ(solver.solve(pr, res), Status::infeasible);
  EXPECT_EQ(to_string(res.status), "infeasible");
}

TEST(DenseSolverAnalytic, InconsistentEqualitiesAreInfeasibleRedundantOnesAreNot) {
  Problem pr = Problem::zeros(3, 0, 2);
  pr.H.setIdentity();
  pr.g << 1.0, 2.0, 3.0;
  pr.Aeq << 1.0, 1.0, 0.0, 2.0, 2.0, 0.0;
  pr.beq << 1.0, 2.0;  // the second is twice the first: redundant
  DenseSolver solver(3, 0, 2);
  Result res;
  ASSERT_EQ(solver.solve(pr, res), Status::solved);
  EXPECT_NEAR(res.x(0) + res.x(1), 1.0, 1e-14);
  EXPECT_LT(res.kkt.max_relative(), 1e-13);
  pr.beq << 1.0, 3.0;  // now contradictory
  EXPECT_EQ(solver.solve(pr, res), Status::infeasible);
}

TEST(DenseSolverAnalytic, IndefiniteHessianIsANumericalFailureUnlessRegularised) {
  Problem pr = Problem::zeros(2);
  pr.H << 1.0, 0.0, 0.0, 0.0;  // singular
  pr.g << 1.0, 1.0;
  pr.lb.setConstant(-1.0);
  pr.ub.setConstant(1.0);
  DenseSolver solver(2, 0, 0);
  Result res;
  EXPECT_EQ(solver.solve(pr, res), Status::numerical_failure);
  pr.H(1, 1) = -1.0;  // indefinite
  EXPECT_EQ(solver.solve(pr, res), Status::numerical_failure);
  // Singular but regularised: min ½x₀² + ½ρx₁² + x₀ + x₁ → x₀ = −1, x₁ = −1/ρ clipped to −1.
  pr.H(1, 1) = 0.0;
  solver.settings().regularization = 1e-8;
  ASSERT_EQ(solver.solve(pr, res), Status::solved);
  EXPECT_NEAR(res.x(0), -1.0 / (1.0 + 1e-8), 1e-12);
  EXPECT_NEAR(res.x(1), -1.0, 1e-15);
  EXPECT_EQ(solver.active_set().bounds(1), -1);
}

TEST(DenseSolverAnalytic, IterationLimitIsAStatus) {
  test::PlantedOptions o;
  o.n = 20;
  o.m = 20;
  o.p = 0;
  o.active_fraction = 0.8;
  const auto planted = test::planted_qp(3, o);
  Settings s;
  s.max_iterations = 2;
  DenseSolver solver(o.n, o.m, 0, s);
  Result res;
  EXPECT_EQ(solver.solve(planted.problem, res), Status::iteration_limit);
  EXPECT_LE(res.iterations, 2);
  EXPECT_EQ(res.x.size(), o.n);
}

TEST(DenseSolverAnalytic, SizeMismatchThrows) {
  DenseSolver solver(3, 1, 0);
  Result res;
  EXPECT_THROW(solver.solve(Problem::zeros(4, 1, 0), res), ArgumentError);
  EXPECT_THROW(solver.solve(Problem::zeros(3, 2, 0), res), ArgumentError);
  EXPECT_THROW(solver.solve(Problem::zeros(3, 1, 1), res), ArgumentError);
  Problem bad = Problem::zeros(3, 1, 0);
  bad.H.setIdentity();
  bad.g(1) = std::nan("");
  EXPECT_THROW(solver.solve(bad, res), ArgumentError);
  ActiveSet wrong;
  wrong.bounds = Eigen::VectorXi::Zero(2);
  wrong.rows = Eigen::VectorXi::Zero(1);
  bad.g(1) = 0.0;
  EXPECT_THROW(solver.solve(bad, wrong, res), ArgumentError);
  EXPECT_THROW(DenseSolver(0, 0, 0), ArgumentError);
}

}  // namespace
}  // namespace cdpr::qp
