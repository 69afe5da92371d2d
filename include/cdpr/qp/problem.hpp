#pragma once
//! A dense convex QP in one canonical form:
//!
//!   minimise   ½ xᵀ H x + gᵀ x
//!   subject to lb ≤ x ≤ ub,  lA ≤ A x ≤ uA,  Aeq x = beq
//!
//! Infinite entries of lb/ub/lA/uA (±inf, or beyond ±kInfinity) mean "no bound". H must be
//! symmetric positive semidefinite; the active-set solver needs it positive definite on the null
//! space of the equalities: otherwise its Cholesky factorisation fails and the solver reports
//! Status::numerical_failure (Settings::regularization adds ρ·I to H when the caller asks).
#include <cmath>

#include "cdpr/core/types.hpp"

namespace cdpr::qp {

//! Bounds at or beyond this magnitude are treated as absent (the QP dump writes ±1e30).
inline constexpr double kInfinity = 1e20;

//! True when `bound` is a real bound (finite and below kInfinity in magnitude).
inline bool is_bound(double bound) { return std::abs(bound) < kInfinity; }

struct Problem {
  MatrixX H;    //!< n×n
  VectorX g;    //!< n
  VectorX lb;   //!< n (may be −inf)
  VectorX ub;   //!< n (may be +inf)
  MatrixX A;    //!< m×n general rows (m may be 0)
  VectorX lA;   //!< m
  VectorX uA;   //!< m
  MatrixX Aeq;  //!< p×n equality rows (p may be 0)
  VectorX beq;  //!< p

  int num_variables() const { return static_cast<int>(g.size()); }
  int num_rows() const { return static_cast<int>(A.rows()); }
  int num_equalities() const { return static_cast<int>(Aeq.rows()); }

  //! An empty problem of the given sizes: H = 0, g = 0, no bounds, rows zero with no bounds.
  static Problem zeros(int num_variables, int num_rows = 0, int num_equalities = 0);

  //! Throws cdpr::ArgumentError on inconsistent sizes, non-finite H, g, A, Aeq, beq, NaN bounds,
  //! or an H that is not symmetric (beyond 1e-10·max|H| rounding).
  void validate() const;
};

}  // namespace cdpr::qp
