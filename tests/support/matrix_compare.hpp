#pragma once
//! Matrix comparison that reports where two matrices differ (Drake's CompareMatrices idea).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <sstream>

namespace cdpr::test {

//! |a − b| ≤ tol elementwise (relative: ≤ tol·max(1, |b|)).
template <class A, class B>
::testing::AssertionResult matrices_near(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b,
                                         double tol, bool relative = false) {
  if (a.rows() != b.rows() || a.cols() != b.cols())
    return ::testing::AssertionFailure() << "size " << a.rows() << "x" << a.cols() << " vs "
                                         << b.rows() << "x" << b.cols();
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      const double x = a(i, j), y = b(i, j);
      const double bound = relative ? tol * std::max(1.0, std::abs(y)) : tol;
      if (!(std::abs(x - y) <= bound)) {
        std::ostringstream os;
        os << "entry (" << i << "," << j << "): " << x << " vs " << y << " (|diff| "
           << std::abs(x - y) << " > " << bound << ")\nfirst:\n" << a << "\nsecond:\n" << b;
        return ::testing::AssertionFailure() << os.str();
      }
    }
  return ::testing::AssertionSuccess();
}

}  // namespace cdpr::test
