#pragma once
//! Test problem generators for the QP layer (shared by the tests and bench/qp_bench.cpp).
//!
//! - planted_qp: a strictly convex QP built around a chosen optimum (x*, y*) — the KKT
//!   conditions are imposed by construction (g = −Hx* − y_b − Aᵀy_r − Aeqᵀy_e), so x* is the
//!   unique minimiser and the solver's x can be compared to it. Options add degeneracy.
//! - random_qp: a feasible strictly convex QP with an unknown optimum (checked by KKT / Ipopt).
//! - mpc_like_qp: the condensed tension MPC of a random stable LTI system (12 states, 8 inputs,
//!   horizon 20): n = 160, tension bounds and rate rows, weights as in the paper.
//! - tension_qp: the n = 8 tension distribution (H = I, Wτ = f, bounds) and its fallback.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "cdpr/qp/problem.hpp"

namespace cdpr::qp::test {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

class Rng {
 public:
  explicit Rng(unsigned seed) : engine_(seed) {}
  double normal() { return normal_(engine_); }
  double uniform(double lo = 0.0, double hi = 1.0) { return lo + (hi - lo) * uniform_(engine_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }
  bool chance(double probability) { return uniform() < probability; }
  MatrixX normal_matrix(Eigen::Index rows, Eigen::Index cols) {
    MatrixX M(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) M(i, j) = normal();
    return M;
  }
  VectorX normal_vector(Eigen::Index size) { return normal_matrix(size, 1); }

 private:
  std::mt19937 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

//! SPD matrix with eigenvalues log-uniform in [1, condition] (random eigenvectors), times scale.
inline MatrixX random_spd(Rng& rng, int n, double condition, double scale = 1.0) {
  const MatrixX Q = rng.normal_matrix(n, n).householderQr().householderQ();
  VectorX eig(n);
  for (int i = 0; i < n; ++i) eig(i) = scale * std::pow(condition, rng.uniform());
  MatrixX H = Q * eig.asDiagonal() * Q.transpose();
  return 0.5 * (H + H.transpose());
}

struct PlantedOptions {
  int n = 10, m = 6, p = 2;
  double condition = 1e3;
  double active_fraction = 0.5;           //!< chance that a bound/row is active at x*
  double zero_multiplier_fraction = 0.0;  //!< chance that an active constraint has y = 0
  int duplicate_rows = 0;                 //!< extra rows copied (scaled) from active rows
  int redundant_equalities = 0;           //!< extra equalities that are combinations of others
  double infinite_fraction = 0.2;         //!< chance that an inactive side is absent (±inf)
};

struct PlantedQp {
  Problem problem;
  VectorX x_star;  //!< the unique minimiser
};

//! A QP whose optimum x* is planted: active sides sit exactly at x*, multipliers have the
//! right sign (or are zero), inactive sides have slack, and g closes stationarity.
inline PlantedQp planted_qp(unsigned seed, const PlantedOptions& o) {
  Rng rng(seed);
  const int m = o.m + o.duplicate_rows, p = o.p + o.redundant_equalities;
  PlantedQp out;
  Problem& pr = out.problem;
  pr = Problem::zeros(o.n, m, p);
  pr.H = random_spd(rng, o.n, o.condition);
  out.x_star = rng.normal_vector(o.n) * 3.0;
  const VectorX& xs = out.x_star;
  VectorX yb = VectorX::Zero(o.n), yr = VectorX::Zero(m), ye = VectorX::Zero(p);

  // Sets lo/hi around value: one side active (with multiplier) or both inactive.
  const auto place = [&](double value, double& lo, double& hi, double& y) {
    if (rng.chance(o.active_fraction)) {
      const bool upper = rng.chance(0.5);
      const double mult = rng.chance(o.zero_multiplier_fraction) ? 0.0 : rng.uniform(0.1, 3.0);
      if (upper) {
        hi = value;
        lo = rng.chance(o.infinite_fraction) ? -kInf : value - rng.uniform(0.5, 3.0);
        y = mult;
      } else {
        lo = value;
        hi = rng.chance(o.infinite_fraction) ? kInf : value + rng.uniform(0.5, 3.0);
        y = -mult;
      }
    } else {
      lo = rng.chance(o.infinite_fraction) ? -kInf : value - rng.uniform(0.2, 3.0);
      hi = rng.chance(o.infinite_fraction) ? kInf : value + rng.uniform(0.2, 3.0);
      y = 0.0;
    }
  };
  for (int i = 0; i < o.n; ++i) place(xs(i), pr.lb(i), pr.ub(i), yb(i));
  if (o.m > 0) pr.A.topRows(o.m) = rng.normal_matrix(o.m, o.n);
  for (int i = 0; i < o.m; ++i) place(pr.A.row(i).dot(xs), pr.lA(i), pr.uA(i), yr(i));
  // Duplicates: a positive multiple of an earlier row with the same (scaled) bounds, no
  // multiplier of its own — the constraint is then doubly active.
  for (int k = 0; k < o.duplicate_rows; ++k) {
    const int src = o.m > 0 ? rng.integer(0, o.m - 1) : 0;
    const int i = o.m + k;
    const double scale = rng.uniform(0.5, 2.0);
    pr.A.row(i) = scale * pr.A.row(src);
    pr.lA(i) = std::isfinite(pr.lA(src)) ? scale * pr.lA(src) : -kInf;
    pr.uA(i) = std::isfinite(pr.uA(src)) ? scale * pr.uA(src) : kInf;
  }
  if (o.p > 0) pr.Aeq.topRows(o.p) = rng.normal_matrix(o.p, o.n);
  for (int k = 0; k < o.redundant_equalities; ++k)
    pr.Aeq.row(o.p + k) = rng.normal_matrix(1, o.p) * pr.Aeq.topRows(o.p);
  pr.beq = pr.Aeq * xs;
  ye.head(o.p) = rng.normal_vector(o.p);
  pr.g = -(pr.H * xs + yb + pr.A.transpose() * yr + pr.Aeq.transpose() * ye);
  return out;
}

struct RandomOptions {
  int n = 10, m = 8, p = 2;
  double condition = 1e2;
  double gradient_scale = 10.0;  //!< large g pushes the optimum onto many constraints
};

//! Feasible strictly convex QP: bounds and rows bracket a random feasible point.
inline Problem random_qp(unsigned seed, const RandomOptions& o) {
  Rng rng(seed);
  Problem pr = Problem::zeros(o.n, o.m, o.p);
  pr.H = random_spd(rng, o.n, o.condition);
  pr.g = o.gradient_scale * rng.normal_vector(o.n);
  const VectorX x_feasible = rng.normal_vector(o.n);
  for (int i = 0; i < o.n; ++i) {
    if (rng.chance(0.8)) pr.lb(i) = x_feasible(i) - rng.uniform(0.1, 2.0);
    if (rng.chance(0.8)) pr.ub(i) = x_feasible(i) + rng.uniform(0.1, 2.0);
  }
  pr.A = rng.normal_matrix(o.m, o.n);
  const VectorX Ax = pr.A * x_feasible;
  for (int i = 0; i < o.m; ++i) {
    if (rng.chance(0.7)) pr.lA(i) = Ax(i) - rng.uniform(0.1, 2.0);
    if (rng.chance(0.7)) pr.uA(i) = Ax(i) + rng.uniform(0.1, 2.0);
  }
  pr.Aeq = rng.normal_matrix(o.p, o.n);
  pr.beq = pr.Aeq * x_feasible;
  return pr;
}

//! exp(M) by scaling and squaring of a Taylor series (M small and dense here).
inline MatrixX matrix_exponential(const MatrixX& M) {
  const double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  const int squarings = std::max(0, static_cast<int>(std::ceil(std::log2(norm + 1e-300))) + 4);
  const MatrixX S = M / std::pow(2.0, squarings);
  MatrixX E = MatrixX::Identity(M.rows(), M.cols()), term = E;
  for (int k = 1; k <= 18; ++k) {
    term = term * S / static_cast<double>(k);
    E += term;
  }
  for (int k = 0; k < squarings; ++k) E = E * E;
  return E;
}

struct MpcLikeOptions {
  int horizon = 20;
  double dt = 1e-3;                                   //!< s, control period
  double weight_pose = 6.0e9;                         //!< K_Y on pose errors
  double weight_velocity = 1e-2;                      //!< K_Y on velocity errors
  double weight_tension = 2.0e-5;                     //!< K_U
  double tension_min = 100.0, tension_max = 14000.0;  //!< N
  double max_step = 800.0;                            //!< N per step
  double disturbance = 0.02;                          //!< m (and rad), initial pose error
  double mass = 100.0;  //!< kg, platform mass (lighter: stronger, worse-scaled H)
};

struct MpcLikeQp {
  Problem problem;
  MatrixX Ad, Bd;        //!< discrete model x⁺ = Ad x + Bd τ + c
  VectorX c, x0;         //!< affine term (gravity) and initial state
  VectorX tension_hold;  //!< τ that holds the platform at rest (the previous tension)
};

//! Condensed tension MPC of a random stable 12-state, 8-input LTI model (a cable robot stand-in:
//! pose and twist of a 100 kg platform on random springs/dampers, gravity balanced by the
//! cables). Decision variables U = [τ_0; …; τ_{N−1}] (N), tensions in [τ_min, τ_max] as bounds,
//! rate rows |τ_k − τ_{k−1}| ≤ max_step with τ_{−1} the holding tension.
inline MpcLikeQp mpc_like_qp(unsigned seed, const MpcLikeOptions& o = {}) {
  constexpr int nx = 12, nu = 8;
  Rng rng(seed);
  const double mass = o.mass;
  const MatrixX K = random_spd(rng, 6, 100.0, 1.0) * 10.0;  // 1/s²
  const MatrixX D = random_spd(rng, 6, 20.0, 1.0) * 2.0;    // 1/s
  MatrixX W = rng.normal_matrix(6, nu);
  VectorX tension_hold(nu);
  for (int i = 0; i < nu; ++i) tension_hold(i) = rng.uniform(2000.0, 4000.0);
  MatrixX Ac = MatrixX::Zero(nx + nu + 1, nx + nu + 1);  // augmented [x; τ; 1]
  Ac.block(0, 6, 6, 6).setIdentity();
  Ac.block(6, 0, 6, 6) = -K;
  Ac.block(6, 6, 6, 6) = -D;
  Ac.block(6, nx, 6, nu) = W / mass;
  Ac.block(6, nx + nu, 6, 1) = -(W * tension_hold) / mass;  // gravity, balanced at rest
  const MatrixX E = matrix_exponential(Ac * o.dt);
  MpcLikeQp out;
  out.Ad = E.topLeftCorner(nx, nx);
  out.Bd = E.block(0, nx, nx, nu);
  out.c = E.block(0, nx + nu, nx, 1);
  out.tension_hold = tension_hold;
  out.x0 = VectorX::Zero(nx);
  for (int i = 0; i < 6; ++i) out.x0(i) = o.disturbance * rng.uniform(-1.0, 1.0);
  for (int i = 6; i < nx; ++i) out.x0(i) = 10.0 * o.disturbance * rng.uniform(-1.0, 1.0);

  const int N = o.horizon, n = N * nu;
  // X_k = Φ_k x0 + Σ_j Γ_kj τ_j + ψ_k, k = 1..N.
  MatrixX Gamma = MatrixX::Zero(N * nx, n);
  VectorX free = VectorX::Zero(N * nx);
  MatrixX Ak = MatrixX::Identity(nx, nx);
  VectorX xk = out.x0;
  for (int k = 0; k < N; ++k) {
    xk = out.Ad * xk + out.c;
    free.segment(k * nx, nx) = xk;
    for (int j = 0; j <= k; ++j) {
      // Γ_kj = Ad^{k−j} Bd
      if (j == k)
        Gamma.block(k * nx, j * nu, nx, nu) = out.Bd;
      else
        Gamma.block(k * nx, j * nu, nx, nu) = out.Ad * Gamma.block((k - 1) * nx, j * nu, nx, nu);
    }
  }
  VectorX qdiag(N * nx);
  for (int k = 0; k < N; ++k) {
    qdiag.segment(k * nx, 6).setConstant(o.weight_pose);
    qdiag.segment(k * nx + 6, 6).setConstant(o.weight_velocity);
  }
  Problem& pr = out.problem;
  pr = Problem::zeros(n, n, 0);
  pr.H = Gamma.transpose() * qdiag.asDiagonal() * Gamma;
  pr.H.diagonal().array() += o.weight_tension;
  pr.H = 0.5 * (pr.H + pr.H.transpose()).eval();
  pr.g = Gamma.transpose() * (qdiag.asDiagonal() * free);
  pr.lb.setConstant(o.tension_min);
  pr.ub.setConstant(o.tension_max);
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < nu; ++i) {
      const int row = k * nu + i;
      pr.A(row, row) = 1.0;
      if (k == 0) {
        pr.lA(row) = tension_hold(i) - o.max_step;
        pr.uA(row) = tension_hold(i) + o.max_step;
      } else {
        pr.A(row, row - nu) = -1.0;
        pr.lA(row) = -o.max_step;
        pr.uA(row) = o.max_step;
      }
    }
  return out;
}

//! The same MPC one step later: state advanced with the first move of `tensions`, the previous
//! tension replaced by it (what a receding-horizon controller solves next).
inline void advance_mpc(MpcLikeQp& mpc, const VectorX& tensions, const MpcLikeOptions& o = {}) {
  constexpr int nu = 8;
  const VectorX tau0 = tensions.head(nu);
  mpc.x0 = mpc.Ad * mpc.x0 + mpc.Bd * tau0 + mpc.c;
  const int N = o.horizon, nx = 12;
  // Rebuild g for the new x0 (H and A do not change for an LTI model).
  MatrixX Gamma = MatrixX::Zero(N * nx, N * nu);
  VectorX free = VectorX::Zero(N * nx);
  VectorX xk = mpc.x0;
  for (int k = 0; k < N; ++k) {
    xk = mpc.Ad * xk + mpc.c;
    free.segment(k * nx, nx) = xk;
    for (int j = 0; j <= k; ++j)
      Gamma.block(k * nx, j * nu, nx, nu) =
          j == k ? mpc.Bd : MatrixX(mpc.Ad * Gamma.block((k - 1) * nx, j * nu, nx, nu));
  }
  VectorX qdiag(N * nx);
  for (int k = 0; k < N; ++k) {
    qdiag.segment(k * nx, 6).setConstant(o.weight_pose);
    qdiag.segment(k * nx + 6, 6).setConstant(o.weight_velocity);
  }
  mpc.problem.g = Gamma.transpose() * (qdiag.asDiagonal() * free);
  for (int i = 0; i < nu; ++i) {
    mpc.problem.lA(i) = tau0(i) - o.max_step;
    mpc.problem.uA(i) = tau0(i) + o.max_step;
  }
}

struct TensionQp {
  Problem exact;     //!< min ½‖τ‖² s.t. Wτ = f, τ_min ≤ τ ≤ τ_max
  Problem fallback;  //!< min ½‖Wτ − f‖²_P + ½ε‖τ‖² s.t. bounds
};

//! Tension distribution of a random 8-cable, 6-DOF robot: W has unit-vector force columns and
//! moment rows of lever ~1 m; f is the wrench of a feasible tension set, or (reachable=false) an
//! unreachable wrench for the fallback.
inline TensionQp tension_qp(unsigned seed, bool reachable = true) {
  Rng rng(seed);
  constexpr int nc = 8;
  Matrix6X W(6, nc);
  for (int i = 0; i < nc; ++i) {
    Vector3 u(rng.normal(), rng.normal(), rng.normal());
    u.normalize();
    const Vector3 arm(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    W.col(i).head<3>() = u;
    W.col(i).tail<3>() = arm.cross(u);
  }
  VectorX tau(nc);
  for (int i = 0; i < nc; ++i) tau(i) = rng.uniform(500.0, 9000.0);
  Vector6 f = W * tau;
  if (!reachable) f *= 40.0;
  TensionQp out;
  out.exact = Problem::zeros(nc, 0, 6);
  out.exact.H.setIdentity();
  out.exact.lb.setConstant(100.0);
  out.exact.ub.setConstant(14000.0);
  out.exact.Aeq = W;
  out.exact.beq = f;
  out.fallback = Problem::zeros(nc, 0, 0);
  Vector6 P;
  P << 1.0, 1.0, 1.0, 10.0, 10.0, 10.0;
  out.fallback.H = W.transpose() * P.asDiagonal() * W;
  out.fallback.H = 0.5 * (out.fallback.H + out.fallback.H.transpose()).eval();
  const double eps = 1e-9 * out.fallback.H.trace() / nc;
  out.fallback.H.diagonal().array() += eps;
  out.fallback.g = -(W.transpose() * (P.asDiagonal() * f));
  out.fallback.lb.setConstant(100.0);
  out.fallback.ub.setConstant(14000.0);
  return out;
}

}  // namespace cdpr::qp::test
