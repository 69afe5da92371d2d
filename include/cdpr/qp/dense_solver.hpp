#pragma once
//! cdpr's dense convex QP solver: a dual active-set method (Goldfarb–Idnani) on the Cholesky
//! factor of H, with the active set kept in a QR factorisation updated by Givens rotations.
//! Exact answers (a vertex of the active set, not an interior approximation), certified
//! infeasibility (an unbounded dual step), and warm start from a previous active set.
//!
//! The workspace is sized in the constructor; solve() allocates nothing for problems of that size.
#include <memory>

#include "cdpr/qp/problem.hpp"
#include "cdpr/qp/result.hpp"
#include "cdpr/qp/settings.hpp"

namespace cdpr::qp {

//! Which constraints were active at a solution, for warm starts: per constraint −1 (lower bound
//! active), +1 (upper bound), 0 (inactive). Equalities are always active and not listed.
struct ActiveSet {
  Eigen::VectorXi bounds;  //!< n
  Eigen::VectorXi rows;    //!< m
  int size() const;
};

class DenseSolver {
 public:
  DenseSolver(int num_variables, int num_rows, int num_equalities, Settings settings = {});
  ~DenseSolver();
  DenseSolver(DenseSolver&&) noexcept;
  DenseSolver& operator=(DenseSolver&&) noexcept;

  //! Solves the problem (sizes must match the constructor; throws cdpr::ArgumentError otherwise).
  //! `result` is resized once and reused. The returned status equals result.status.
  Status solve(const Problem& problem, Result& result);

  //! Like solve(), trying the constraints of `guess` first (warm start). The answer is the same
  //! exact optimum; only the path (and the time) changes.
  Status solve(const Problem& problem, const ActiveSet& guess, Result& result);

  //! Active set of the last solve.
  const ActiveSet& active_set() const;

  const Settings& settings() const;
  Settings& settings();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cdpr::qp
