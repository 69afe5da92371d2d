#pragma once
// The multipliers of qp::RateLimitedSolver's working set, from the gradient G = Hx + g alone
// (private to the solver).
//
// Stationarity H x + g + y_b + Aᵀy_r = 0 reads, at x_s: G_s + y_b(s) + y_r(s) − y_r(s+1) = 0.
// With y_r = 0 on the inactive rows around a segment this gives the multipliers by partial sums
// of G along the segment: rows above the fixing stage f from the top (y_r(s) = −Σ_{t≥s} G_t),
// rows at or below it from the bottom (y_r(s) = Σ_{a≤t<s} G_t), and the fixing constraint takes
// −Σ_segment G. A free segment needs Σ_segment G = 0: the reduced gradient, zero at the minimiser
// of the equality-constrained subproblem.
#include "cdpr/core/types.hpp"
#include "working_set.hpp"

namespace cdpr::qp::rate_limited {

struct Multipliers {
  VectorX bounds;  //!< y_b, n (OSQP signs: < 0 on an active lower side, > 0 on an upper one)
  VectorX rows;    //!< y_r, n
  //! n: the constraint to drop is the one with the largest wrong-signed |y|·drop_scale(j) (bound
  //! j or row j). With 1/√H_jj that is about the largest first-order decrease of the objective
  //! along the variable the drop frees (y²/(2·H_jj) for a single free variable) rather than the
  //! largest |y|: on the strong gust's recovery fewer of the bounds a hot start added come back.
  //! Which constraints count as wrong (and so when the point is optimal) does not depend on it.
  VectorX drop_scale;

  void resize(int n);
  void clear();
  //! From G along the segments of `working_set` (its sides; rebuild() need not have run).
  //! Returns the working-set constraint whose multiplier has the most wrong sign (scaled by
  //! drop_scale), of those wrong beyond a 1e-11
  //! fraction of `dual_scale` (rounding is no reason to drop, and dropping on it could cycle):
  //! bound j as j, row j as n + j; −1 when every sign is right (the point is optimal). A
  //! constraint with lower = upper has no wrong sign.
  int compute(const WorkingSet& working_set, const Limits& limits, const VectorX& gradient,
              double dual_scale);

  //! After compute(): puts the `count` (or fewer) constraints with the most wrong signs first in
  //! wrong_ids() (ids as compute() returns them, most wrong first); returns how many.
  int select_most_wrong(int count);
  int wrong_id(int k) const { return wrong_ids_(order_(k)); }

 private:
  // Every constraint compute() found with a wrong sign, and by how much (its |y| on the wrong
  // side times drop_scale); order_ indexes them for the partial sort.
  Eigen::VectorXi wrong_ids_, order_;
  VectorX wrongness_;
  int num_wrong_ = 0;
};

}  // namespace cdpr::qp::rate_limited
