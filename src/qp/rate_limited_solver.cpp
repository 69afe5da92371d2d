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
    for (Eigen::VectorXi* v :
         {&bstate, &rstate, &seg, &guess_b, &guess_r, &last_b, &last_r, &members, &seg_fill})
      v->setZero(n);
    seg_begin.setZero(n + 1);
    HS.setZero(n, n);
    M.setZero(n, n);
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
  Eigen::VectorXi members, seg_begin, seg_fill;  // free-segment members grouped by segment
  MatrixX HS, M;  // H·S (n×nf) and SᵀHS (nf×nf, factorised in place)
  int nf = 0;     // free segments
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

  Status run() {
    const Problem& P = *problem;
    iterations = 0;
    for (;;) {
      rebuild();
      gradient();
      if (nf > 0) {
        // Reduced Hessian SᵀHS and gradient Sᵀ(Hx + g). Members of the free segments grouped
        // by segment: HS column u is the sum of H's columns of segment u (contiguous, vector
        // adds), M(u, v) the sum of HS(·, v) over segment u (a gather: only the lower triangle,
        // which is all the Cholesky reads).
        int count = 0;
        for (int u = 0; u < nf; ++u) seg_begin(u) = 0;
        for (int j = 0; j < n; ++j)
          if (seg(j) >= 0) ++seg_begin(seg(j));
        for (int u = 0; u < nf; ++u) {
          const int size = seg_begin(u);
          seg_begin(u) = count;
          count += size;
        }
        seg_begin(nf) = count;
        for (int u = 0; u < nf; ++u) seg_fill(u) = seg_begin(u);
        for (int j = 0; j < n; ++j)
          if (seg(j) >= 0) members(seg_fill(seg(j))++) = j;
        const bool singletons = count == nf;
        for (int u = 0; u < nf; ++u) {
          auto column = HS.col(u);
          column = P.H.col(members(seg_begin(u)));
          double gradient_sum = G(members(seg_begin(u)));
          for (int t = seg_begin(u) + 1; t < seg_begin(u + 1); ++t) {
            column += P.H.col(members(t));
            gradient_sum += G(members(t));
          }
          rg(u) = gradient_sum;
        }
        for (int v = 0; v < nf; ++v) {
          const double* hs = HS.col(v).data();
          double* out = M.col(v).data();
          if (singletons) {
            for (int u = v; u < nf; ++u) out[u] = hs[members(u)];
          } else {
            for (int u = v; u < nf; ++u) {
              double sum = 0.0;
              for (int t = seg_begin(u); t < seg_begin(u + 1); ++t) sum += hs[members(t)];
              out[u] = sum;
            }
          }
        }
        Eigen::Ref<MatrixX> reduced(M.topLeftCorner(nf, nf));
        const Eigen::LLT<Eigen::Ref<MatrixX>, Eigen::Lower> llt(reduced);
        if (llt.info() != Eigen::Success) return Status::numerical_failure;
        auto step = dz.head(nf);
        step = -rg.head(nf);
        llt.solveInPlace(step);
        if (!step.allFinite()) return Status::numerical_failure;
        for (int j = 0; j < n; ++j) p(j) = seg(j) >= 0 ? dz(seg(j)) : 0.0;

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
        if (block >= 0) {
          x += alpha * p;
          if (block < n)
            bstate(block) = block_side;
          else
            rstate(block - n) = block_side;
          if (++iterations >= settings.max_iterations) {
            rebuild();
            gradient();
            return Status::iteration_limit;
          }
          continue;
        }
        // Full step: the minimiser of this working set. G + H·p = G + HS·dz.
        x += p;
        G.noalias() += HS.leftCols(nf) * dz.head(nf);
      }
      multipliers();
      const int drop = worst_multiplier();
      if (drop < 0) return Status::solved;
      if (drop < n)
        bstate(drop) = 0;
      else
        rstate(drop - n) = 0;
      if (++iterations >= settings.max_iterations) {
        rebuild();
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
      status = run();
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
      result.kkt =
          kkt_certificate(P, result.x, result.y_bounds, result.y_rows, result.y_eq, kkt_workspace);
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
const Settings& RateLimitedSolver::settings() const { return impl_->settings; }
Settings& RateLimitedSolver::settings() { return impl_->settings; }

}  // namespace cdpr::qp
