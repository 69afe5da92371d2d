#pragma once
#include "cdpr/qp/problem.hpp"
#include "cdpr/qp/result.hpp"

namespace cdpr::qp {

//! Computes the KKT certificate of (x, multipliers) for a problem, independently of any solver
//! (multipliers in the OSQP sign convention of KktCertificate). Validates the problem and throws
//! cdpr::ArgumentError when the sizes of x and y do not match it.
KktCertificate kkt_certificate(const Problem& problem, const VectorX& x, const VectorX& y_bounds,
                               const VectorX& y_rows, const VectorX& y_eq);

inline KktCertificate kkt_certificate(const Problem& problem, const Result& result) {
  return kkt_certificate(problem, result.x, result.y_bounds, result.y_rows, result.y_eq);
}

//! Scratch vectors for kkt_certificate; once sized by a first call, later calls for problems
//! of the same size allocate nothing (the solver certifies every answer this way).
struct KktWorkspace {
  VectorX Hx, At_y, Aeqt_y, Ax, Aeq_x;
};

//! Same as above with caller-owned scratch. Does not re-validate the problem (the caller has).
KktCertificate kkt_certificate(const Problem& problem, const VectorX& x, const VectorX& y_bounds,
                               const VectorX& y_rows, const VectorX& y_eq, KktWorkspace& workspace);

//! Same again, with workspace.Ax = A·x and workspace.At_y = Aᵀ·y_rows already filled by a
//! caller that knows A's structure (qp::RateLimitedSolver: first differences, O(n) instead of
//! two dense products). Everything else, H·x first, is computed here.
KktCertificate kkt_certificate_given_row_products(const Problem& problem, const VectorX& x,
                                                  const VectorX& y_bounds, const VectorX& y_rows,
                                                  const VectorX& y_eq, KktWorkspace& workspace);

//! Same again, with workspace.Hx = H·x also filled (a solver that has just computed H·x at this
//! x afresh for its multipliers: the product is the certificate's, not taken twice).
KktCertificate kkt_certificate_given_products(const Problem& problem, const VectorX& x,
                                              const VectorX& y_bounds, const VectorX& y_rows,
                                              const VectorX& y_eq, KktWorkspace& workspace);

}  // namespace cdpr::qp
