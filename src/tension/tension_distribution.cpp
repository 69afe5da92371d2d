#include "cdpr/tension/tension_distribution.hpp"

#include <cmath>

#include "cdpr/core/error.hpp"

namespace cdpr::tension {

std::string_view to_string(TensionCase c) {
  switch (c) {
    case TensionCase::exact: return "exact";
    case TensionCase::fallback: return "fallback";
    case TensionCase::failed: return "failed";
  }
  return "unknown";
}

TensionDistributor::TensionDistributor(const model::RobotModel& model, TensionSettings settings)
    : settings_(std::move(settings)),
      tension_min_(model.tension_min()),
      tension_max_(model.tension_max()),
      exact_solver_(model.num_cables(), 0, 6, settings_.qp),
      fallback_solver_(model.num_cables(), 0, 0, settings_.qp) {
  const int m = model.num_cables();
  if (!(settings_.wrench_weights.array() > 0.0).all() || !settings_.wrench_weights.allFinite())
    throw ArgumentError("TensionSettings::wrench_weights must be finite and > 0");
  exact_ = qp::Problem::zeros(m, 0, 6);
  exact_.H.setIdentity();  // min ½‖τ‖²: the same minimiser as min ‖τ‖₂
  exact_.lb = tension_min_;
  exact_.ub = tension_max_;
  fallback_ = qp::Problem::zeros(m, 0, 0);
  fallback_.lb = tension_min_;
  fallback_.ub = tension_max_;
  weighted_wrench_matrix_.resize(6, m);
  // The results sized here too, so that the first solve() (a controller's first step) allocates
  // nothing either; the solver only writes them.
  for (qp::Result* result : {&exact_result_, &fallback_result_}) {
    result->x = VectorX::Zero(m);
    result->y_bounds = VectorX::Zero(m);
  }
  exact_result_.y_eq = VectorX::Zero(6);
}

TensionResult TensionDistributor::solve(const Matrix6X& W, const Vector6& f, VectorX& tensions) {
  const Eigen::Index m = tension_min_.size();
  if (W.cols() != m) throw ArgumentError("TensionDistributor::solve: W must be 6 x num_cables");
  tensions.resize(m);
  TensionResult out;
  const auto P = settings_.wrench_weights.asDiagonal();

  // Exact case (eqs. 6–8).
  exact_.Aeq = W;
  exact_.beq = f;
  exact_solver_.solve(exact_, exact_result_);
  const qp::Result* chosen = nullptr;
  if (exact_result_.status == qp::Status::solved) {
    out.kind = TensionCase::exact;
    chosen = &exact_result_;
  } else {
    // Fallback (eq. 9): min ½‖Wτ − f‖²_P + ½ε‖τ‖² within the bounds. The ε term only picks the
    // smallest of the least-squares minimisers (WᵀPW is singular for m > 6).
    weighted_wrench_matrix_.noalias() = P * W;
    fallback_.H.noalias() = W.transpose() * weighted_wrench_matrix_;
    const double eps = settings_.fallback_regularization * fallback_.H.trace() / static_cast<double>(m);
    fallback_.H.diagonal().array() += eps;
    fallback_.g.noalias() = -(weighted_wrench_matrix_.transpose() * f);
    fallback_solver_.solve(fallback_, fallback_result_);
    if (fallback_result_.status == qp::Status::solved ||
        fallback_result_.status == qp::Status::iteration_limit) {
      out.kind = TensionCase::fallback;
      chosen = &fallback_result_;
    }
  }
  if (chosen != nullptr && chosen->x.allFinite()) {
    tensions = chosen->x;
    out.status = chosen->status;
    out.iterations = chosen->iterations;
  } else {
    out.kind = TensionCase::failed;
    out.status = (exact_result_.status == qp::Status::solved) ? fallback_result_.status
                                                              : exact_result_.status;
    tensions = 0.5 * (tension_min_ + tension_max_);
  }
  // The answer always lies inside the limits, whatever the solver returned.
  tensions = tensions.cwiseMax(tension_min_).cwiseMin(tension_max_);
  out.wrench_error.noalias() = W * tensions - f;
  out.wrench_error_norm = std::sqrt(out.wrench_error.dot(P * out.wrench_error));
  return out;
}

}  // namespace cdpr::tension
