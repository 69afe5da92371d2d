// Primal active-set method for bounds plus first-difference rows (see the header).
//
// The parts, each in src/qp/rate_limited/:
//   - working_set: the sides of the active constraints and the segments they cut the chains
//     into (which variables are fixed, which move together as one reduced variable), and the
//     feasible starting point;
//   - reduced_factor: the reduced Hessian SᵀHS of the free segments and its Cholesky factor,
//     edited per working-set change and kept across solves, with the CG refinement for a new H;
//   - multipliers: y from the gradient by partial sums along each segment, and the one to drop.
// This file is the iteration that ties them together (run()) and the certificate.
#include "cdpr/qp/rate_limited_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/qp/kkt.hpp"
#include "rate_limited/multipliers.hpp"
#include "rate_limited/reduced_factor.hpp"
#include "rate_limited/working_set.hpp"

namespace cdpr::qp {

namespace {

// Step directions below this fraction of the largest component are rounding noise in the ratio
// test (their constraint would otherwise block with a meaningless step length).
constexpr double kDirectionTolerance = 1e-13;
// An answer whose certificate is worse than this is not reported as solved.
constexpr double kCertificateLimit = 1e-6;
// After this many working-set changes in one solve, more are likely (the plan is moving): an
// exact factor then pays for itself, each later change costs two triangular solves instead of a
// few CG iterations.
constexpr int kRefactorAfterChanges = 2;
// Drops in a row whose step no constraint blocked before the method drops several constraints
// at once (the most wrong ones: 2, then 4, … up to kMostDropsAtOnce). A hot start that kept many
// bounds the plan has since left (the strong gust's recovery: 80 drops, each followed by a full
// step) then takes a few steps, not one per drop; a block returns to one drop at a time, the
// usual method, so noise's drop-and-block pivots are unchanged.
constexpr int kDropsBeforeBatching = 3;
constexpr int kMostDropsAtOnce = 16;

}  // namespace

struct RateLimitedSolver::Impl {
  Impl(int stages, int block, Settings s)
      : shape{stages, block, stages * block}, settings(s), working_set(shape), factor(shape) {
    const int n = shape.size;
    limits.resize(n);
    multipliers.resize(n);
    for (VectorX* v : {&x, &gradient, &gradient_now, &pending_step, &step, &reach_lower,
                       &reach_upper, &guess_x, &last_x})
      v->setZero(n);
    for (Eigen::VectorXi* v : {&moving, &pending_list, &pending_mark}) v->setZero(n);
    for (ActiveSet* set : {&guess_set, &last_set, &active_set}) {
      set->bounds.setZero(n);
      set->rows.setZero(n);
    }
    // The certificate's scratch at its final sizes, so that no solve allocates.
    for (VectorX* v :
         {&kkt_workspace.Hx, &kkt_workspace.At_y, &kkt_workspace.Aeqt_y, &kkt_workspace.Ax})
      v->setZero(n);
  }

  rate_limited::Shape shape;
  Settings settings;
  const Problem* problem = nullptr;  //!< the problem of the running solve
  rate_limited::Limits limits;
  rate_limited::WorkingSet working_set;
  rate_limited::ReducedFactor factor;
  rate_limited::Multipliers multipliers;

  VectorX x;                //!< the iterate (feasible throughout)
  VectorX gradient;         //!< G = Hx + g at x
  double dual_scale = 1.0;  //!< max(1, ‖Hx‖∞, ‖g‖∞) when G was last computed afresh
  VectorX pending_step;     //!< Σ α·p of the steps not yet in G (0 but at pending_list)
  Eigen::VectorXi pending_list, pending_mark;  //!< the variables they moved; 1 at those
  int num_pending = 0;
  VectorX gradient_now;    //!< current_gradient()'s G on the changed chains
  VectorX step;            //!< p = S·Δz, the step of every variable (0 but at `moving`)
  Eigen::VectorXi moving;  //!< the variables of the free segments (num_moving of them)
  int num_moving = 0;
  VectorX reach_lower, reach_upper;  //!< make_feasible's intervals
  int iterations = 0;                //!< working-set changes of the running solve

  VectorX guess_x;  //!< the starting point the entry points give
  ActiveSet guess_set;
  bool have_last = false;  //!< last_x / last_set hold an answer to hot-start from
  VectorX last_x;
  ActiveSet last_set;
  ActiveSet active_set;        //!< the working set at the end of the last solve
  KktWorkspace kkt_workspace;  //!< the certificate's scratch; Hx = H·x while product_at_x
  bool product_at_x = false;

  void compute_gradient() {
    const Problem& P = *problem;
    for (int k = 0; k < num_pending; ++k) {  // G afresh: the pending steps are in x
      pending_step(pending_list(k)) = 0.0;
      pending_mark(pending_list(k)) = 0;
    }
    num_pending = 0;
    // H·x kept for the certificate: computed afresh here, it is the certificate's own product
    // while x stays where it is.
    VectorX& Hx = kkt_workspace.Hx;
    Hx.noalias() = P.H * x;
    product_at_x = true;
    dual_scale = std::max({1.0, Hx.lpNorm<Eigen::Infinity>(), P.g.lpNorm<Eigen::Infinity>()});
    gradient = Hx + P.g;
  }

  //! Adds (side ≠ 0) or drops constraint `id` (bound j as j, row j as n + j), re-cuts the
  //! segments; false when that was the last iteration allowed.
  bool change_working_set(int id, int side) {
    working_set.change(id, side, limits, x);  // re-cutting a chain may move x by rounding
    product_at_x = false;
    return ++iterations < settings.max_iterations;
  }

  //! x moved by α·p: G is brought up to date lazily (flush_gradient()), because a step that a
  //! constraint blocks is followed by another step, and only the gradient at the members of the
  //! segments that constraint creates is needed before it (current_gradient()).
  void record_step(double alpha) {
    product_at_x = false;
    for (int k = 0; k < num_moving; ++k) {
      const int j = moving(k);
      if (!pending_mark(j)) pending_mark(j) = 1, pending_list(num_pending++) = j;
      pending_step(j) += alpha * step(j);
    }
  }

  //! G += H·Δx for the steps Δx recorded since the last flush. H·Δx is a sum of H's columns at
  //! the variables that moved: a few columns when most segments are fixed, so the product skips
  //! the others when that is cheaper.
  void flush_gradient() {
    if (num_pending == 0) return;
    const MatrixX& H = problem->H;
    if (2 * num_pending > shape.size) {
      gradient.noalias() += H * pending_step;
    } else {
      // Four columns per pass over G (one pass per column would stream G through memory each
      // time).
      int k = 0;
      for (; k + 4 <= num_pending; k += 4) {
        const int j0 = pending_list(k), j1 = pending_list(k + 1), j2 = pending_list(k + 2),
                  j3 = pending_list(k + 3);
        gradient += pending_step(j0) * H.col(j0) + pending_step(j1) * H.col(j1) +
                    pending_step(j2) * H.col(j2) + pending_step(j3) * H.col(j3);
      }
      for (; k < num_pending; ++k)
        gradient += pending_step(pending_list(k)) * H.col(pending_list(k));
    }
    for (int k = 0; k < num_pending; ++k) {
      pending_step(pending_list(k)) = 0.0;
      pending_mark(pending_list(k)) = 0;
    }
    num_pending = 0;
  }

  //! G up to date where the next sync reads it: at the members of the changed chains' free
  //! segments that have no reduced variable yet (a segment that only became fixed needs none),
  //! without flushing: one column of H per member, against the pending steps.
  const VectorX& current_gradient() {
    if (num_pending == 0) return gradient;
    const MatrixX& H = problem->H;
    const int N = shape.stages, m = shape.chains;
    for (int k = 0; k < working_set.num_changed_chains(); ++k) {
      const int chain = working_set.changed_chain(k);
      for (int s = 0, j = chain; s < N; ++s, j += m) {
        const int first = working_set.free_segment_of(j);
        if (first < 0) continue;
        const int u = factor.position_of_segment(first);
        const int last = shape.at(working_set.last_stage_of_segment(first), chain);
        if (u >= 0 && factor.last_index(u) == last) continue;  // kept as it is
        gradient_now(j) = gradient(j) + H.col(j).dot(pending_step);
      }
    }
    return gradient_now;
  }

  //! p = S·Δz: every member of a free segment moves with its reduced variable. Lists the moving
  //! variables, so that the ratio test and the updates visit them alone; p stays 0 elsewhere.
  void expand_step(const VectorX& dz) {
    for (int k = 0; k < num_moving; ++k) step(moving(k)) = 0.0;  // the last step's
    num_moving = 0;
    const int m = shape.chains;
    for (int u = 0; u < factor.size(); ++u) {
      const int last = factor.last_index(u);
      for (int j = factor.first_index(u); j <= last; j += m) {
        step(j) = dz(u);
        moving(num_moving++) = j;
      }
    }
  }

  //! Longest step α ≤ 1 along p that keeps x feasible, over the constraints p moves: the bounds
  //! of the moving variables and the inactive rows at either end of them. `block`: the
  //! constraint that stops it (bound j as j, row j as n + j; −1 none) and the side it meets.
  double ratio_test(int& block, int& block_side) const {
    const int n = shape.size, m = shape.chains;
    double largest = 0.0;
    for (int k = 0; k < num_moving; ++k) largest = std::max(largest, std::abs(step(moving(k))));
    const double tiny = kDirectionTolerance * largest;
    double alpha = 1.0;
    block = -1;
    block_side = 0;
    // Row j = x_j − x_{j−m} (x_j alone for j < m) moving by d.
    auto row = [&](int j, double d) {
      if (working_set.row_side(j) != 0 || std::abs(d) <= tiny) return;
      const double bound = d < 0.0 ? limits.row_lower(j) : limits.row_upper(j);
      if (!std::isfinite(bound)) return;
      const double value = j >= m ? x(j) - x(j - m) : x(j);
      const double a = std::max(0.0, (bound - value) / d);
      if (a < alpha) alpha = a, block = n + j, block_side = d < 0.0 ? -1 : 1;
    };
    for (int k = 0; k < num_moving; ++k) {
      const int j = moving(k);
      const double pj = step(j);
      if (std::abs(pj) > tiny) {
        const double bound = pj < 0.0 ? limits.bound_lower(j) : limits.bound_upper(j);
        if (std::isfinite(bound)) {
          const double a = std::max(0.0, (bound - x(j)) / pj);
          if (a < alpha) alpha = a, block = j, block_side = pj < 0.0 ? -1 : 1;
        }
      }
      row(j, j >= m ? pj - step(j - m) : pj);
      // The row above, unless its own variable moves (then it is visited with it).
      if (j + m < n && step(j + m) == 0.0) row(j + m, -pj);
    }
    return alpha;
  }

  // ---- The active-set iteration ----------------------------------------------------------------

  Status run(bool new_hessian) {
    iterations = 0;
    working_set.rebuild(limits, x);
    compute_gradient();
    bool fresh = new_hessian, first_sync = true;
    bool after_drop = false;
    int unblocked_drops = 0;  // drops in a row whose step nothing blocked
    for (;;) {
      if (!factor.sync(working_set, problem->H, fresh, current_gradient()))
        return Status::numerical_failure;
      // The factor carries the reduced gradient Sᵀ(Hx + g) from here on (see reduced_factor.hpp).
      if (first_sync) factor.load_rhs(gradient);
      working_set.clear_changed_chains();
      fresh = false;
      first_sync = false;
      if (working_set.num_free() > 0) {
        // The step Δz = −R⁻¹·Sᵀ(Hx + g).
        if (!factor.solve(iterations >= kRefactorAfterChanges, dual_scale))
          return Status::numerical_failure;
        expand_step(factor.solution());
        int block = -1, block_side = 0;
        const double alpha = ratio_test(block, block_side);
        if (alpha > 0.0) {  // a degenerate step (a constraint blocks at once) moves nothing
          for (int k = 0; k < num_moving; ++k) x(moving(k)) += alpha * step(moving(k));
          record_step(alpha);
          factor.scale_rhs(1.0 - alpha);
        }
        if (after_drop) unblocked_drops = block >= 0 ? 0 : unblocked_drops + 1;
        if (block >= 0) unblocked_drops = 0;
        after_drop = false;
        if (block >= 0) {
          if (!change_working_set(block, block_side)) {
            compute_gradient();
            return Status::iteration_limit;
          }
          continue;
        }
      }
      flush_gradient();
      const int drop = multipliers.compute(working_set, limits, gradient, dual_scale);
      if (drop < 0) {
        if (iterations > 0) {  // G was updated along the way: the multipliers from a fresh one
          compute_gradient();
          multipliers.compute(working_set, limits, gradient, dual_scale);
        }
        return Status::solved;
      }
      after_drop = true;
      const int batch = unblocked_drops >= kDropsBeforeBatching
                            ? std::min(kMostDropsAtOnce, 1 << std::min(unblocked_drops - 1, 8))
                            : 1;
      const int count = batch > 1 ? multipliers.select_most_wrong(batch) : 1;
      for (int k = 0; k < count; ++k) {
        if (!change_working_set(batch > 1 ? multipliers.wrong_id(k) : drop, 0)) {
          compute_gradient();
          return Status::iteration_limit;
        }
      }
    }
  }

  Status solve(const Problem& P, bool any_side, Result& result) {
    const auto start = std::chrono::steady_clock::now();
    const int n = shape.size, m = shape.chains;
    if (P.num_variables() != n || P.num_rows() != n || P.num_equalities() != 0 || P.H.rows() != n ||
        P.H.cols() != n || P.lb.size() != n || P.ub.size() != n || P.lA.size() != n ||
        P.uA.size() != n)
      throw ArgumentError("qp::RateLimitedSolver::solve: problem sizes differ from the solver's (" +
                          std::to_string(n) + " variables and rate rows, no equalities)");
    if (!P.g.allFinite() || P.lb.array().isNaN().any() || P.ub.array().isNaN().any() ||
        P.lA.array().isNaN().any() || P.uA.array().isNaN().any())
      throw ArgumentError("qp::RateLimitedSolver::solve: g is not finite or a bound is NaN");
    problem = &P;
    limits.load(P);
    product_at_x = false;
    // The drop rule's scale: a wrong-signed |y| over √H_jj (see multipliers.hpp).
    for (int j = 0; j < n; ++j) {
      const double curvature = P.H(j, j);
      multipliers.drop_scale(j) =
          curvature > 0.0 && std::isfinite(curvature) ? 1.0 / std::sqrt(curvature) : 1.0;
    }
    Status status;
    iterations = 0;
    if (!rate_limited::make_feasible(shape, limits, guess_x, reach_lower, reach_upper, x)) {
      status = Status::infeasible;
      for (int j = 0; j < n; ++j)
        x(j) = std::clamp(guess_x(j), limits.bound_lower(j),
                          std::max(limits.bound_lower(j), limits.bound_upper(j)));
      working_set.clear();
      compute_gradient();
      multipliers.clear();
    } else {
      working_set.select_active(limits, x, guess_set.bounds, guess_set.rows, any_side);
      status = run(true);
      flush_gradient();  // a run that stopped early may have steps pending
      if (status == Status::iteration_limit || status == Status::numerical_failure)
        multipliers.compute(working_set, limits, gradient, dual_scale);
    }
    result.status = status;
    result.x = x;
    result.y_bounds = multipliers.bounds;
    result.y_rows = multipliers.rows;
    result.y_eq.resize(0);
    result.iterations = iterations;
    result.objective = 0.5 * x.dot(gradient + P.g);
    if (settings.compute_certificate) {
      // A·x and Aᵀ·y of the first-difference rows by their structure (A as documented above;
      // has_rate_structure checks a given A once).
      VectorX& Ax = kkt_workspace.Ax;
      VectorX& At_y = kkt_workspace.At_y;
      for (int j = 0; j < n; ++j) {
        Ax(j) = j >= m ? result.x(j) - result.x(j - m) : result.x(j);
        At_y(j) = j + m < n ? result.y_rows(j) - result.y_rows(j + m) : result.y_rows(j);
      }
      result.kkt =
          product_at_x
              ? kkt_certificate_given_products(P, result.x, result.y_bounds, result.y_rows,
                                               result.y_eq, kkt_workspace)
              : kkt_certificate_given_row_products(P, result.x, result.y_bounds, result.y_rows,
                                                   result.y_eq, kkt_workspace);
      if (status == Status::solved && !(result.kkt.max_relative() <= kCertificateLimit))
        result.status = Status::numerical_failure;
    }
    if (result.status == Status::solved && !x.allFinite())
      result.status = Status::numerical_failure;
    active_set.bounds = working_set.bound_side;
    active_set.rows = working_set.row_side;
    have_last = result.status == Status::solved || result.status == Status::iteration_limit;
    if (have_last) {
      last_x = x;
      last_set.bounds = working_set.bound_side;
      last_set.rows = working_set.row_side;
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
  for (int j = 0; j < s.shape.size; ++j) {
    const Eigen::Index i = j % s.shape.chains;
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
  if (guess.size() != s.shape.size || guess_set.bounds.size() != s.shape.size ||
      guess_set.rows.size() != s.shape.size)
    throw ArgumentError("qp::RateLimitedSolver::solve: the guess has the wrong sizes");
  s.guess_x = guess;
  s.guess_set.bounds = guess_set.bounds;
  s.guess_set.rows = guess_set.rows;
  return s.solve(problem, false, result);
}

Status RateLimitedSolver::solve_shifted(const Problem& problem, Result& result, int stages) {
  Impl& s = *impl_;
  if (!s.have_last) return solve(problem, result);
  const int m = s.shape.chains, n = s.shape.size;
  const int shift = std::clamp(stages, 0, s.shape.stages - 1) * m;
  s.guess_x.head(n - shift) = s.last_x.tail(n - shift);
  s.guess_set.bounds.head(n - shift) = s.last_set.bounds.tail(n - shift);
  s.guess_set.rows.head(n - shift) = s.last_set.rows.tail(n - shift);
  for (int j = n - shift; j < n; ++j) {  // the last stage repeated
    s.guess_x(j) = s.last_x(n - m + (j % m));
    s.guess_set.bounds(j) = s.last_set.bounds(n - m + (j % m));
    s.guess_set.rows(j) = s.last_set.rows(n - m + (j % m));
  }
  return s.solve(problem, false, result);
}

const ActiveSet& RateLimitedSolver::active_set() const { return impl_->active_set; }
const RateLimitedSolver::Stats& RateLimitedSolver::stats() const { return impl_->factor.stats(); }
void RateLimitedSolver::reset_stats() { impl_->factor.reset_stats(); }
const Settings& RateLimitedSolver::settings() const { return impl_->settings; }
Settings& RateLimitedSolver::settings() { return impl_->settings; }

}  // namespace cdpr::qp
