// Primal active-set method for bounds plus first-difference rows (see the header).
//
// Indexing: variable / row j = k·m + i (stage k, chain i). Row j ≥ m is x_j − x_{j−m}, row j < m
// is x_j alone (its bounds carry x_{−1} ± r). Working set: bstate(j), rstate(j) ∈ {−1, 0, +1}
// (lower side, inactive, upper side).
//
// Segments: along chain i, stages a…b joined by active rows a+1…b. Within a segment
// x_s = z + off_s with off_a = 0 and off_s = off_{s−1} + (active side value of row s). A segment
// is fixed by at most one constraint (an active bound on one of its variables, or the active
// stage-0 row when a = 0); every other segment is free, one reduced variable z_u. The working set
// stays linearly independent by construction: variables of a fixed segment never move, so a
// constraint that blocks a step always touches a free segment (it fixes it, or joins it to a
// neighbour); a dependent constraint found in a starting set is simply left out.
//
// Stationarity H x + g + y_b + Aᵀy_r = 0 reads, at x_s: G_s + y_b(s) + y_r(s) − y_r(s+1) = 0
// (G = Hx + g). With y_r = 0 on the inactive rows around a segment this gives the multipliers
// by partial sums of G along the segment: rows above the fixing stage f from the top
// (y_r(s) = −Σ_{t≥s} G_t), rows at or below it from the bottom (y_r(s) = Σ_{a≤t<s} G_t), and the
// fixing constraint takes −Σ_segment G. A free segment needs Σ_segment G = 0: the reduced
// gradient, zero at the minimiser of the equality-constrained subproblem.
//
// Reduced factor: the free segments, in the order they joined ("reduced variables", var_*),
// with Mr = SᵀHS (lower triangle) and its Cholesky factor L. sync() matches them to the
// segments rebuild() finds: a variable whose segment is gone is deleted (L's trailing block
// takes a rank-1 update with the deleted column), a new segment is appended (L bordered by one
// forward substitution). L·Lᵀ = Mr exactly while factor_exact; a new H makes it the factor of an
// earlier Mr, which then preconditions CG (solve_reduced).
#include "cdpr/qp/rate_limited_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/qp/kkt.hpp"

namespace cdpr::qp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A constraint of the starting guess counts as active when it holds to this relative distance
// (the answer of the previous step, shifted, meets its constraints to rounding).
constexpr double kActiveTolerance = 1e-9;
// Wrong-signed multipliers below this fraction of the dual scale are rounding, not a reason to
// drop (dropping on noise could cycle); the certificate's 1e-9 target is well above it.
constexpr double kDualTolerance = 1e-11;
// Step directions below this fraction of the largest component are rounding noise in the ratio
// test (their constraint would otherwise block with a meaningless step length).
constexpr double kDirectionTolerance = 1e-13;
// An answer whose certificate is worse than this is not reported as solved.
constexpr double kCertificateLimit = 1e-6;
// The reduced systems are solved to this fraction of the dual scale (the certificate then shows
// stationarity near 1e-13, far inside its 1e-6 limit).
constexpr double kSolveTolerance = 1e-11;
// Preconditioned CG iterations with the factor of an earlier Hessian before refactorising.
constexpr int kMaxPcgIterations = 4;
// After this many working-set changes in one solve, more are likely (the plan is moving): an
// exact factor then pays for itself, each later change costs two triangular solves instead of a
// few CG iterations.
constexpr int kRefactorAfterChanges = 2;
// More new reduced variables than this fraction of all of them: factorise afresh rather than
// border the factor one row at a time.
constexpr int kBulkAppendDivisor = 6;

double as_lower(double v) { return is_bound(v) ? v : -kInf; }
double as_upper(double v) { return is_bound(v) ? v : kInf; }
bool near(double value, double bound) {
  return std::isfinite(bound) &&
         std::abs(value - bound) <= kActiveTolerance * std::max(1.0, std::abs(bound));
}

}  // namespace

struct RateLimitedSolver::Impl {
  Impl(int stages, int block, Settings s) : N(stages), m(block), n(stages * block), settings(s) {
    for (VectorX* v : {&x, &G, &p, &dz, &rg, &lbv, &ubv, &lAv, &uAv, &lo, &hi, &off, &yb, &yr,
                       &guess_x, &last_x})
      v->setZero(n);
    for (Eigen::VectorXi* v : {&bstate, &rstate, &seg, &guess_b, &guess_r, &last_b, &last_r})
      v->setZero(n);
    for (Eigen::VectorXi* v : {&canon_chain, &canon_first, &canon_last, &canon_pos, &var_chain,
                               &var_first, &var_last, &var_index})
      v->setZero(n);
    start_pos.setConstant(n, -1);
    for (VectorX* v : {&rgv, &sol, &pcg_r, &pcg_z, &pcg_p, &pcg_q, &scratch, &column_sum})
      v->setZero(n);
    Mr.setZero(n, n);
    L.setZero(n, n);
    active_set.bounds.setZero(n);
    active_set.rows.setZero(n);
    // The certificate's scratch at its final sizes, so that no solve allocates.
    for (VectorX* v :
         {&kkt_workspace.Hx, &kkt_workspace.At_y, &kkt_workspace.Aeqt_y, &kkt_workspace.Ax})
      v->setZero(n);
  }

  int N, m, n;
  Settings settings;
  const Problem* problem = nullptr;
  VectorX x, G, p, dz, rg, lbv, ubv, lAv, uAv, lo, hi, off, yb, yr, guess_x, last_x;
  Eigen::VectorXi bstate, rstate, seg, guess_b, guess_r, last_b, last_r;
  int nf = 0;  // free segments of the working set
  // Free segments in rebuild()'s order: chain, first and last stage, and position in the factor.
  Eigen::VectorXi canon_chain, canon_first, canon_last, canon_pos;

  // The reduced variables in factor order. They persist across solves: the factor of the last
  // step's reduced Hessian preconditions this step's, and a working-set change edits it (one
  // row appended, or one removed with a rank-1 update) instead of refactorising.
  int nv = 0;
  int nv_multi = 0;  // of which segments of more than one variable
  Eigen::VectorXi var_chain, var_first, var_last;
  Eigen::VectorXi var_index;  // first member, var_first·m + var_chain
  Eigen::VectorXi start_pos;  // n: factor position of the variable whose segment starts at j
  MatrixX Mr;                 // nv×nv, lower triangle: s_uᵀ·H·s_v
  MatrixX L;                  // lower nv×nv, L·Lᵀ = Mr exactly when factor_exact
  bool factor_exact = false;
  bool factor_broken = false;  // a bordering step lost positive definiteness: refactorise
  VectorX rgv, sol, pcg_r, pcg_z, pcg_p, pcg_q, scratch, column_sum;
  RateLimitedSolver::Stats stats;
  int iterations = 0;
  bool have_last = false;
  double dual_scale = 1.0;
  ActiveSet active_set;
  KktWorkspace kkt_workspace;

  double row_value(int j) const { return rstate(j) < 0 ? lAv(j) : uAv(j); }
  double bound_value(int j) const { return bstate(j) < 0 ? lbv(j) : ubv(j); }

  void load(const Problem& P) {
    for (int j = 0; j < n; ++j) {
      lbv(j) = as_lower(P.lb(j));
      ubv(j) = as_upper(P.ub(j));
      lAv(j) = as_lower(P.lA(j));
      uAv(j) = as_upper(P.uA(j));
    }
  }

  //! Feasible point nearest to guess_x along each chain: forward intervals of the reachable
  //! values, then a backward clip. False when some chain admits no point.
  bool make_feasible() {
    for (int i = 0; i < m; ++i) {
      for (int k = 0; k < N; ++k) {
        const int j = k * m + i;
        double l = std::max(lbv(j), k == 0 ? lAv(j) : lo(j - m) + lAv(j));
        double h = std::min(ubv(j), k == 0 ? uAv(j) : hi(j - m) + uAv(j));
        if (l > h) {
          // Touching ends (r = 0, lb = ub) may cross by rounding: that is one point, not none.
          if (l - h > 1e-12 * std::max({1.0, std::abs(l), std::abs(h)})) return false;
          l = h = 0.5 * (l + h);
        }
        lo(j) = l;
        hi(j) = h;
      }
      for (int k = N - 1; k >= 0; --k) {
        const int j = k * m + i;
        double l = lo(j), h = hi(j);
        if (k + 1 < N) {
          const int up = j + m;
          l = std::max(l, x(up) - uAv(up));
          h = std::min(h, x(up) - lAv(up));
        }
        const double value = std::isfinite(guess_x(j)) ? guess_x(j) : 0.0;
        x(j) = std::min(std::max(value, l), std::max(l, h));
        if (!std::isfinite(x(j))) x(j) = std::isfinite(l) ? l : (std::isfinite(h) ? h : 0.0);
      }
    }
    return true;
  }

  //! Starting working set: the constraints of the guess (any side when `any_side`) that hold
  //! with equality at x.
  void select_active(bool any_side) {
    for (int j = 0; j < n; ++j) {
      const int want_b = any_side ? 0 : guess_b(j);
      bstate(j) = 0;
      if ((any_side || want_b < 0) && near(x(j), lbv(j)))
        bstate(j) = -1;
      else if ((any_side || want_b > 0) && near(x(j), ubv(j)))
        bstate(j) = 1;
      const double v = j >= m ? x(j) - x(j - m) : x(j);
      const int want_r = any_side ? 0 : guess_r(j);
      rstate(j) = 0;
      if ((any_side || want_r < 0) && near(v, lAv(j)))
        rstate(j) = -1;
      else if ((any_side || want_r > 0) && near(v, uAv(j)))
        rstate(j) = 1;
    }
  }

  //! Segments of the working set: leaves out dependent constraints, snaps x onto the working
  //! set (exact equalities), numbers the free segments.
  void rebuild() {
    nf = 0;
    for (int i = 0; i < m; ++i) {
      int a = 0;
      while (a < N) {
        int b = a;
        while (b + 1 < N && rstate((b + 1) * m + i) != 0) ++b;
        off(a * m + i) = 0.0;
        for (int s = a + 1; s <= b; ++s)
          off(s * m + i) = off((s - 1) * m + i) + row_value(s * m + i);
        bool fixed = false;
        double z = x(a * m + i);
        if (a == 0 && rstate(i) != 0) {
          fixed = true;
          z = row_value(i);
        }
        for (int s = a; s <= b; ++s) {
          const int j = s * m + i;
          if (bstate(j) == 0) continue;
          if (fixed) {
            bstate(j) = 0;  // dependent on the constraint that already fixes this segment
          } else {
            fixed = true;
            z = bound_value(j) - off(j);
          }
        }
        const int id = fixed ? -1 : nf++;
        if (id >= 0) {
          canon_chain(id) = i;
          canon_first(id) = a;
          canon_last(id) = b;
        }
        for (int s = a; s <= b; ++s) {
          const int j = s * m + i;
          x(j) = z + off(j);
          seg(j) = id;
        }
        a = b + 1;
      }
    }
  }

  //! Multipliers of the working set from G (see the file comment).
  void multipliers() {
    yb.setZero();
    yr.setZero();
    for (int i = 0; i < m; ++i) {
      int a = 0;
      while (a < N) {
        int b = a;
        while (b + 1 < N && rstate((b + 1) * m + i) != 0) ++b;
        int f = -1;  // fixing stage; −2: the stage-0 row
        if (a == 0 && rstate(i) != 0) {
          f = -2;
        } else {
          for (int s = a; s <= b && f < 0; ++s)
            if (bstate(s * m + i) != 0) f = s;
        }
        const int split = f >= 0 ? f : a;  // rows s > split from the top, s ≤ split from below
        double sum = 0.0;
        for (int s = b; s > split; --s) {
          sum += G(s * m + i);
          yr(s * m + i) = -sum;
        }
        double below = 0.0;
        for (int s = a; s < split; ++s) {
          below += G(s * m + i);
          yr((s + 1) * m + i) = below;
        }
        const double total = sum + below + G(split * m + i);
        if (f >= 0) yb(f * m + i) = -total;
        if (f == -2) yr(i) = -total;
        a = b + 1;
      }
    }
  }

  //! The most wrong-signed multiplier of the working set: id (bounds 0…n−1, rows n…2n−1), or −1.
  int worst_multiplier() const {
    double worst = kDualTolerance * dual_scale;
    int id = -1;
    for (int j = 0; j < n; ++j) {
      if (bstate(j) != 0 && lbv(j) != ubv(j)) {
        const double wrong = -bstate(j) * yb(j);
        if (wrong > worst) worst = wrong, id = j;
      }
      if (rstate(j) != 0 && lAv(j) != uAv(j)) {
        const double wrong = -rstate(j) * yr(j);
        if (wrong > worst) worst = wrong, id = n + j;
      }
    }
    return id;
  }

  void gradient() {
    const Problem& P = *problem;
    G.noalias() = P.H * x;
    dual_scale = std::max({1.0, G.lpNorm<Eigen::Infinity>(), P.g.lpNorm<Eigen::Infinity>()});
    G += P.g;
  }

  // ---- The reduced factor -------------------------------------------------------------------

  //! Σ over the members of reduced variable u of v (members: stages first…last of its chain).
  double gather(const double* v, int u) const {
    double sum = 0.0;
    for (int k = var_first(u), j = var_first(u) * m + var_chain(u); k <= var_last(u); ++k, j += m)
      sum += v[j];
    return sum;
  }

  //! Rows begin…end−1 of column v of Mr: H's column of v's segment (summed over its members),
  //! gathered at the members of each row's segment. Most segments are single variables, so
  //! this is mostly a plain gather from H.
  void compute_mr_column(int v, int begin, int end) {
    const MatrixX& H = problem->H;
    const double* column = H.col(var_index(v)).data();
    if (var_last(v) > var_first(v)) {
      const int i = var_chain(v);
      column_sum = H.col(var_index(v));
      for (int k = var_first(v) + 1; k <= var_last(v); ++k) column_sum += H.col(k * m + i);
      column = column_sum.data();
    }
    double* out = Mr.col(v).data();
    if (nv_multi == 0) {
      const int* first = var_index.data();
      for (int u = begin; u < end; ++u) out[u] = column[first[u]];
    } else {
      for (int u = begin; u < end; ++u) out[u] = gather(column, u);
    }
  }

  //! Factorises Mr afresh. False when it is not (numerically) positive definite.
  bool refactor() {
    ++stats.refactorizations;
    factor_broken = false;
    if (nv == 0) {
      factor_exact = true;
      return true;
    }
    auto block = L.topLeftCorner(nv, nv);
    block.triangularView<Eigen::Lower>() = Mr.topLeftCorner(nv, nv);
    Eigen::Ref<MatrixX> reduced(block);
    const Eigen::LLT<Eigen::Ref<MatrixX>, Eigen::Lower> llt(reduced);
    factor_exact = llt.info() == Eigen::Success;
    factor_broken = !factor_exact;
    return factor_exact;
  }

  //! Appends canonical free segment c as reduced variable nv; borders L unless `bulk` (the
  //! caller refactorises).
  void append(int c, bool bulk) {
    const int v = nv;
    var_chain(v) = canon_chain(c);
    var_first(v) = canon_first(c);
    var_last(v) = canon_last(c);
    var_index(v) = var_first(v) * m + var_chain(v);
    if (var_last(v) > var_first(v)) ++nv_multi;
    start_pos(var_index(v)) = v;
    canon_pos(c) = v;
    ++nv;
    compute_mr_column(v, 0, v + 1);
    for (int u = 0; u < v; ++u) Mr(v, u) = Mr(u, v);
    if (bulk || factor_broken) return;
    ++stats.appends;
    // [L 0; wᵀ d]: L·w = Mr(0:v, v), d² = Mr(v, v) − wᵀw (its Schur complement).
    auto w = scratch.head(v);
    w = Mr.col(v).head(v);
    L.topLeftCorner(v, v).triangularView<Eigen::Lower>().solveInPlace(w);
    const double d2 = Mr(v, v) - w.squaredNorm();
    if (!(d2 > 1e-12 * Mr(v, v))) {
      factor_broken = true;
      return;
    }
    L.row(v).head(v) = w.transpose();
    L(v, v) = std::sqrt(d2);
  }

  //! Removes reduced variable u: deletes its row and column from L (the trailing block takes
  //! a rank-1 update with the deleted column, so L·Lᵀ stays the matrix with row/column u
  //! removed), and from Mr.
  void remove(int u) {
    ++stats.removals;
    const int r = nv - u - 1;
    if (!factor_broken && r > 0) {
      auto deleted = scratch.head(r);
      deleted = L.col(u).segment(u + 1, r);
      for (int k = 0; k < r; ++k) {
        const int kk = u + 1 + k;
        const double diag = L(kk, kk);
        const double root = std::hypot(diag, deleted(k));
        const double c = root / diag, s = deleted(k) / diag;
        L(kk, kk) = root;
        const int rest = r - k - 1;
        if (rest > 0) {
          auto column = L.col(kk).segment(kk + 1, rest);
          auto tail = deleted.segment(k + 1, rest);
          column = (column + s * tail) / c;
          tail = c * tail - s * column;
        }
      }
    }
    // Close the gap in the lower triangles of L and Mr: rows below u move up one, columns right
    // of u move left one (contiguous column pieces, so plain memory moves).
    for (MatrixX* matrix : {&L, &Mr}) {
      for (int c = 0; c < nv; ++c) {
        if (c == u) continue;
        const double* from = matrix->col(c).data();
        if (c < u) {
          double* to = matrix->col(c).data();
          std::copy(from + u + 1, from + nv, to + u);
        } else {
          double* to = matrix->col(c - 1).data();
          std::copy(from + c, from + nv, to + c - 1);
        }
      }
    }
    start_pos(var_index(u)) = -1;
    if (var_last(u) > var_first(u)) --nv_multi;
    for (int c = u + 1; c < nv; ++c) {
      var_chain(c - 1) = var_chain(c);
      var_first(c - 1) = var_first(c);
      var_last(c - 1) = var_last(c);
      var_index(c - 1) = var_index(c);
      start_pos(var_index(c - 1)) = c - 1;
    }
    --nv;
  }

  //! Brings the reduced variables in line with the segments of the working set (after
  //! rebuild()); `new_hessian`: H differs from the one Mr was computed with.
  bool sync(bool new_hessian) {
    for (int u = nv - 1; u >= 0; --u) {
      const int c = seg(var_first(u) * m + var_chain(u));
      if (c < 0 || canon_first(c) != var_first(u) || canon_last(c) != var_last(u)) remove(u);
    }
    if (new_hessian) {
      // The lower triangle only: it is all that CG, the factorisation and bordering read.
      for (int v = 0; v < nv; ++v) compute_mr_column(v, v, nv);
      factor_exact = false;
    }
    int missing = 0;
    for (int c = 0; c < nf; ++c) {
      const int u = start_pos(canon_first(c) * m + canon_chain(c));
      canon_pos(c) = u;
      if (u < 0) ++missing;
    }
    const bool bulk = missing > 0 && missing * kBulkAppendDivisor > nf;
    for (int c = 0; c < nf; ++c)
      if (canon_pos(c) < 0) append(c, bulk);
    if (bulk || factor_broken) return refactor();
    return true;
  }

  //! v ← (L·Lᵀ)⁻¹·v on the first nv entries.
  void apply_factor(VectorX& v) const {
    auto head = v.head(nv);
    L.topLeftCorner(nv, nv).triangularView<Eigen::Lower>().solveInPlace(head);
    L.topLeftCorner(nv, nv).transpose().triangularView<Eigen::Upper>().solveInPlace(head);
  }

  //! Solves Mr·sol = rhs (both of size nv, in sol / pcg_r): directly when the factor is exact,
  //! else by conjugate gradients preconditioned with the factor, refactorising when they do
  //! not converge within kMaxPcgIterations. False on a numerical failure.
  bool solve_reduced(const VectorX& rhs, bool want_exact) {
    const double tolerance =
        kSolveTolerance * std::max(dual_scale, rhs.head(nv).lpNorm<Eigen::Infinity>());
    if (rhs.head(nv).lpNorm<Eigen::Infinity>() <= tolerance) {
      sol.head(nv).setZero();
      return true;
    }
    if (!factor_exact && want_exact && !refactor()) return false;
    if (!factor_exact) {
      auto step = sol.head(nv);
      auto r = pcg_r.head(nv);
      auto z = pcg_z.head(nv);
      auto direction = pcg_p.head(nv);
      auto q = pcg_q.head(nv);
      step.setZero();
      r = rhs.head(nv);
      pcg_z.head(nv) = r;
      apply_factor(pcg_z);
      direction = z;
      double rz = r.dot(z);
      for (int it = 0; it < kMaxPcgIterations; ++it) {
        ++stats.pcg_iterations;
        q.noalias() = Mr.topLeftCorner(nv, nv).selfadjointView<Eigen::Lower>() * direction;
        const double curvature = direction.dot(q);
        if (!(curvature > 0.0)) break;
        const double alpha = rz / curvature;
        step += alpha * direction;
        r -= alpha * q;
        if (r.lpNorm<Eigen::Infinity>() <= tolerance) return step.allFinite();
        z = r;
        apply_factor(pcg_z);
        const double rz_next = r.dot(z);
        direction = z + (rz_next / rz) * direction;
        rz = rz_next;
      }
      if (!refactor()) return false;
    }
    sol.head(nv) = rhs.head(nv);
    apply_factor(sol);
    return sol.head(nv).allFinite();
  }

  // ---- The active-set iteration ----------------------------------------------------------------

  Status run(bool new_hessian) {
    iterations = 0;
    rebuild();
    gradient();
    bool fresh = new_hessian;
    for (;;) {
      if (!sync(fresh)) return Status::numerical_failure;
      fresh = false;
      if (nf > 0) {
        // Reduced gradient Sᵀ(Hx + g) in factor order, then the step dz = −Mr⁻¹·rg.
        for (int u = 0; u < nv; ++u) rgv(u) = -gather(G.data(), u);
        if (!solve_reduced(rgv, iterations >= kRefactorAfterChanges))
          return Status::numerical_failure;
        for (int j = 0; j < n; ++j) p(j) = seg(j) >= 0 ? sol(canon_pos(seg(j))) : 0.0;

        // Ratio test over the constraints the step moves.
        const double tiny = kDirectionTolerance * p.lpNorm<Eigen::Infinity>();
        double alpha = 1.0;
        int block = -1, block_side = 0;
        for (int j = 0; j < n; ++j) {
          const double pj = p(j);
          if (std::abs(pj) > tiny) {
            const double bound = pj < 0.0 ? lbv(j) : ubv(j);
            if (std::isfinite(bound)) {
              const double a = std::max(0.0, (bound - x(j)) / pj);
              if (a < alpha) alpha = a, block = j, block_side = pj < 0.0 ? -1 : 1;
            }
          }
          if (rstate(j) != 0) continue;
          const double d = j >= m ? pj - p(j - m) : pj;
          if (std::abs(d) <= tiny) continue;
          const double bound = d < 0.0 ? lAv(j) : uAv(j);
          if (!std::isfinite(bound)) continue;
          const double value = j >= m ? x(j) - x(j - m) : x(j);
          const double a = std::max(0.0, (bound - value) / d);
          if (a < alpha) alpha = a, block = n + j, block_side = d < 0.0 ? -1 : 1;
        }
        x += alpha * p;
        G.noalias() += alpha * problem->H * p;
        if (block >= 0) {
          if (block < n)
            bstate(block) = block_side;
          else
            rstate(block - n) = block_side;
          rebuild();
          if (++iterations >= settings.max_iterations) {
            gradient();
            return Status::iteration_limit;
          }
          continue;
        }
      }
      multipliers();
      const int drop = worst_multiplier();
      if (drop < 0) {
        if (iterations > 0) {  // G was updated along the way: the multipliers from a fresh one
          gradient();
          multipliers();
        }
        return Status::solved;
      }
      if (drop < n)
        bstate(drop) = 0;
      else
        rstate(drop - n) = 0;
      rebuild();
      if (++iterations >= settings.max_iterations) {
        gradient();
        return Status::iteration_limit;
      }
    }
  }

  Status solve(const Problem& P, bool any_side, Result& result) {
    const auto start = std::chrono::steady_clock::now();
    if (P.num_variables() != n || P.num_rows() != n || P.num_equalities() != 0 || P.H.rows() != n ||
        P.H.cols() != n || P.lb.size() != n || P.ub.size() != n || P.lA.size() != n ||
        P.uA.size() != n)
      throw ArgumentError("qp::RateLimitedSolver::solve: problem sizes differ from the solver's (" +
                          std::to_string(n) + " variables and rate rows, no equalities)");
    if (!P.g.allFinite() || P.lb.array().isNaN().any() || P.ub.array().isNaN().any() ||
        P.lA.array().isNaN().any() || P.uA.array().isNaN().any())
      throw ArgumentError("qp::RateLimitedSolver::solve: g is not finite or a bound is NaN");
    problem = &P;
    load(P);
    Status status;
    iterations = 0;
    if (!make_feasible()) {
      status = Status::infeasible;
      for (int j = 0; j < n; ++j) x(j) = std::clamp(guess_x(j), lbv(j), std::max(lbv(j), ubv(j)));
      bstate.setZero();
      rstate.setZero();
      gradient();
      yb.setZero();
      yr.setZero();
    } else {
      select_active(any_side);
      status = run(true);
      if (status == Status::iteration_limit || status == Status::numerical_failure) multipliers();
    }
    result.status = status;
    result.x = x;
    result.y_bounds = yb;
    result.y_rows = yr;
    result.y_eq.resize(0);
    result.iterations = iterations;
    result.objective = 0.5 * x.dot(G + P.g);
    if (settings.compute_certificate) {
      // A·x and Aᵀ·y of the first-difference rows by their structure (A as documented above;
      // has_rate_structure checks a given A once).
      VectorX& Ax = kkt_workspace.Ax;
      VectorX& At_y = kkt_workspace.At_y;
      for (int j = 0; j < n; ++j) {
        Ax(j) = j >= m ? result.x(j) - result.x(j - m) : result.x(j);
        At_y(j) = j + m < n ? result.y_rows(j) - result.y_rows(j + m) : result.y_rows(j);
      }
      result.kkt = kkt_certificate_given_row_products(P, result.x, result.y_bounds, result.y_rows,
                                                      result.y_eq, kkt_workspace);
      if (status == Status::solved && !(result.kkt.max_relative() <= kCertificateLimit))
        result.status = Status::numerical_failure;
    }
    if (result.status == Status::solved && !x.allFinite())
      result.status = Status::numerical_failure;
    active_set.bounds = bstate;
    active_set.rows = rstate;
    have_last = result.status == Status::solved || result.status == Status::iteration_limit;
    if (have_last) {
      last_x = x;
      last_b = bstate;
      last_r = rstate;
    }
    problem = nullptr;
    result.solve_time_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    return result.status;
  }
};

RateLimitedSolver::RateLimitedSolver(int num_stages, int block_size, Settings settings) {
  if (num_stages < 1 || block_size < 1)
    throw ArgumentError("qp::RateLimitedSolver: need num_stages >= 1 and block_size >= 1, got " +
                        std::to_string(num_stages) + " and " + std::to_string(block_size));
  if (settings.max_iterations < 1)
    throw ArgumentError("qp::RateLimitedSolver: max_iterations must be >= 1");
  impl_ = std::make_unique<Impl>(num_stages, block_size, settings);
}

RateLimitedSolver::~RateLimitedSolver() = default;
RateLimitedSolver::RateLimitedSolver(RateLimitedSolver&&) noexcept = default;
RateLimitedSolver& RateLimitedSolver::operator=(RateLimitedSolver&&) noexcept = default;

bool RateLimitedSolver::has_rate_structure(const Problem& problem, int block_size) {
  const Eigen::Index n = problem.num_variables();
  if (block_size < 1 || n % block_size != 0 || problem.num_rows() != n ||
      problem.num_equalities() != 0 || problem.A.cols() != n)
    return false;
  for (Eigen::Index c = 0; c < n; ++c)
    for (Eigen::Index r = 0; r < n; ++r) {
      const double expected = r == c ? 1.0 : (r - c == block_size ? -1.0 : 0.0);
      if (problem.A(r, c) != expected) return false;
    }
  return true;
}

Status RateLimitedSolver::solve(const Problem& problem, Result& result) {
  Impl& s = *impl_;
  // Every stage at the centre of the stage-0 window (x_{−1} when it is the usual ±r around the
  // previous value), else at a bound: constant chains meet every rate row with slack, so the
  // method starts nearly unconstrained and adds what binds (far fewer changes than starting
  // from all bounds and dropping them one by one).
  for (int j = 0; j < s.n; ++j) {
    const Eigen::Index i = j % s.m;
    const bool window = i < problem.lA.size() && i < problem.uA.size() && is_bound(problem.lA(i)) &&
                        is_bound(problem.uA(i));
    const double lb = j < problem.lb.size() ? problem.lb(j) : 0.0;
    const double ub = j < problem.ub.size() ? problem.ub(j) : 0.0;
    s.guess_x(j) = window ? 0.5 * (problem.lA(i) + problem.uA(i))
                          : (is_bound(lb) ? lb : (is_bound(ub) ? ub : 0.0));
  }
  return s.solve(problem, true, result);
}

Status RateLimitedSolver::solve(const Problem& problem, const VectorX& guess,
                                const ActiveSet& guess_set, Result& result) {
  Impl& s = *impl_;
  if (guess.size() != s.n || guess_set.bounds.size() != s.n || guess_set.rows.size() != s.n)
    throw ArgumentError("qp::RateLimitedSolver::solve: the guess has the wrong sizes");
  s.guess_x = guess;
  s.guess_b = guess_set.bounds;
  s.guess_r = guess_set.rows;
  return s.solve(problem, false, result);
}

Status RateLimitedSolver::solve_shifted(const Problem& problem, Result& result, int stages) {
  Impl& s = *impl_;
  if (!s.have_last) return solve(problem, result);
  const int m = s.m, n = s.n;
  const int shift = std::clamp(stages, 0, s.N - 1) * m;
  s.guess_x.head(n - shift) = s.last_x.tail(n - shift);
  s.guess_b.head(n - shift) = s.last_b.tail(n - shift);
  s.guess_r.head(n - shift) = s.last_r.tail(n - shift);
  for (int j = n - shift; j < n; ++j) {  // the last stage repeated
    s.guess_x(j) = s.last_x(n - m + (j % m));
    s.guess_b(j) = s.last_b(n - m + (j % m));
    s.guess_r(j) = s.last_r(n - m + (j % m));
  }
  return s.solve(problem, false, result);
}

const ActiveSet& RateLimitedSolver::active_set() const { return impl_->active_set; }
const RateLimitedSolver::Stats& RateLimitedSolver::stats() const { return impl_->stats; }
void RateLimitedSolver::reset_stats() { impl_->stats = {}; }
const Settings& RateLimitedSolver::settings() const { return impl_->settings; }
Settings& RateLimitedSolver::settings() { return impl_->settings; }

}  // namespace cdpr::qp
