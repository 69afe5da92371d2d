#pragma once
//! Outcome of a QP solve. The status is kept apart from errors: an infeasible problem or an
//! iteration limit is an expected numerical outcome, reported here, never thrown.
#include <string_view>

#include "cdpr/core/types.hpp"

namespace cdpr::qp {

enum class Status {
  solved,             //!< KKT conditions hold to the tolerances
  infeasible,         //!< the constraints admit no point (certified by the solver)
  iteration_limit,    //!< stopped at Settings::max_iterations; x is the last iterate
  numerical_failure,  //!< factorisation broke down (H not positive definite, ill-conditioning)
  not_solved,         //!< no solve has run yet
};

std::string_view to_string(Status status);

//! The KKT certificate of an answer (x, y): all in absolute terms, with the scale used to make
//! them relative. Multipliers follow the OSQP sign convention: one per two-sided constraint,
//! y > 0 where the upper bound is active, y < 0 where the lower bound is, 0 when inactive.
//!   stationarity    ‖H x + g + y_bounds + Aᵀ y_rows + Aeqᵀ y_eq‖∞
//!   primal_residual ‖violation of bounds, rows and equalities‖∞
//!   dual_residual   ‖multipliers of the wrong sign for the side they sit on‖∞ (must be 0)
//!   complementarity max |y_i| · (distance of constraint i to the side its sign points at)
struct KktCertificate {
  double stationarity = 0.0;
  double primal_residual = 0.0;
  double dual_residual = 0.0;
  double complementarity = 0.0;
  double scale_primal = 1.0;  //!< max(1, ‖x‖∞, ‖finite bounds‖∞, ‖A x‖∞, ‖Aeq x‖∞)
  double scale_dual = 1.0;  //!< max(1, ‖H x‖∞, ‖g‖∞, ‖y_bounds‖∞, ‖Aᵀy_rows‖∞, ‖Aeqᵀy_eq‖∞)

  //! max of the four, each divided by its scale (complementarity by scale_primal·scale_dual).
  double max_relative() const;
};

struct Result {
  Status status = Status::not_solved;
  VectorX x;         //!< n
  VectorX y_bounds;  //!< n
  VectorX y_rows;    //!< m
  VectorX y_eq;      //!< p
  double objective = 0.0;
  int iterations = 0;  //!< active-set changes (or solver iterations)
  KktCertificate kkt;
  double solve_time_us = 0.0;

  bool solved() const { return status == Status::solved; }
};

}  // namespace cdpr::qp
