#include "reduced_factor.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace cdpr::qp::rate_limited {

namespace {
// The reduced systems are solved to this fraction of the dual scale (the certificate then shows
// stationarity near 1e-13, far inside its 1e-6 limit).
constexpr double kSolveTolerance = 1e-11;
// Preconditioned CG iterations with the factor of an earlier Hessian before refactorising.
constexpr int kMaxCgIterations = 4;
// More new reduced variables than this fraction of all of them: factorise afresh rather than
// border the factor one row at a time.
constexpr int kBulkAppendDivisor = 6;
}  // namespace

ReducedFactor::ReducedFactor(const Shape& shape) : shape_(shape) {
  const int n = shape.size;
  for (Eigen::VectorXi* v : {&chain_, &first_stage_, &last_stage_, &first_index_}) v->setZero(n);
  position_by_first_index_.setConstant(n, -1);
  for (VectorX* v : {&rhs_, &forward_, &solution_, &cg_residual_, &cg_preconditioned_,
                     &cg_direction_, &cg_product_, &edit_scratch_, &summed_column_})
    v->setZero(n);
  reduced_hessian_.setZero(n, n);
  cholesky_.setZero(n, n);
}

double ReducedFactor::gather(const double* v, int u) const {
  const int m = shape_.chains;
  double sum = 0.0;
  for (int k = first_stage_(u), j = first_index_(u); k <= last_stage_(u); ++k, j += m) sum += v[j];
  return sum;
}

//! Rows begin…end−1 of column v of R: H's column of v's segment (summed over its members),
//! gathered at the members of each row's segment. Most segments are single variables, so this
//! is mostly a plain gather from H.
void ReducedFactor::compute_column(int v, int begin, int end) {
  const MatrixX& H = *hessian_;
  const int m = shape_.chains;
  const double* column = H.col(first_index_(v)).data();
  if (last_stage_(v) > first_stage_(v)) {
    const int i = chain_(v);
    summed_column_ = H.col(first_index_(v));
    for (int k = first_stage_(v) + 1; k <= last_stage_(v); ++k) summed_column_ += H.col(k * m + i);
    column = summed_column_.data();
  }
  double* out = reduced_hessian_.col(v).data();
  if (num_multi_member_ == 0) {
    const int* first = first_index_.data();
    for (int u = begin; u < end; ++u) out[u] = column[first[u]];
  } else {
    for (int u = begin; u < end; ++u) out[u] = gather(column, u);
  }
}

//! Factorises R afresh. False when it is not (numerically) positive definite.
bool ReducedFactor::refactor() {
  ++stats_.refactorizations;
  broken_ = false;
  forward_valid_ = false;
  if (size_ == 0) {
    exact_ = true;
    return true;
  }
  auto block = cholesky_.topLeftCorner(size_, size_);
  block.triangularView<Eigen::Lower>() = reduced_hessian_.topLeftCorner(size_, size_);
  Eigen::Ref<MatrixX> in_place(block);
  const Eigen::LLT<Eigen::Ref<MatrixX>, Eigen::Lower> llt(in_place);
  exact_ = llt.info() == Eigen::Success;
  broken_ = !exact_;
  return exact_;
}

//! Appends the free segment whose first member is `first` as reduced variable size(); borders
//! L unless `bulk` (the caller refactorises).
void ReducedFactor::append(const WorkingSet& working_set, int first, bool bulk,
                           const VectorX& gradient) {
  const int v = size_;
  chain_(v) = first % shape_.chains;
  first_stage_(v) = first / shape_.chains;
  last_stage_(v) = working_set.last_stage_of_segment(first);
  first_index_(v) = first;
  if (last_stage_(v) > first_stage_(v)) ++num_multi_member_;
  position_by_first_index_(first) = v;
  ++size_;
  compute_column(v, 0, v + 1);
  for (int u = 0; u < v; ++u) reduced_hessian_(v, u) = reduced_hessian_(u, v);
  rhs_(v) = -gather(gradient.data(), v);
  if (bulk || broken_) {
    forward_valid_ = false;
    return;
  }
  ++stats_.appends;
  // [L 0; wᵀ d]: L·w = R(0:v, v), d² = R(v, v) − wᵀw (its Schur complement).
  auto w = edit_scratch_.head(v);
  w = reduced_hessian_.col(v).head(v);
  cholesky_.topLeftCorner(v, v).triangularView<Eigen::Lower>().solveInPlace(w);
  const double d2 = reduced_hessian_(v, v) - w.squaredNorm();
  if (!(d2 > 1e-12 * reduced_hessian_(v, v))) {
    broken_ = true;
    return;
  }
  cholesky_.row(v).head(v) = w.transpose();
  cholesky_(v, v) = std::sqrt(d2);
  // [L 0; wᵀ d]⁻¹ on [r; r_v]: the old w and one new entry.
  if (forward_valid_) forward_(v) = (rhs_(v) - w.dot(forward_.head(v))) / cholesky_(v, v);
}

//! Removes reduced variable u: deletes its row and column from L (the trailing block takes a
//! rank-1 update with the deleted column, so L·Lᵀ stays R with row/column u removed), and from R.
void ReducedFactor::remove(int u) {
  ++stats_.removals;
  MatrixX& L = cholesky_;
  const int r = size_ - u - 1;
  if (broken_) forward_valid_ = false;
  if (!broken_ && r > 0) {
    auto deleted = edit_scratch_.head(r);
    deleted = L.col(u).segment(u + 1, r);
    // w's tail takes the same rotations as L's columns, with w_u in the place of the deleted
    // column: [L₃₃ l₃₂]·[w₃; w_u] is unchanged by them, and the new w₃ solves L₃₃'·w₃ = r₃ − L₃₁w₁.
    const bool rotate_forward = forward_valid_;
    double carried = forward_valid_ ? forward_(u) : 0.0;
    for (int k = 0; k < r; ++k) {
      const int kk = u + 1 + k;
      const double diag = L(kk, kk);
      // √(d² + t²) without hypot()'s scaling: L's entries are far from overflow, and hypot is
      // a library call per entry of the trailing diagonal.
      const double root = std::sqrt(diag * diag + deleted(k) * deleted(k));
      const double c = root / diag, s = deleted(k) / diag;
      L(kk, kk) = root;
      if (rotate_forward) {
        const double wk = forward_(kk);
        forward_(kk) = (wk + s * carried) / c;
        carried = (carried - s * wk) / c;
      }
      const int rest = r - k - 1;
      if (rest > 0) {
        auto column = L.col(kk).segment(kk + 1, rest);
        auto tail = deleted.segment(k + 1, rest);
        column = (column + s * tail) / c;
        tail = c * tail - s * column;
      }
    }
  }
  // Close the gap in the lower triangles of L and R: rows below u move up one, columns right of
  // u move left one (contiguous column pieces, so plain memory moves).
  for (MatrixX* matrix : {&L, &reduced_hessian_}) {
    for (int c = 0; c < size_; ++c) {
      if (c == u) continue;
      const double* from = matrix->col(c).data();
      if (c < u) {
        double* to = matrix->col(c).data();
        std::copy(from + u + 1, from + size_, to + u);
      } else {
        double* to = matrix->col(c - 1).data();
        std::copy(from + c, from + size_, to + c - 1);
      }
    }
  }
  for (VectorX* v : {&rhs_, &forward_}) {
    double* data = v->data();
    std::copy(data + u + 1, data + size_, data + u);
  }
  position_by_first_index_(first_index_(u)) = -1;
  if (last_stage_(u) > first_stage_(u)) --num_multi_member_;
  for (int c = u + 1; c < size_; ++c) {
    chain_(c - 1) = chain_(c);
    first_stage_(c - 1) = first_stage_(c);
    last_stage_(c - 1) = last_stage_(c);
    first_index_(c - 1) = first_index_(c);
    position_by_first_index_(first_index_(c - 1)) = c - 1;
  }
  --size_;
}

void ReducedFactor::load_rhs(const VectorX& gradient) {
  for (int u = 0; u < size_; ++u) rhs_(u) = -gather(gradient.data(), u);
  forward_valid_ = false;
}

bool ReducedFactor::sync(const WorkingSet& working_set, const MatrixX& H, bool new_hessian,
                         const VectorX& gradient) {
  hessian_ = &H;
  // Only the chains rebuilt since the last sync can have changed segments. A variable stays
  // when a free segment still starts where it starts and ends where it ends.
  for (int u = size_ - 1; u >= 0; --u) {
    if (!working_set.chain_changed(chain_(u))) continue;
    const int first = first_index_(u);
    if (working_set.free_segment_of(first) != first ||
        working_set.last_stage_of_segment(first) != last_stage_(u))
      remove(u);
  }
  if (new_hessian) {
    // The lower triangle only: it is all that CG, the factorisation and bordering read.
    for (int v = 0; v < size_; ++v) compute_column(v, v, size_);
    exact_ = false;
    forward_valid_ = false;
  }
  // The free segments of the changed chains that have no variable yet, in chain order.
  const int N = shape_.stages, m = shape_.chains;
  int missing = 0;
  for (int k = 0; k < working_set.num_changed_chains(); ++k)
    for (int s = 0, j = working_set.changed_chain(k); s < N; ++s, j += m)
      if (working_set.free_segment_of(j) == j && position_by_first_index_(j) < 0) ++missing;
  const bool bulk = missing > 0 && missing * kBulkAppendDivisor > working_set.num_free();
  if (missing > 0)
    for (int k = 0; k < working_set.num_changed_chains(); ++k)
      for (int s = 0, j = working_set.changed_chain(k); s < N; ++s, j += m)
        if (working_set.free_segment_of(j) == j && position_by_first_index_(j) < 0)
          append(working_set, j, bulk, gradient);
  if (bulk || broken_) return refactor();
  return true;
}

void ReducedFactor::apply_factor_inverse(VectorX& v) const {
  auto head = v.head(size_);
  const auto L = cholesky_.topLeftCorner(size_, size_);
  L.triangularView<Eigen::Lower>().solveInPlace(head);
  L.transpose().triangularView<Eigen::Upper>().solveInPlace(head);
}

bool ReducedFactor::solve(bool want_exact, double dual_scale) {
  const int nv = size_;
  const VectorX& rhs = rhs_;
  const double tolerance =
      kSolveTolerance * std::max(dual_scale, rhs.head(nv).lpNorm<Eigen::Infinity>());
  if (rhs.head(nv).lpNorm<Eigen::Infinity>() <= tolerance) {
    solution_.head(nv).setZero();
    return true;
  }
  if (!exact_ && want_exact && !refactor()) return false;
  if (!exact_) {
    // CG on R, preconditioned with the factor of an earlier R (one R·v product per iteration).
    auto step = solution_.head(nv);
    auto r = cg_residual_.head(nv);
    auto z = cg_preconditioned_.head(nv);
    auto direction = cg_direction_.head(nv);
    auto q = cg_product_.head(nv);
    step.setZero();
    r = rhs.head(nv);
    z = r;
    apply_factor_inverse(cg_preconditioned_);
    direction = z;
    double rz = r.dot(z);
    for (int it = 0; it < kMaxCgIterations; ++it) {
      ++stats_.pcg_iterations;
      q.noalias() =
          reduced_hessian_.topLeftCorner(nv, nv).selfadjointView<Eigen::Lower>() * direction;
      const double curvature = direction.dot(q);
      if (!(curvature > 0.0)) break;
      const double alpha = rz / curvature;
      step += alpha * direction;
      r -= alpha * q;
      if (r.lpNorm<Eigen::Infinity>() <= tolerance) return step.allFinite();
      z = r;
      apply_factor_inverse(cg_preconditioned_);
      const double rz_next = r.dot(z);
      direction = z + (rz_next / rz) * direction;
      rz = rz_next;
    }
    if (!refactor()) return false;
  }
  const auto L = cholesky_.topLeftCorner(nv, nv);
  if (!forward_valid_) {
    forward_.head(nv) = rhs.head(nv);
    L.triangularView<Eigen::Lower>().solveInPlace(forward_.head(nv));
    forward_valid_ = true;
  }
  solution_.head(nv) = forward_.head(nv);
  L.transpose().triangularView<Eigen::Upper>().solveInPlace(solution_.head(nv));
  return solution_.head(nv).allFinite();
}

}  // namespace cdpr::qp::rate_limited
