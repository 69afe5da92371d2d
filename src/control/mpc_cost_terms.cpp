#include "mpc_cost_terms.hpp"

namespace cdpr::control::detail {

double add_tension_reference(double weight_tension, const VectorX& reference, VectorX& gradient) {
  gradient.noalias() -= (2.0 * weight_tension) * reference;
  return weight_tension * reference.squaredNorm();
}

double add_tension_rate(double weight, int horizon, const VectorX& previous, MatrixX& hessian,
                        VectorX& gradient) {
  const Eigen::Index m = previous.size();
  const double w2 = 2.0 * weight;
  for (int k = 0; k < horizon; ++k) {
    // τ_k appears in the differences k and k + 1 (the last stage only in k).
    const double diagonal = k + 1 < horizon ? 2.0 * w2 : w2;
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index row = k * m + i;
      hessian(row, row) += diagonal;
      if (k + 1 < horizon) {
        hessian(row, row + m) -= w2;
        hessian(row + m, row) -= w2;
      }
    }
  }
  gradient.head(m).noalias() -= w2 * previous;
  return weight * previous.squaredNorm();
}

}  // namespace cdpr::control::detail
