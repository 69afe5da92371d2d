#pragma once
//! Independent truths for the workspace tests, written without the code under test:
//!   - is_wrench_feasible(): an own dense simplex (phase 1, Bland's rule) on
//!     {W τ = f, τmin ≤ τ ≤ τmax};
//!   - enumerated_capacity_margin(): every 5-column set's normal from an SVD, each facet's offset
//!     by brute force over the 2^m vertices of the tension box, the required set's vertices by
//!     brute force over the 2^6 corners of the wrench box.
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "cdpr/core/types.hpp"

namespace cdpr::test {

//! Phase-1 simplex: true when some τ in [τmin, τmax] has W τ = f (within `tolerance` of ‖f‖).
inline bool is_wrench_feasible(const Matrix6X& W, const VectorX& tension_min,
                               const VectorX& tension_max, const Vector6& f,
                               double tolerance = 1e-9) {
  const int m = static_cast<int>(W.cols());
  // τ = τmin + y, 0 ≤ y ≤ u:  W y = b,  y + s = u,  plus artificials a ≥ 0 on the 6 rows.
  const VectorX u = tension_max - tension_min;
  Vector6 b = f - W * tension_min;
  const int rows = 6 + m, cols = 2 * m + 6;
  MatrixX T = MatrixX::Zero(rows + 1, cols + 1);  // last row: reduced costs; last column: rhs
  for (int i = 0; i < 6; ++i) {
    const double sign = b[i] < 0.0 ? -1.0 : 1.0;
    T.row(i).head(m) = sign * W.row(i);
    T(i, 2 * m + i) = 1.0;
    T(i, cols) = sign * b[i];
  }
  for (int j = 0; j < m; ++j) {
    T(6 + j, j) = 1.0;
    T(6 + j, m + j) = 1.0;
    T(6 + j, cols) = u[j];
  }
  std::vector<int> basis(static_cast<std::size_t>(rows));
  for (int i = 0; i < 6; ++i) basis[static_cast<std::size_t>(i)] = 2 * m + i;
  for (int j = 0; j < m; ++j) basis[static_cast<std::size_t>(6 + j)] = m + j;
  // Minimise Σ a: reduced costs = −(sum of the artificial rows) on the other columns.
  for (int i = 0; i < 6; ++i) T.row(rows) -= T.row(i);
  for (int i = 0; i < 6; ++i) T(rows, 2 * m + i) = 0.0;
  const double scale = 1.0 + b.cwiseAbs().maxCoeff() + u.maxCoeff();
  for (int iteration = 0; iteration < 10000; ++iteration) {
    int enter = -1;
    for (int c = 0; c < cols; ++c)
      if (T(rows, c) < -1e-12 * scale) {
        enter = c;  // Bland: the first improving column
        break;
      }
    if (enter < 0) break;
    int leave = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < rows; ++r) {
      if (T(r, enter) <= 1e-12) continue;
      const double ratio = T(r, cols) / T(r, enter);
      if (ratio < best - 1e-15 * scale ||
          (std::abs(ratio - best) <= 1e-15 * scale && leave >= 0 &&
           basis[static_cast<std::size_t>(r)] < basis[static_cast<std::size_t>(leave)])) {
        best = ratio;
        leave = r;
      }
    }
    if (leave < 0) break;  // unbounded cannot happen in phase 1
    T.row(leave) /= T(leave, enter);
    for (int r = 0; r <= rows; ++r)
      if (r != leave && T(r, enter) != 0.0) T.row(r) -= T(r, enter) * T.row(leave);
    basis[static_cast<std::size_t>(leave)] = enter;
  }
  return -T(rows, cols) <= tolerance * scale;
}

//! Sets of 5 columns of W of rank 5 by SVD (σ5 > 1e-9 σ1): the non-degenerate facet pairs.
inline int rank_five_column_sets(const Matrix6X& W) {
  const int m = static_cast<int>(W.cols());
  int count = 0;
  for (int mask = 0; mask < (1 << m); ++mask) {
    if (__builtin_popcount(static_cast<unsigned>(mask)) != 5) continue;
    Eigen::Matrix<double, 6, 5> A;
    for (int j = 0, k = 0; j < m; ++j)
      if (mask >> j & 1) A.col(k++) = W.col(j);
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 5>> svd(A);
    count += svd.singularValues()[4] > 1e-9 * svd.singularValues()[0];
  }
  return count;
}

//! The capacity margin by brute-force facet enumeration (see the file comment). The required
//! set is {−g − w : w_min ≤ w ≤ w_max}; moments divided by `moment_length`.
inline double enumerated_capacity_margin(const Matrix6X& W, const VectorX& tension_min,
                                         const VectorX& tension_max, const Vector6& gravity,
                                         const Vector6& w_min, const Vector6& w_max,
                                         double moment_length) {
  const int m = static_cast<int>(W.cols());
  Matrix6X S = W;
  S.bottomRows<3>() /= moment_length;
  std::vector<Vector6> required;
  for (int corner = 0; corner < 64; ++corner) {
    Vector6 w;
    for (int k = 0; k < 6; ++k) w[k] = (corner >> k & 1) ? w_max[k] : w_min[k];
    Vector6 f = -gravity - w;
    f.tail<3>() /= moment_length;
    required.push_back(f);
  }
  std::vector<VectorX> vertices;  // W τ_v for every vertex of the tension box
  for (long v = 0; v < (1L << m); ++v) {
    VectorX tau(m);
    for (int j = 0; j < m; ++j) tau[j] = (v >> j & 1) ? tension_max[j] : tension_min[j];
    vertices.push_back(S * tau);
  }
  double margin = std::numeric_limits<double>::infinity();
  bool any = false;
  std::vector<int> chosen;
  const std::function<void(int)> visit = [&](int next) {
    if (static_cast<int>(chosen.size()) == 5) {
      Eigen::Matrix<double, 6, 5> A;
      for (int k = 0; k < 5; ++k) A.col(k) = S.col(chosen[static_cast<std::size_t>(k)]);
      const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 5>> svd(A, Eigen::ComputeFullU);
      if (svd.singularValues()[4] <= 1e-9 * svd.singularValues()[0]) return;
      any = true;
      const Vector6 e = svd.matrixU().col(5);
      for (const double sign : {1.0, -1.0}) {
        double support = -std::numeric_limits<double>::infinity();
        for (const VectorX& p : vertices) support = std::max(support, sign * e.dot(p));
        for (const Vector6& f : required) margin = std::min(margin, support - sign * e.dot(f));
      }
      return;
    }
    for (int j = next; j < m; ++j) {
      chosen.push_back(j);
      visit(j + 1);
      chosen.pop_back();
    }
  };
  visit(0);
  return any ? margin : -std::numeric_limits<double>::infinity();
}

}  // namespace cdpr::test
