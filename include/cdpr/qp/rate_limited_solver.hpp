#pragma once
//! A structured primal active-set QP solver for bounds plus first-difference ("rate") rows:
//!
//!   minimise ½xᵀHx + gᵀx   s.t.   lb ≤ x ≤ ub,
//!                                 lA_j ≤ x_{k,i}            ≤ uA_j   (stage k = 0, x_{−1} in
//!                                 lA/uA) lA_j ≤ x_{k,i} − x_{k−1,i} ≤ uA_j   (stages k = 1 … N−1)
//!
//! with x = [x_0; …; x_{N−1}] in N blocks of size m and row j = k·m + i. In qp::Problem form
//! A = [I; −I I; …] (n×n, row j has +1 at j and −1 at j − m for j ≥ m): exactly the rows the
//! MPC's last_problem() exposes. H must be positive definite (dense, any values).
//!
//! Why a primal method: every iterate is feasible, so a capped solve still returns an admissible
//! point (Status::iteration_limit, the documented early exit), and a hot start from the previous
//! receding-horizon answer needs few working-set changes. The working set is solved by
//! substitution, not by a factorisation of the constraints: an active row ties x_{k,i} to
//! x_{k−1,i}, so the variables of one index i form chains ("segments"); a segment with an active
//! bound (or an active stage-0 row) is fixed, every other segment is one reduced variable. The
//! multipliers follow from the gradient Hx + g by a back-substitution along each segment.
//!
//! The reduced Hessian SᵀHS (sums of rows and columns of H) is never refactorised per
//! iteration. Its Cholesky factor persists across solves and working-set changes: a freed
//! segment borders it with one row, a fixed or merged one is deleted by a rank-1 update; and
//! when H has changed since (the next receding-horizon step), the old factor preconditions
//! conjugate gradients on the new SᵀHS, refactorised only when they do not converge within a few
//! iterations or many constraints change in one solve. Every answer is still the exact minimiser
//! of this problem: the reduced systems are solved to 1e-11 of the dual scale and the KKT
//! certificate is computed from scratch (stats() counts the work).
//!
//! The workspace is sized in the constructor; solve() allocates nothing.
#include <memory>

#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/problem.hpp"
#include "cdpr/qp/result.hpp"
#include "cdpr/qp/settings.hpp"

namespace cdpr::qp {

class RateLimitedSolver {
 public:
  //! Problems of num_stages blocks of block_size variables (n = N·m, n rate rows, no equalities).
  //! Throws cdpr::ArgumentError on sizes < 1 or invalid settings.
  RateLimitedSolver(int num_stages, int block_size, Settings settings = {});
  ~RateLimitedSolver();
  RateLimitedSolver(RateLimitedSolver&&) noexcept;
  RateLimitedSolver& operator=(RateLimitedSolver&&) noexcept;

  //! True when `problem` has this solver's class: sizes n, n rows, no equalities, A exactly the
  //! first-difference matrix above. O(n²); call once when A is constant (the MPC's is).
  static bool has_rate_structure(const Problem& problem, int block_size);

  //! Cold start: from every stage at the centre of the stage-0 row window (else at a bound),
  //! made feasible, with every constraint that holds with equality there in the working set. Only
  //! the sizes and NaN-free g and bounds are checked per call (not A's structure: see
  //! has_rate_structure). Status::infeasible when the bounds and rows admit no point (decided
  //! exactly by interval propagation along each chain).
  Status solve(const Problem& problem, Result& result);

  //! Start from `guess` (any values, n) made feasible by one clipping pass, with the constraints
  //! of `guess_set` that hold with equality at that point as the initial working set.
  Status solve(const Problem& problem, const VectorX& guess, const ActiveSet& guess_set,
               Result& result);

  //! Hot start for the next receding-horizon step: the last answer and working set shifted by
  //! `stages` stages (0: as they were; the last stage repeated), then as above. Cold start when
  //! there is no answer yet or the last solve did not end solved / at the iteration limit.
  Status solve_shifted(const Problem& problem, Result& result, int stages = 1);

  //! Working set at the end of the last solve (−1 lower, +1 upper, 0 inactive; rows in A's order).
  const ActiveSet& active_set() const;

  //! Work counters of the reduced factor, cumulative since construction (or reset_stats()):
  //! how each working set's reduced Hessian SᵀHS was solved. Every solve recomputes SᵀHS for
  //! the current H; the Cholesky factor of an earlier step's SᵀHS preconditions conjugate
  //! gradients on it, and is refactorised only when they do not converge within a few
  //! iterations. A working-set change edits the factor: a freed segment appends a row, a fixed
  //! or merged one is removed by a rank-1 update.
  struct Stats {
    long long refactorizations = 0;  //!< full Cholesky factorisations
    long long appends = 0;           //!< rows bordered onto the factor
    long long removals = 0;          //!< rows deleted from the factor
    long long pcg_iterations = 0;    //!< preconditioned CG iterations (one product SᵀHS·v each)
  };
  const Stats& stats() const;
  void reset_stats();

  const Settings& settings() const;
  Settings& settings();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cdpr::qp
