#include "cdpr/tension/tension_distribution.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <optional>
#include <random>
#include <vector>

#include "cdpr/core/error.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/qp/kkt.hpp"
#include "support/matrix_compare.hpp"
#include "support/paths.hpp"

namespace cdpr::tension {
namespace {

using model::PlatformPose;

struct Fixture {
  model::RobotModel robot = io::load_robot(test::example_robot());
  model::CableState cables = model::make_cable_state(robot);
  model::DynamicsTerms dyn;
  void at(const PoseVector& x) {
    const auto pose = PlatformPose::from_vector(x);
    model::compute_cable_state(robot, pose, cables);
    model::compute_mass_and_gravity(robot, pose, dyn);
  }
};

//! Basis of the null space of W (m × (m − 6)).
MatrixX null_space(const Matrix6X& W) {
  Eigen::JacobiSVD<MatrixX> svd(W, Eigen::ComputeFullV);
  return svd.matrixV().rightCols(W.cols() - 6);
}

//! Largest step along d from tau that stays within [lo, hi].
double max_step(const VectorX& tau, const VectorX& d, const VectorX& lo, const VectorX& hi) {
  double s = 1e300;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    if (d[i] > 1e-15) s = std::min(s, (hi[i] - tau[i]) / d[i]);
    if (d[i] < -1e-15) s = std::min(s, (lo[i] - tau[i]) / d[i]);
  }
  return s;
}

TEST(TensionDistribution, StaticTensionsHoldThePlatformWithinLimits) {
  Fixture fx;
  TensionDistributor dist(fx.robot);
  VectorX tau;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> px(1.0, 3.0), py(-3.0, 3.0), pz(3.0, 8.0), ang(-0.1, 0.1);
  int exact = 0;
  for (int i = 0; i < 200; ++i) {
    PoseVector x;
    x << px(rng), py(rng), pz(rng), ang(rng), ang(rng), ang(rng);
    fx.at(x);
    const TensionResult r = dist.solve(fx.cables.wrench_matrix, -fx.dyn.gravity_wrench, tau);
    EXPECT_TRUE((tau.array() >= fx.robot.tension_min().array() - 1e-9).all());
    EXPECT_TRUE((tau.array() <= fx.robot.tension_max().array() + 1e-9).all());
    if (r.kind == TensionCase::exact) {
      ++exact;
      EXPECT_LT((fx.cables.wrench_matrix * tau + fx.dyn.gravity_wrench).norm(), 1e-6) << x.transpose();
      EXPECT_LT(r.wrench_error_norm, 1e-6);
    }
  }
  EXPECT_GT(exact, 150);  // the stand-in holds its platform over most of this box
}

//! Independent solver: enumerates every active set (each cable free, at τmin or at τmax) and keeps
//! the one whose equality-constrained min-norm answer satisfies all KKT conditions.
std::optional<VectorX> min_norm_by_enumeration(const Matrix6X& W, const Vector6& f, const VectorX& lo,
                                               const VectorX& hi) {
  const int m = static_cast<int>(W.cols());
  int combos = 1;
  for (int i = 0; i < m; ++i) combos *= 3;
  for (int code = 0; code < combos; ++code) {
    std::vector<int> state(static_cast<std::size_t>(m));
    int c = code, free_count = 0;
    VectorX tau = VectorX::Zero(m);
    for (int i = 0; i < m; ++i, c /= 3) {
      state[static_cast<std::size_t>(i)] = c % 3;  // 0 free, 1 at lo, 2 at hi
      if (c % 3 == 1) tau[i] = lo[i];
      if (c % 3 == 2) tau[i] = hi[i];
      free_count += (c % 3 == 0);
    }
    if (free_count < 6) continue;  // W_F must have full row rank for a unique answer
    MatrixX WF(6, free_count);
    for (int i = 0, k = 0; i < m; ++i)
      if (state[static_cast<std::size_t>(i)] == 0) WF.col(k++) = W.col(i);
    const Vector6 rhs = f - W * tau;
    const Eigen::LDLT<Matrix6> gram((WF * WF.transpose()).eval());
    if (gram.rcond() < 1e-12) continue;
    const Vector6 lambda = gram.solve(rhs);
    const VectorX tauF = WF.transpose() * lambda;  // min-norm on the free cables: τ_F = W_Fᵀλ
    for (int i = 0, k = 0; i < m; ++i)
      if (state[static_cast<std::size_t>(i)] == 0) tau[i] = tauF[k++];
    bool ok = (W * tau - f).norm() < 1e-6 * (1.0 + f.norm());
    // Stationarity: τ − Wᵀλ + μ = 0, μ_i ≤ 0 at lower bounds (pushes up), ≥ 0 at upper ones.
    const VectorX mu = W.transpose() * lambda - tau;
    for (int i = 0; i < m && ok; ++i) {
      const int st = state[static_cast<std::size_t>(i)];
      if (st == 0) ok = tau[i] >= lo[i] - 1e-9 && tau[i] <= hi[i] + 1e-9;
      if (st == 1) ok = mu[i] <= 1e-9 * (1.0 + std::abs(tau[i]));
      if (st == 2) ok = mu[i] >= -1e-9 * (1.0 + std::abs(tau[i]));
    }
    if (ok) return tau;
  }
  return std::nullopt;
}

TEST(TensionDistribution, EqualsExhaustiveActiveSetEnumeration) {
  Fixture fx;
  TensionDistributor dist(fx.robot);
  std::mt19937 rng(21);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> py(-4.0, 4.0), pz(2.0, 9.0), ang(-0.2, 0.2);
  VectorX tau;
  int compared = 0;
  for (int trial = 0; trial < 30; ++trial) {
    PoseVector x;
    x << 2.0 + n(rng) * 0.5, py(rng), pz(rng), ang(rng), ang(rng), ang(rng);
    fx.at(x);
    const Matrix6X& W = fx.cables.wrench_matrix;
    Vector6 f = -fx.dyn.gravity_wrench;
    for (int i = 0; i < 3; ++i) f[i] += 1500.0 * n(rng), f[i + 3] += 500.0 * n(rng);
    const TensionResult r = dist.solve(W, f, tau);
    const auto truth = min_norm_by_enumeration(W, f, fx.robot.tension_min(), fx.robot.tension_max());
    EXPECT_EQ(r.kind == TensionCase::exact, truth.has_value()) << x.transpose();
    if (r.kind == TensionCase::exact && truth) {
      EXPECT_TRUE(test::matrices_near(tau, *truth, 1e-6, true));
      ++compared;
    }
  }
  EXPECT_GT(compared, 15);
}

TEST(TensionDistribution, MinNormIsLocallyOptimalAgainstFeasibleNullSpaceMoves) {
  // Convex problem: no feasible direction may decrease ‖τ‖ (independent of the solver).
  Fixture fx;
  TensionDistributor dist(fx.robot);
  std::mt19937 rng(12);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> py(-4.0, 4.0), pz(2.0, 9.0);
  VectorX tau;
  for (int trial = 0; trial < 40; ++trial) {
    PoseVector x;
    x << 2.0, py(rng), pz(rng), 0.0, 0.0, 0.0;
    fx.at(x);
    const Matrix6X& W = fx.cables.wrench_matrix;
    Vector6 f = -fx.dyn.gravity_wrench;
    f.head<3>() += Vector3(n(rng), n(rng), n(rng)) * 2000.0;
    const TensionResult r = dist.solve(W, f, tau);
    if (r.kind != TensionCase::exact) continue;
    const MatrixX N = null_space(W);
    for (int k = 0; k < 200; ++k) {
      VectorX d = N * Eigen::Vector2d(n(rng), n(rng));
      d.normalize();
      const double s = std::min(1.0, max_step(tau, d, fx.robot.tension_min(), fx.robot.tension_max()));
      if (s < 1e-9) continue;
      EXPECT_GE((tau + s * d).norm(), tau.norm() - 1e-7);
    }
  }
}

TEST(TensionDistribution, InfeasibleWrenchGoesToTheFallbackWithinLimits) {
  Fixture fx;
  TensionSettings settings;
  settings.wrench_weights << 1, 1, 1, 10, 10, 10;
  TensionDistributor dist(fx.robot, settings);
  PoseVector x;
  x << 2.0, 0.0, 5.0, 0, 0, 0;
  fx.at(x);
  const Matrix6X& W = fx.cables.wrench_matrix;
  Vector6 f = -fx.dyn.gravity_wrench;
  f[2] += 2.0e5;  // far beyond what 8 × 14 kN can lift
  VectorX tau;
  const TensionResult r = dist.solve(W, f, tau);
  EXPECT_EQ(r.kind, TensionCase::fallback);
  EXPECT_TRUE((tau.array() >= fx.robot.tension_min().array() - 1e-9).all());
  EXPECT_TRUE((tau.array() <= fx.robot.tension_max().array() + 1e-9).all());
  EXPECT_GT(r.wrench_error_norm, 1e4);
  // Optimality of the weighted least-squares answer: no feasible move reduces ‖Wτ − f‖_P.
  const auto cost = [&](const VectorX& t) {
    const Vector6 e = W * t - f;
    return e.dot(settings.wrench_weights.asDiagonal() * e);
  };
  std::mt19937 rng(13);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    VectorX d(8);
    for (int i = 0; i < 8; ++i) d[i] = n(rng);
    d.normalize();
    const double s = std::min(10.0, max_step(tau, d, fx.robot.tension_min(), fx.robot.tension_max()));
    if (s < 1e-9) continue;
    EXPECT_GE(cost(tau + s * d), cost(tau) * (1.0 - 1e-9));
  }
}

TEST(TensionDistribution, RejectsWrongSizesAndBadWeights) {
  Fixture fx;
  TensionDistributor dist(fx.robot);
  VectorX tau;
  EXPECT_THROW(dist.solve(Matrix6X::Zero(6, 7), Vector6::Zero(), tau), ArgumentError);
  TensionSettings bad;
  bad.wrench_weights[3] = 0.0;
  EXPECT_THROW(TensionDistributor(fx.robot, bad), ArgumentError);
}

}  // namespace
}  // namespace cdpr::tension
