#include "cdpr/qp/kkt.hpp"

#include <algorithm>
#include <cmath>

#include "cdpr/core/error.hpp"

namespace cdpr::qp {

namespace {

// One two-sided constraint lo ≤ value ≤ hi with multiplier y (OSQP sign convention).
struct SideCheck {
  double primal = 0.0, dual = 0.0, complementarity = 0.0, bound_scale = 0.0;

  void add(double value, double lo, double hi, double y) {
    const bool has_lo = is_bound(lo), has_hi = is_bound(hi);
    if (has_lo) {
      primal = std::max(primal, lo - value);
      bound_scale = std::max(bound_scale, std::abs(lo));
    }
    if (has_hi) {
      primal = std::max(primal, value - hi);
      bound_scale = std::max(bound_scale, std::abs(hi));
    }
    if (y > 0.0) {  // claims the upper side is active
      if (has_hi)
        complementarity = std::max(complementarity, y * std::abs(hi - value));
      else
        dual = std::max(dual, y);
    } else if (y < 0.0) {  // claims the lower side is active
      if (has_lo)
        complementarity = std::max(complementarity, -y * std::abs(value - lo));
      else
        dual = std::max(dual, -y);
    }
  }
};

}  // namespace

KktCertificate kkt_certificate(const Problem& problem, const VectorX& x, const VectorX& y_bounds,
                               const VectorX& y_rows, const VectorX& y_eq) {
  problem.validate();
  KktWorkspace workspace;
  return kkt_certificate(problem, x, y_bounds, y_rows, y_eq, workspace);
}

KktCertificate kkt_certificate(const Problem& problem, const VectorX& x, const VectorX& y_bounds,
                               const VectorX& y_rows, const VectorX& y_eq,
                               KktWorkspace& workspace) {
  const Eigen::Index n = problem.num_variables(), m = problem.num_rows();
  if (x.size() != n || y_rows.size() != m)
    throw ArgumentError("qp::kkt_certificate: x/y sizes do not match the problem");
  workspace.At_y.setZero(n);
  workspace.Ax.setZero(m);
  if (m > 0) {
    workspace.At_y.noalias() = problem.A.transpose() * y_rows;
    workspace.Ax.noalias() = problem.A * x;
  }
  return kkt_certificate_given_row_products(problem, x, y_bounds, y_rows, y_eq, workspace);
}

KktCertificate kkt_certificate_given_row_products(const Problem& problem, const VectorX& x,
                                                  const VectorX& y_bounds, const VectorX& y_rows,
                                                  const VectorX& y_eq, KktWorkspace& workspace) {
  const Eigen::Index n = problem.num_variables(), m = problem.num_rows(),
                     p = problem.num_equalities();
  if (x.size() != n || y_bounds.size() != n || y_rows.size() != m || y_eq.size() != p ||
      workspace.Ax.size() != m || workspace.At_y.size() != n)
    throw ArgumentError("qp::kkt_certificate: x/y sizes do not match the problem");

  workspace.Hx.resize(n);
  workspace.Hx.noalias() = problem.H * x;
  return kkt_certificate_given_products(problem, x, y_bounds, y_rows, y_eq, workspace);
}

KktCertificate kkt_certificate_given_products(const Problem& problem, const VectorX& x,
                                              const VectorX& y_bounds, const VectorX& y_rows,
                                              const VectorX& y_eq, KktWorkspace& workspace) {
  const Eigen::Index n = problem.num_variables(), m = problem.num_rows(),
                     p = problem.num_equalities();
  if (x.size() != n || y_bounds.size() != n || y_rows.size() != m || y_eq.size() != p ||
      workspace.Ax.size() != m || workspace.At_y.size() != n || workspace.Hx.size() != n)
    throw ArgumentError("qp::kkt_certificate: x/y sizes do not match the problem");

  const VectorX& Hx = workspace.Hx;
  const VectorX& At_y = workspace.At_y;
  VectorX& Aeqt_y = workspace.Aeqt_y;
  const VectorX& Ax = workspace.Ax;
  VectorX& Aeq_x = workspace.Aeq_x;
  Aeqt_y.setZero(n);
  Aeq_x.setZero(p);
  if (p > 0) {
    Aeqt_y.noalias() = problem.Aeq.transpose() * y_eq;
    Aeq_x.noalias() = problem.Aeq * x;
  }

  KktCertificate c;
  c.stationarity = (Hx + problem.g + y_bounds + At_y + Aeqt_y).lpNorm<Eigen::Infinity>();

  SideCheck check;
  for (Eigen::Index i = 0; i < n; ++i) check.add(x(i), problem.lb(i), problem.ub(i), y_bounds(i));
  for (Eigen::Index i = 0; i < m; ++i) check.add(Ax(i), problem.lA(i), problem.uA(i), y_rows(i));
  double eq_violation = 0.0;
  for (Eigen::Index i = 0; i < p; ++i) {
    eq_violation = std::max(eq_violation, std::abs(Aeq_x(i) - problem.beq(i)));
    check.bound_scale = std::max(check.bound_scale, std::abs(problem.beq(i)));
  }
  c.primal_residual = std::max(check.primal, eq_violation);
  c.dual_residual = check.dual;
  c.complementarity = check.complementarity;

  const auto inf_norm = [](const VectorX& v) {
    return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0;
  };
  c.scale_primal = std::max({1.0, inf_norm(x), check.bound_scale, inf_norm(Ax), inf_norm(Aeq_x)});
  c.scale_dual = std::max({1.0, inf_norm(Hx), inf_norm(problem.g), inf_norm(y_bounds),
                           inf_norm(At_y), inf_norm(Aeqt_y)});
  return c;
}

}  // namespace cdpr::qp
