#pragma once
#include "cdpr/qp/problem.hpp"
#include "cdpr/qp/result.hpp"

namespace cdpr::qp {

//! Computes the KKT certificate of (x, multipliers) for a problem, independently of any solver.
KktCertificate kkt_certificate(const Problem& problem, const VectorX& x, const VectorX& y_bounds,
                               const VectorX& y_rows, const VectorX& y_eq);

inline KktCertificate kkt_certificate(const Problem& problem, const Result& result) {
  return kkt_certificate(problem, result.x, result.y_bounds, result.y_rows, result.y_eq);
}

}  // namespace cdpr::qp
