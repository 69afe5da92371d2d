#pragma once
//! Tension distribution (paper eqs. 6–9): the cable tensions that produce a wrench.
//!
//!   exact:    min ‖τ‖₂          s.t. W τ = f,  τmin ≤ τ ≤ τmax          (eqs. 6–8)
//!   fallback: min ‖W τ − f‖²_P  s.t. τmin ≤ τ ≤ τmax                    (eq. 9)
//!
//! The fallback runs only when the exact problem is infeasible. Its Hessian WᵀPW is singular for
//! m > 6, so ε‖τ‖² (ε = fallback_regularization·trace(WᵀPW)/m) is added: among the least-squares
//! answers the solver returns the smallest one, as the exact case does.
#include "cdpr/model/robot_model.hpp"
#include "cdpr/qp/dense_solver.hpp"

namespace cdpr::tension {

struct TensionSettings {
  Vector6 wrench_weights = Vector6::Ones();  //!< diagonal of P (scenario: tension_distribution)
  double fallback_regularization = 1e-10;    //!< relative ε of the fallback, see above
  qp::Settings qp;
};

enum class TensionCase {
  exact,     //!< W τ = f holds within the limits
  fallback,  //!< f is not feasible: weighted least squares within the limits
  failed,    //!< neither QP solved (numerical failure); τ is clipped to the limits
};

std::string_view to_string(TensionCase c);

struct TensionResult {
  TensionCase kind = TensionCase::failed;
  qp::Status status = qp::Status::not_solved;  //!< of the QP that gave τ
  Vector6 wrench_error = Vector6::Zero();      //!< W τ − f
  double wrench_error_norm = 0.0;              //!< ‖W τ − f‖_P
  int iterations = 0;
};

//! Holds the two QPs' workspaces for a robot; solve() allocates nothing.
class TensionDistributor {
 public:
  TensionDistributor(const model::RobotModel& model, TensionSettings settings = {});

  //! τ (size m) for the wrench f at the pose whose wrench matrix is W (6×m). τ always lies in
  //! [τmin, τmax], also when the result is not exact.
  TensionResult solve(const Matrix6X& wrench_matrix, const Vector6& wrench, VectorX& tensions);

  const TensionSettings& settings() const { return settings_; }

 private:
  TensionSettings settings_;
  VectorX tension_min_, tension_max_;
  qp::DenseSolver exact_solver_, fallback_solver_;
  qp::Problem exact_, fallback_;
  qp::Result exact_result_, fallback_result_;
  Matrix6X weighted_wrench_matrix_;  //!< P·W, preallocated for the fallback
};

}  // namespace cdpr::tension
