#pragma once
// The reduced Hessian of qp::RateLimitedSolver's free segments and its persistent Cholesky
// factor (private to the solver).
//
// The reduced variables are the free segments in the order they joined ("factor order"), with
// the reduced Hessian R = SᵀHS (S: each column sums the members of one segment; R kept in its
// lower triangle) and a Cholesky factor L. They outlive a working set and a solve: sync()
// matches them to the segments WorkingSet::rebuild() found, with edits instead of a fresh
// factorisation:
//   - a variable whose segment is gone is removed: its row and column leave L, whose trailing
//     block takes a rank-1 update with the removed column;
//   - a new segment is appended: L is bordered with one row (one forward substitution).
// L·Lᵀ = R exactly while exact(); a new H makes L the factor of an earlier R, which then
// preconditions conjugate gradients on the new one (solve()).
//
// It also carries the reduced right-hand side r = −Sᵀ(Hx + g) and, while L is exact, its forward
// solve w = L⁻¹·r through the same edits (a removal rotates w with the Givens rotations that
// update L, an append borders it with one entry), and a step of length α along R⁻¹·r scales both
// by 1 − α (Sᵀ H S Δz = r). A step direction Δz = L⁻ᵀ·w is then one triangular solve, not two.
#include <Eigen/Core>

#include "cdpr/core/types.hpp"
#include "cdpr/qp/rate_limited_solver.hpp"
#include "working_set.hpp"

namespace cdpr::qp::rate_limited {

class ReducedFactor {
 public:
  using Stats = RateLimitedSolver::Stats;

  explicit ReducedFactor(const Shape& shape);

  //! Brings the reduced variables in line with the free segments of `working_set` on the chains
  //! it rebuilt since its last clear_changed_chains() (all of them before the first sync of a
  //! solve): removes the stale ones, appends the new ones (or refactorises when they are
  //! many), and, when `new_hessian` (H differs from the one R was computed with), recomputes R
  //! for H, leaving L as the preconditioner. False when a refactorisation failed.
  //! `gradient` (G = Hx + g) gives r at the new reduced variables.
  bool sync(const WorkingSet& working_set, const MatrixX& H, bool new_hessian,
            const VectorX& gradient);
  //! r = −SᵀG afresh for every reduced variable (and w to be recomputed).
  void load_rhs(const VectorX& gradient);
  //! r and w after a step of length α along the last solution: both times (1 − α).
  void scale_rhs(double factor) {
    rhs_.head(size_) *= factor;
    forward_.head(size_) *= factor;
  }

  //! Number of reduced variables (= the working set's free segments after sync()).
  int size() const { return size_; }
  //! Factor position of the free segment whose first member is `first` (valid after sync()).
  int position_of_segment(int first) const { return position_by_first_index_(first); }
  //! Members of reduced variable u: indices first_index(u), + m, …, last_index(u).
  int first_index(int u) const { return first_index_(u); }
  int last_index(int u) const { return shape_.at(last_stage_(u), chain_(u)); }
  //! Σ of v over the members of reduced variable u (stages first…last of its chain).
  double gather(const double* v, int u) const;

  //! Solves R·solution = r (the carried right-hand side) to 1e-11 of max(dual_scale, ‖r‖∞):
  //! directly when L is exact (one triangular solve with the carried w), else by CG
  //! preconditioned with L, refactorising when they do not converge within a few iterations or
  //! when `want_exact`. False on a numerical failure.
  bool solve(bool want_exact, double dual_scale);
  const VectorX& solution() const { return solution_; }

  const Stats& stats() const { return stats_; }
  void reset_stats() { stats_ = {}; }

 private:
  void compute_column(int v, int begin, int end);
  bool refactor();
  void append(const WorkingSet& working_set, int first, bool bulk, const VectorX& gradient);
  void remove(int u);
  //! v ← (L·Lᵀ)⁻¹·v on the first size() entries.
  void apply_factor_inverse(VectorX& v) const;

  Shape shape_;
  const MatrixX* hessian_ = nullptr;  //!< H of the current sync (R's columns are gathered from it)

  // The reduced variables in factor order: chain, first and last stage, first member's index.
  int size_ = 0;
  int num_multi_member_ = 0;  //!< of which segments of more than one variable
  Eigen::VectorXi chain_, first_stage_, last_stage_, first_index_;
  Eigen::VectorXi position_by_first_index_;  //!< n: position of the variable starting at j, or −1

  MatrixX reduced_hessian_;  //!< R, lower triangle, size()×size() used
  MatrixX cholesky_;         //!< L, lower
  bool exact_ = false;       //!< L·Lᵀ = R
  bool broken_ = false;      //!< a bordering step lost positive definiteness: refactorise

  VectorX rhs_;      //!< r = −SᵀG in factor order
  VectorX forward_;  //!< w = L⁻¹·r while forward_valid_
  bool forward_valid_ = false;
  VectorX solution_;
  // Conjugate gradients: residual, preconditioned residual, direction, R·direction.
  VectorX cg_residual_, cg_preconditioned_, cg_direction_, cg_product_;
  VectorX edit_scratch_;   //!< the bordering row / the removed column
  VectorX summed_column_;  //!< H's columns summed over a multi-member segment

  Stats stats_;
};

}  // namespace cdpr::qp::rate_limited
