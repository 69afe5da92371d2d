#pragma once
// The working set of qp::RateLimitedSolver and the chains it cuts into segments (private to the
// solver; the method is described in include/cdpr/qp/rate_limited_solver.hpp).
//
// Indexing: variable / row j = k·m + i (stage k, chain i). Row j ≥ m is x_j − x_{j−m}, row j < m
// is x_j alone (its limits carry x_{−1} ± r).
//
// Segments: along chain i, stages a…b joined by active rows a+1…b. Within a segment
// x_s = z + offset_s with offset_a = 0 and offset_s = offset_{s−1} + (active side value of row
// s). A segment is fixed by at most one constraint (an active bound on one of its variables, or
// the active stage-0 row when a = 0); every other segment is free, one reduced variable z. The
// working set stays linearly independent by construction: variables of a fixed segment never
// move, so a constraint that blocks a step always touches a free segment (it fixes it, or joins
// it to a neighbour); a dependent constraint found in a starting set is simply left out.
#include <Eigen/Core>

#include "cdpr/core/types.hpp"
#include "cdpr/qp/problem.hpp"

namespace cdpr::qp::rate_limited {

//! N stages of m chains: n = N·m variables and as many rate rows.
struct Shape {
  int stages = 0;  //!< N
  int chains = 0;  //!< m, the block size
  int size = 0;    //!< n = N·m
  int at(int stage, int chain) const { return stage * chains + chain; }
};

//! The problem's limits with every non-bound (|v| ≥ kInfinity) as ±∞, so that comparisons need no
//! is_bound() test.
struct Limits {
  VectorX bound_lower, bound_upper;  //!< lb, ub (variables)
  VectorX row_lower, row_upper;      //!< lA, uA (rate rows)

  void resize(int n);
  void load(const Problem& problem);
  //! True when the bound (row) j has no room: lower = upper, so its multiplier may take any sign.
  bool bound_is_equality(int j) const { return bound_lower(j) == bound_upper(j); }
  bool row_is_equality(int j) const { return row_lower(j) == row_upper(j); }
};

class WorkingSet {
 public:
  explicit WorkingSet(const Shape& shape);

  //! Per variable (bound) and per row: −1 lower side active, +1 upper side, 0 inactive.
  Eigen::VectorXi bound_side, row_side;

  double active_row_value(int j, const Limits& limits) const {
    return row_side(j) < 0 ? limits.row_lower(j) : limits.row_upper(j);
  }
  double active_bound_value(int j, const Limits& limits) const {
    return bound_side(j) < 0 ? limits.bound_lower(j) : limits.bound_upper(j);
  }

  //! Starting sides: the constraints of the guess (or of either side when `any_side`) that hold
  //! with equality at x, to a relative 1e-9.
  void select_active(const Limits& limits, const VectorX& x, const Eigen::VectorXi& guess_bounds,
                     const Eigen::VectorXi& guess_rows, bool any_side);
  void clear();

  //! Finds the segments of the current sides on every chain: leaves out dependent constraints,
  //! snaps x onto the working set (exact equalities).
  void rebuild(const Limits& limits, VectorX& x);
  //! The same on one chain, after a change of a constraint of it (the others keep their segments).
  void rebuild_chain(int chain, const Limits& limits, VectorX& x);
  //! Side of bound j (j < n) or row j − n (j ≥ n) set to `side`, and its chain rebuilt.
  void change(int id, int side, const Limits& limits, VectorX& x);

  // ---- The segments, as the last rebuild left them ----
  //! Free segments over all chains.
  int num_free() const { return num_free_; }
  //! The free segment variable j belongs to, named by its first member's index; −1 when fixed.
  int free_segment_of(int j) const { return free_segment_of_(j); }
  //! Last stage of the segment whose first member is j.
  int last_stage_of_segment(int j) const { return segment_last_(j); }

  //! Chains rebuilt since clear_changed_chains(), in the order they changed.
  int num_changed_chains() const { return num_changed_; }
  int changed_chain(int k) const { return changed_list_(k); }
  bool chain_changed(int i) const { return changed_(i) != 0; }
  void clear_changed_chains();

  const Shape& shape() const { return shape_; }

 private:
  Shape shape_;
  VectorX offset_;  //!< x_s − z of each variable's segment (see the file comment)
  Eigen::VectorXi free_segment_of_;
  Eigen::VectorXi segment_last_;   //!< at a segment's first member: its last stage
  Eigen::VectorXi free_in_chain_;  //!< free segments per chain
  int num_free_ = 0;
  Eigen::VectorXi changed_, changed_list_;
  int num_changed_ = 0;
};

//! Feasible point nearest to `guess` along each chain: forward intervals of the reachable values
//! (into reach_lower/reach_upper, n each), then a backward clip into x. False when some chain
//! admits no point (decided exactly by this interval propagation).
bool make_feasible(const Shape& shape, const Limits& limits, const VectorX& guess,
                   VectorX& reach_lower, VectorX& reach_upper, VectorX& x);

}  // namespace cdpr::qp::rate_limited
