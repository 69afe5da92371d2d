// Goldfarb–Idnani dual active-set method (Math. Programming 27, 1983), written for cdpr.
//
// Notation. Every inequality is handled in "≥" form nᵀx ≥ b with n = −side·a and b = −side·bound,
// where side = −1 for the lower side (n = a, b = lower) and +1 for the upper side (n = −a,
// b = −upper); equalities use side = −1. The iterate is always dual feasible:
//   H x + g = Σ_active u_k n_k,   u_k ≥ 0 for inequalities,
// and primal feasibility is gained one violated constraint at a time.
//
// Factorisation. H = L Lᵀ, J = L⁻ᵀ Q with Q orthogonal, and Jᵀ N = [R; 0] for the matrix N of
// active normals (R upper triangular, q×q). Then, for a constraint normal n and d = Jᵀ n:
//   primal step direction  z = J₂ d₂   (J₂: the last n−q columns of J; zᵀn = ‖d₂‖²)
//   dual step direction    r = R⁻¹ d₁.
// A constraint enters with one Householder reflection of J₂ (cheaper than n−q Givens rotations
// and as stable; J₂ v is known from z, so the update is a single rank-1 correction) and leaves
// with Givens rotations that restore R to triangular form. Both cost O(n²) at most.
#include "cdpr/qp/dense_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cdpr/core/error.hpp"
#include "cdpr/qp/kkt.hpp"

namespace cdpr::qp {

int ActiveSet::size() const {
  return static_cast<int>((bounds.array() != 0).count() + (rows.array() != 0).count());
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A normal counts as dependent on the active normals when the part of Jᵀn outside their span is
// this small relative to the whole: the primal step along it would be pure rounding noise.
constexpr double kDependentTolerance = 1e-12;
// Cholesky pivots L_ii² below this fraction of H_ii mean that H is singular to working
// precision along that variable (all digits cancelled): reported as numerical_failure.
constexpr double kPivotTolerance = 1e-14;
// Entries of the dual direction r below this fraction of ‖r‖∞ are rounding noise, not a reason
// to drop a constraint (avoids zero-length drops that could cycle).
constexpr double kDualDirectionTolerance = 1e-14;
// General rows are stored sparse when at most this fraction of A is nonzero (rate rows of the
// MPC have two nonzeros each), so that their products cost O(nnz) instead of O(n).
constexpr double kSparseDensity = 0.25;
// Final refinements of (x, u) from the factors before giving up on a spurious violation.
constexpr int kMaxPolishes = 3;

}  // namespace

struct DenseSolver::Impl {
  int n = 0, m = 0, p = 0;
  Settings settings;

  // Factors and iterate.
  MatrixX L;  // Cholesky factor (lower triangle), overwritten copy of H + ρI
  MatrixX J;  // L⁻ᵀ Q
  MatrixX R;  // upper triangular, top-left q×q used
  VectorX x, d, z, r, u, v, w, Ax;
  int q = 0;     // number of active constraints (equalities first)
  int q_eq = 0;  // number of active equalities (never dropped)
  int iterations = 0;

  // Constraint data of the current problem. Ids: bounds 0..n−1, rows n..n+m−1, equalities after.
  const Problem* problem = nullptr;
  MatrixX At;    // n×m, Aᵀ (dense rows)
  MatrixX AeqT;  // n×p
  bool sparse_rows = false;
  Eigen::VectorXi row_begin, col_index;  // CSR of A when sparse_rows
  VectorX row_value;
  VectorX row_norm2, row_norm_inf;  // per general row
  VectorX eq_norm_inf;
  // ‖J₂ᵀn‖² per inequality (bounds then rows), kept current through every add and drop: the
  // squared length of its primal step direction in the H metric. The selection score
  // violation²/‖J₂ᵀn‖² is the dual objective gain of a full step on that constraint.
  VectorX step_norm2, step_norm2_floor;

  Eigen::VectorXi active;    // constraint id per active position
  Eigen::VectorXi side_of;   // per constraint: 0 inactive, −1 lower (or equality), +1 upper
  Eigen::VectorXi priority;  // per inequality: side suggested by the warm-start guess, or 0
  bool have_priority = false;
  ActiveSet active_set;
  KktWorkspace kkt_workspace;

  Impl(int n_, int m_, int p_, Settings s)
      : n(n_),
        m(m_),
        p(p_),
        settings(s),
        L(n_, n_),
        J(n_, n_),
        R(n_, n_),
        x(n_),
        d(n_),
        z(n_),
        r(n_),
        u(n_),
        v(n_),
        w(n_),
        Ax(m_),
        At(n_, m_),
        AeqT(n_, p_),
        row_begin(m_ + 1),
        col_index(static_cast<Eigen::Index>(m_) * n_),
        row_value(static_cast<Eigen::Index>(m_) * n_),
        row_norm2(m_),
        row_norm_inf(m_),
        eq_norm_inf(p_),
        step_norm2(n_ + m_),
        step_norm2_floor(n_ + m_),
        active(n_),
        side_of(n_ + m_ + p_),
        priority(n_ + m_) {
    active_set.bounds = Eigen::VectorXi::Zero(n_);
    active_set.rows = Eigen::VectorXi::Zero(m_);
    kkt_workspace.Hx.resize(n_);
    kkt_workspace.At_y.resize(n_);
    kkt_workspace.Aeqt_y.resize(n_);
    kkt_workspace.Ax.resize(m_);
    kkt_workspace.Aeq_x.resize(p_);
  }

  // ---- constraint access -------------------------------------------------------------------

  double lower(int c) const {
    return c < n ? problem->lb(c) : (c < n + m ? problem->lA(c - n) : problem->beq(c - n - m));
  }
  double upper(int c) const {
    return c < n ? problem->ub(c) : (c < n + m ? problem->uA(c - n) : problem->beq(c - n - m));
  }

  //! aᵀx for constraint c at the current x.
  double value(int c) const {
    if (c < n) return x(c);
    if (c < n + m) {
      const int i = c - n;
      if (!sparse_rows) return At.col(i).dot(x);
      double s = 0.0;
      for (int k = row_begin(i); k < row_begin(i + 1); ++k) s += row_value(k) * x(col_index(k));
      return s;
    }
    return AeqT.col(c - n - m).dot(x);
  }

  //! d = Jᵀ n for the normal n = −side·a of constraint c. Bounds cost O(n): a row of J.
  void normal_in_j(int c, int side) {
    const double sign = -static_cast<double>(side);
    if (c < n) {
      d = sign * J.row(c).transpose();
    } else if (c < n + m) {
      const int i = c - n;
      if (sparse_rows) {
        d.setZero();
        for (int k = row_begin(i); k < row_begin(i + 1); ++k)
          d += (sign * row_value(k)) * J.row(col_index(k)).transpose();
      } else {
        d.noalias() = J.transpose() * At.col(i);
        d *= sign;
      }
    } else {
      d.noalias() = J.transpose() * AeqT.col(c - n - m);
      d *= sign;
    }
  }

  //! b of the "≥" form for constraint c on the given side.
  double rhs(int c, int side) const { return side < 0 ? lower(c) : -upper(c); }

  // ---- factor updates -------------------------------------------------------------------

  //! z = J₂ d₂ and returns ‖d₂‖².
  double primal_direction() {
    const int nq = n - q;
    if (nq == 0) {
      z.setZero();
      return 0.0;
    }
    z.noalias() = J.rightCols(nq) * d.tail(nq);
    return d.tail(nq).squaredNorm();
  }

  //! Adds constraint c (side) with multiplier u_new; d and z must be those of c.
  void add_constraint(int c, int side, double u_new, double d2_norm2) {
    const int nq = n - q;
    const double d2_norm = std::sqrt(d2_norm2);
    const double head = d(q);
    const double alpha = head >= 0.0 ? -d2_norm : d2_norm;
    // Householder H = I − β v vᵀ with v = d₂ − α e₁ maps d₂ to α e₁; J₂ ← J₂ H.
    v.head(nq) = d.segment(q, nq);
    v(0) -= alpha;
    const double beta = 1.0 / (d2_norm * (d2_norm + std::abs(head)));  // 2 / ‖v‖²
    w = z - alpha * J.col(q);                                          // J₂ v
    for (int k = 0; k < nq; ++k) {
      const double coef = beta * v(k);
      if (coef != 0.0) J.col(q + k) -= coef * w;
    }
    R.col(q).head(q) = d.head(q);
    R(q, q) = alpha;
    update_step_norms(-1.0);
    active(q) = c;
    side_of(c) = side;
    u(q) = u_new;
    ++q;
  }

  //! Removes the active constraint at position l (an inequality), restoring R with Givens
  //! rotations that are also applied to J and to d (which keeps d = Jᵀn valid).
  void drop_constraint(int l) {
    side_of(active(l)) = 0;
    for (int k = l; k + 1 < q; ++k) {
      active(k) = active(k + 1);
      u(k) = u(k + 1);
      R.col(k).head(k + 2) = R.col(k + 1).head(k + 2);
    }
    for (int k = l; k + 1 < q; ++k) {
      const double a = R(k, k), b = R(k + 1, k);
      if (b == 0.0) continue;
      const double h = std::sqrt(a * a + b * b);  // |R| entries are far from overflow
      const double c = a / h, s = b / h;
      R(k, k) = h;
      R(k + 1, k) = 0.0;
      for (int j = k + 1; j + 1 < q; ++j) {
        const double t1 = R(k, j), t2 = R(k + 1, j);
        R(k, j) = c * t1 + s * t2;
        R(k + 1, j) = -s * t1 + c * t2;
      }
      double* jk = J.col(k).data();
      double* jk1 = J.col(k + 1).data();
      for (int i = 0; i < n; ++i) {
        const double t1 = jk[i], t2 = jk1[i];
        jk[i] = c * t1 + s * t2;
        jk1[i] = -s * t1 + c * t2;
      }
      const double t1 = d(k), t2 = d(k + 1);
      d(k) = c * t1 + s * t2;
      d(k + 1) = -s * t1 + c * t2;
    }
    --q;
    update_step_norms(1.0);
  }

  //! Column q of J leaves (sign −1) or joins (+1) J₂: adjusts every ‖J₂ᵀn‖² by ±(nᵀJ_q)².
  void update_step_norms(double sign) {
    const auto jq = J.col(q);
    step_norm2.head(n) += sign * jq.cwiseAbs2();
    if (m == 0) return;
    if (sparse_rows) {
      for (int i = 0; i < m; ++i) {
        double s = 0.0;
        for (int k = row_begin(i); k < row_begin(i + 1); ++k) s += row_value(k) * jq(col_index(k));
        step_norm2(n + i) += sign * s * s;
      }
    } else {
      Ax.noalias() = problem->A * jq;  // Ax is scratch here; most_violated recomputes it
      step_norm2.tail(m) += sign * Ax.cwiseAbs2();
    }
  }

  //! ‖Jᵀn‖² for every inequality with the unconstrained J (before any constraint is active).
  void init_step_norms() {
    for (int i = 0; i < n; ++i) step_norm2(i) = J.row(i).squaredNorm();
    for (int i = 0; i < m; ++i) {
      if (sparse_rows) {
        d.setZero();
        for (int k = row_begin(i); k < row_begin(i + 1); ++k)
          d += row_value(k) * J.row(col_index(k)).transpose();
      } else {
        d.noalias() = J.transpose() * At.col(i);
      }
      step_norm2(n + i) = d.squaredNorm();
    }
    // Below this the tracked value is cancellation noise (the constraint is then dependent on
    // the active ones, and add_inequality finds out exactly).
    step_norm2_floor = 1e-24 * step_norm2;
    step_norm2_floor = step_norm2_floor.cwiseMax(std::numeric_limits<double>::min());
  }

  //! r = R⁻¹ d₁ over the q active constraints.
  void dual_direction() {
    if (q == 0) return;
    r.head(q) = d.head(q);
    R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r.head(q));
  }

  // ---- the algorithm ---------------------------------------------------------------------

  double tolerance(double bound, double a_norm_inf, double x_norm) const {
    return settings.feasibility_tolerance * std::max({1.0, std::abs(bound), a_norm_inf * x_norm});
  }

  void compute_row_values() {
    if (m == 0) return;
    if (sparse_rows) {
      for (int i = 0; i < m; ++i) {
        double s = 0.0;
        for (int k = row_begin(i); k < row_begin(i + 1); ++k) s += row_value(k) * x(col_index(k));
        Ax(i) = s;
      }
    } else {
      Ax.noalias() = problem->A * x;
    }
  }

  //! The most violated inactive inequality (distance to its side, i.e. violation over the row
  //! norm), preferring constraints the warm-start guess marks on the violated side. Returns −1
  //! when every constraint holds to its tolerance.
  int most_violated(int& side_out) {
    compute_row_values();
    const double x_norm = x.lpNorm<Eigen::Infinity>();
    double best = 0.0, best_guess = 0.0;
    int pick = -1, pick_guess = -1, side = 0, side_guess = 0;
    const auto consider = [&](int c, double val, double lo, double hi, double norm_inf,
                              double norm2) {
      double viol = 0.0;
      int s = 0;
      if (is_bound(lo) && lo - val > tolerance(lo, norm_inf, x_norm)) {
        viol = lo - val;
        s = -1;
      } else if (is_bound(hi) && val - hi > tolerance(hi, norm_inf, x_norm)) {
        viol = val - hi;
        s = 1;
      }
      if (s == 0) return;
      (void)norm2;
      const double score = viol * viol / std::max(step_norm2(c), step_norm2_floor(c));
      if (score > best) {
        best = score;
        pick = c;
        side = s;
      }
      if (have_priority && priority(c) == s && score > best_guess) {
        best_guess = score;
        pick_guess = c;
        side_guess = s;
      }
    };
    for (int i = 0; i < n; ++i)
      if (side_of(i) == 0) consider(i, x(i), problem->lb(i), problem->ub(i), 1.0, 1.0);
    for (int i = 0; i < m; ++i)
      if (side_of(n + i) == 0)
        consider(n + i, Ax(i), problem->lA(i), problem->uA(i), row_norm_inf(i), row_norm2(i));
    if (pick_guess >= 0) {
      side_out = side_guess;
      return pick_guess;
    }
    side_out = side;
    return pick;
  }

  //! Adds the equalities in order (a dependent one is skipped if consistent, else infeasible).
  Status add_equalities() {
    for (int e = 0; e < p; ++e) {
      const int c = n + m + e;
      normal_in_j(c, -1);
      const double d_norm2 = d.squaredNorm();
      const double d2_norm2 = primal_direction();
      const double s = value(c) - problem->beq(e);  // nᵀx − b
      if (d2_norm2 <= kDependentTolerance * kDependentTolerance * d_norm2) {
        const double x_norm = x.lpNorm<Eigen::Infinity>();
        if (std::abs(s) <= tolerance(problem->beq(e), eq_norm_inf(e), x_norm)) continue;
        return Status::infeasible;
      }
      dual_direction();
      const double t = -s / d2_norm2;
      x += t * z;
      u.head(q) -= t * r.head(q);
      add_constraint(c, -1, t, d2_norm2);
      ++q_eq;
      ++iterations;
    }
    return Status::solved;
  }

  //! Brings the violated constraint c (side) into the active set, dropping blocking ones.
  Status add_inequality(int c, int side) {
    normal_in_j(c, side);
    const double d_norm2 = d.squaredNorm();
    double d2_norm2 = primal_direction();
    double u_new = 0.0;
    const double b = rhs(c, side);
    for (;;) {
      if (iterations >= settings.max_iterations) return Status::iteration_limit;
      dual_direction();
      // Dual step length: the first active inequality whose multiplier reaches zero.
      double t1 = kInf;
      int drop = -1;
      if (q > q_eq) {
        const double r_max = r.segment(q_eq, q - q_eq).cwiseAbs().maxCoeff();
        for (int k = q_eq; k < q; ++k) {
          if (r(k) > kDualDirectionTolerance * r_max) {
            const double ratio = u(k) / r(k);
            if (ratio < t1) {
              t1 = ratio;
              drop = k;
            }
          }
        }
      }
      const bool dependent = d2_norm2 <= kDependentTolerance * kDependentTolerance * d_norm2;
      const double s = -static_cast<double>(side) * value(c) - b;  // nᵀx − b < 0
      const double t2 = dependent ? kInf : std::max(0.0, -s / d2_norm2);
      if (drop < 0 && dependent) return Status::infeasible;  // the dual is unbounded
      const double t = std::min(t1, t2);
      if (!dependent) x += t * z;
      u.head(q) -= t * r.head(q);
      u_new += t;
      ++iterations;
      if (!dependent && t2 <= t1) {
        add_constraint(c, side, u_new, d2_norm2);
        return Status::solved;
      }
      // Partial (or purely dual) step: the blocking constraint leaves, c is tried again.
      u(drop) = 0.0;
      drop_constraint(drop);
      z += d(q) * J.col(q);  // J₂ gained the column q
      d2_norm2 = d.tail(n - q).squaredNorm();
    }
  }

  //! Recomputes x and u from the factors for the current active set, removing the drift of the
  //! incremental updates: x = J₁R⁻ᵀb − J₂J₂ᵀg and u = R⁻¹(R⁻ᵀb + J₁ᵀg).
  void polish() {
    w.noalias() = J.transpose() * problem->g;
    for (int k = 0; k < q; ++k) v(k) = rhs(active(k), side_of(active(k)));
    if (q > 0)
      R.topLeftCorner(q, q).transpose().triangularView<Eigen::Lower>().solveInPlace(v.head(q));
    v.tail(n - q) = -w.tail(n - q);
    x.noalias() = J * v;
    if (q > 0) {
      u.head(q) = v.head(q) + w.head(q);
      R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(u.head(q));
      for (int k = q_eq; k < q; ++k) u(k) = std::max(u(k), 0.0);
    }
  }

  void prepare_rows() {
    const Problem& pr = *problem;
    if (m > 0) {
      const Eigen::Index nnz = (pr.A.array() != 0.0).count();
      sparse_rows = static_cast<double>(nnz) <= kSparseDensity * m * n;
      if (sparse_rows) {
        int k = 0;
        for (int i = 0; i < m; ++i) {
          row_begin(i) = k;
          for (int j = 0; j < n; ++j) {
            const double a = pr.A(i, j);
            if (a != 0.0) {
              col_index(k) = j;
              row_value(k) = a;
              ++k;
            }
          }
        }
        row_begin(m) = k;
      } else {
        At = pr.A.transpose();
      }
      row_norm2 = pr.A.rowwise().norm();
      row_norm_inf = pr.A.cwiseAbs().rowwise().maxCoeff();
    }
    if (p > 0) {
      AeqT = pr.Aeq.transpose();
      eq_norm_inf = pr.Aeq.cwiseAbs().rowwise().maxCoeff();
    }
  }

  Status factorize() {
    const Problem& pr = *problem;
    L = pr.H;
    if (settings.regularization != 0.0) L.diagonal().array() += settings.regularization;
    for (int i = 0; i < n; ++i)
      if (!(L(i, i) > 0.0)) return Status::numerical_failure;
    // The diagonal of L is overwritten; keep H_ii + ρ in v for the pivot test.
    v = L.diagonal();
    Eigen::LLT<Eigen::Ref<MatrixX>> llt(L);
    if (llt.info() != Eigen::Success) return Status::numerical_failure;
    for (int i = 0; i < n; ++i)
      if (!(L(i, i) * L(i, i) > kPivotTolerance * v(i))) return Status::numerical_failure;
    // J = L⁻ᵀ, upper triangular, one column at a time: column j solves L₀₀ᵀ y = e_j on its
    // leading (j+1) block. (Eigen's matrix triangular solve would heap-allocate its blocking
    // workspace at this size; the vector solves do not.)
    J.setZero();
    for (int j = 0; j < n; ++j) {
      J(j, j) = 1.0;
      L.topLeftCorner(j + 1, j + 1)
          .triangularView<Eigen::Lower>()
          .transpose()
          .solveInPlace(J.col(j).head(j + 1));
    }
    // Unconstrained minimiser x = −H⁻¹g = −J Jᵀ g.
    w.noalias() = J.transpose() * pr.g;
    x.noalias() = J * w;
    x = -x;
    return Status::solved;
  }

  Status run() {
    q = q_eq = iterations = 0;
    side_of.setZero();
    const Problem& pr = *problem;
    for (int i = 0; i < n; ++i)
      if (is_bound(pr.lb(i)) && is_bound(pr.ub(i)) && pr.lb(i) > pr.ub(i))
        return Status::infeasible;
    for (int i = 0; i < m; ++i)
      if (is_bound(pr.lA(i)) && is_bound(pr.uA(i)) && pr.lA(i) > pr.uA(i))
        return Status::infeasible;
    prepare_rows();
    if (const Status s = factorize(); s != Status::solved) return s;
    init_step_norms();
    if (const Status s = add_equalities(); s != Status::solved) return s;
    int polishes = 0;
    for (;;) {
      int side = 0;
      const int c = most_violated(side);
      if (c < 0) {
        if (polishes >= kMaxPolishes) return Status::solved;
        polish();
        ++polishes;
        int side_after = 0;
        if (most_violated(side_after) < 0) return Status::solved;
        continue;
      }
      if (const Status s = add_inequality(c, side); s != Status::solved) return s;
    }
  }

  void fill(Result& result, Status status) {
    const Problem& pr = *problem;
    // An active bound holds exactly, not to the rounding of the incremental updates.
    for (int k = 0; k < q; ++k)
      if (const int c = active(k); c < n) x(c) = side_of(c) > 0 ? pr.ub(c) : pr.lb(c);
    result.x = x;
    result.y_bounds.setZero(n);
    result.y_rows.setZero(m);
    result.y_eq.setZero(p);
    for (int k = 0; k < q; ++k) {
      const int c = active(k);
      const double y = side_of(c) * u(k);  // OSQP convention: y > 0 upper side, y < 0 lower side
      if (c < n)
        result.y_bounds(c) = y;
      else if (c < n + m)
        result.y_rows(c - n) = y;
      else
        result.y_eq(c - n - m) = y;
    }
    for (int i = 0; i < n; ++i) active_set.bounds(i) = side_of(i);
    for (int i = 0; i < m; ++i) active_set.rows(i) = side_of(n + i);
    w.noalias() = pr.H * x;
    result.objective = 0.5 * x.dot(w) + pr.g.dot(x);
    result.iterations = iterations;
    if (status == Status::solved && !x.allFinite()) status = Status::numerical_failure;
    result.status = status;
  }
};

DenseSolver::DenseSolver(int num_variables, int num_rows, int num_equalities, Settings settings) {
  if (num_variables < 1 || num_rows < 0 || num_equalities < 0)
    throw ArgumentError(
        "qp::DenseSolver: need num_variables >= 1, num_rows >= 0, num_equalities >= 0");
  if (settings.max_iterations < 0 || !(settings.feasibility_tolerance > 0.0) ||
      !(settings.regularization >= 0.0) || !std::isfinite(settings.regularization))
    throw ArgumentError("qp::DenseSolver: invalid settings");
  impl_ = std::make_unique<Impl>(num_variables, num_rows, num_equalities, settings);
}

DenseSolver::~DenseSolver() = default;
DenseSolver::DenseSolver(DenseSolver&&) noexcept = default;
DenseSolver& DenseSolver::operator=(DenseSolver&&) noexcept = default;

Status DenseSolver::solve(const Problem& problem, Result& result) {
  return solve(problem, ActiveSet{}, result);
}

Status DenseSolver::solve(const Problem& problem, const ActiveSet& guess, Result& result) {
  const auto start = std::chrono::steady_clock::now();
  Impl& s = *impl_;
  if (problem.num_variables() != s.n || problem.num_rows() != s.m ||
      problem.num_equalities() != s.p)
    throw ArgumentError(
        "qp::DenseSolver::solve: problem sizes (" + std::to_string(problem.num_variables()) + ", " +
        std::to_string(problem.num_rows()) + ", " + std::to_string(problem.num_equalities()) +
        ") differ from the solver's (" + std::to_string(s.n) + ", " + std::to_string(s.m) + ", " +
        std::to_string(s.p) + ")");
  problem.validate();
  s.have_priority = guess.bounds.size() > 0 || guess.rows.size() > 0;
  if (s.have_priority) {
    if (guess.bounds.size() != s.n || guess.rows.size() != s.m)
      throw ArgumentError("qp::DenseSolver::solve: the warm-start guess has the wrong sizes");
    s.priority.head(s.n) = guess.bounds.cwiseMax(-1).cwiseMin(1);
    s.priority.tail(s.m) = guess.rows.cwiseMax(-1).cwiseMin(1);
  }
  s.problem = &problem;
  const Status status = s.run();
  s.fill(result, status);
  if (s.settings.compute_certificate)
    result.kkt = kkt_certificate(problem, result.x, result.y_bounds, result.y_rows, result.y_eq,
                                 s.kkt_workspace);
  s.problem = nullptr;
  result.solve_time_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return result.status;
}

const ActiveSet& DenseSolver::active_set() const { return impl_->active_set; }
const Settings& DenseSolver::settings() const { return impl_->settings; }
Settings& DenseSolver::settings() { return impl_->settings; }

}  // namespace cdpr::qp
