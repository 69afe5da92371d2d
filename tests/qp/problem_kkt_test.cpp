// Problem construction/validation and the solver-independent KKT certificate.
#include <gtest/gtest.h>

#include <cmath>

#include "cdpr/core/error.hpp"
#include "cdpr/qp/kkt.hpp"
#include "qp_problems.hpp"

namespace cdpr::qp {
namespace {

TEST(QpProblem, ZerosHasTheSizesAndNoBounds) {
  const Problem p = Problem::zeros(4, 3, 2);
  EXPECT_EQ(p.num_variables(), 4);
  EXPECT_EQ(p.num_rows(), 3);
  EXPECT_EQ(p.num_equalities(), 2);
  EXPECT_EQ(p.A.cols(), 4);
  EXPECT_FALSE(is_bound(p.lb(0)));
  EXPECT_FALSE(is_bound(p.uA(2)));
  EXPECT_FALSE(is_bound(1e30));
  EXPECT_TRUE(is_bound(-14000.0));
  EXPECT_NO_THROW(p.validate());
}

TEST(QpProblem, ValidateRejectsBadSizesAndValues) {
  Problem p = Problem::zeros(3, 2, 1);
  p.H.resize(3, 2);
  EXPECT_THROW(p.validate(), ArgumentError);
  p = Problem::zeros(3, 2, 1);
  p.lA.resize(1);
  EXPECT_THROW(p.validate(), ArgumentError);
  p = Problem::zeros(3, 2, 1);
  p.Aeq.resize(1, 2);
  EXPECT_THROW(p.validate(), ArgumentError);
  p = Problem::zeros(3, 2, 1);
  p.A(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(p.validate(), ArgumentError);
  p = Problem::zeros(3, 2, 1);
  p.lb(0) = std::nan("");
  EXPECT_THROW(p.validate(), ArgumentError);
  p = Problem::zeros(3, 2, 1);
  p.H(0, 1) = 1.0;  // not symmetric
  EXPECT_THROW(p.validate(), ArgumentError);
  EXPECT_THROW(Problem::zeros(-1), ArgumentError);
}

TEST(QpStatus, NamesAreStable) {
  EXPECT_EQ(to_string(Status::solved), "solved");
  EXPECT_EQ(to_string(Status::iteration_limit), "iteration_limit");
  EXPECT_EQ(to_string(Status::numerical_failure), "numerical_failure");
  EXPECT_EQ(to_string(Status::not_solved), "not_solved");
}

TEST(KktCertificate, MaxRelativeDividesByTheScales) {
  KktCertificate c;
  c.stationarity = 2.0;
  c.primal_residual = 1.0;
  c.complementarity = 30.0;
  c.scale_primal = 10.0;
  c.scale_dual = 4.0;
  EXPECT_DOUBLE_EQ(c.max_relative(), 0.75);  // complementarity 30/(10·4)
}

// 1-D: min ½x² − 3x s.t. x ≤ 1 → x = 1, y = 2 (upper side active, positive).
Problem one_dimensional() {
  Problem p = Problem::zeros(1, 1, 0);
  p.H(0, 0) = 1.0;
  p.g(0) = -3.0;
  p.ub(0) = 1.0;
  p.A(0, 0) = 2.0;  // 2x ≥ −10: inactive
  p.lA(0) = -10.0;
  return p;
}

TEST(KktCertificate, AcceptsTheOptimumAndMeasuresEachDefect) {
  const Problem p = one_dimensional();
  const VectorX none = VectorX::Zero(0);
  VectorX x(1), yb(1), yr(1);
  x << 1.0;
  yb << 2.0;
  yr << 0.0;
  KktCertificate c = kkt_certificate(p, x, yb, yr, none);
  EXPECT_EQ(c.max_relative(), 0.0);
  // Wrong sign: the lower side of the bound does not exist.
  yb << -2.0;
  c = kkt_certificate(p, x, yb, yr, none);
  EXPECT_DOUBLE_EQ(c.dual_residual, 2.0);
  EXPECT_DOUBLE_EQ(c.stationarity, 4.0);
  // Infeasible x = 1.5 with the right multiplier: violation 0.5 and complementarity 2·0.5.
  x << 1.5;
  yb << 1.5;
  c = kkt_certificate(p, x, yb, yr, none);
  EXPECT_DOUBLE_EQ(c.primal_residual, 0.5);
  EXPECT_DOUBLE_EQ(c.complementarity, 0.75);
  EXPECT_DOUBLE_EQ(c.stationarity, 0.0);
  // A multiplier on an inactive row: complementarity = |y|·distance = 0.5·12.
  x << 1.0;
  yb << 3.0;
  yr << -0.5;
  c = kkt_certificate(p, x, yb, yr, none);
  EXPECT_DOUBLE_EQ(c.complementarity, 6.0);
  EXPECT_DOUBLE_EQ(c.stationarity, 0.0);
  EXPECT_THROW(kkt_certificate(p, x, yb, none, none), ArgumentError);
}

TEST(KktCertificate, GivenProductsAreTheCertificatesOwn) {
  // The variant that takes H·x, A·x and Aᵀ·y from the caller agrees with the one that computes
  // them, and it does use the given H·x (a wrong one shows as a stationarity defect).
  const Problem p = one_dimensional();
  const VectorX none = VectorX::Zero(0);
  VectorX x(1), yb(1), yr(1);
  x << 1.5;
  yb << 1.5;
  yr << 0.5;  // stationarity 1.5 − 3 + 1.5 + 2·0.5 = 1
  const KktCertificate expected = kkt_certificate(p, x, yb, yr, none);
  KktWorkspace w;
  w.Hx = p.H * x;
  w.Ax = p.A * x;
  w.At_y = p.A.transpose() * yr;
  KktCertificate c = kkt_certificate_given_products(p, x, yb, yr, none, w);
  EXPECT_EQ(c.stationarity, expected.stationarity);
  EXPECT_EQ(c.primal_residual, expected.primal_residual);
  EXPECT_EQ(c.dual_residual, expected.dual_residual);
  EXPECT_EQ(c.complementarity, expected.complementarity);
  w.Hx(0) += 1.0;
  c = kkt_certificate_given_products(p, x, yb, yr, none, w);
  EXPECT_DOUBLE_EQ(c.stationarity, expected.stationarity + 1.0);
  w.Hx.resize(0);
  EXPECT_THROW(kkt_certificate_given_products(p, x, yb, yr, none, w), ArgumentError);
}

}  // namespace
}  // namespace cdpr::qp
