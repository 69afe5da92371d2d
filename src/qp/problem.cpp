#include "cdpr/qp/problem.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::qp {

Problem Problem::zeros(int num_variables, int num_rows, int num_equalities) {
  if (num_variables < 0 || num_rows < 0 || num_equalities < 0)
    throw ArgumentError("qp::Problem::zeros: sizes must be >= 0");
  constexpr double inf = std::numeric_limits<double>::infinity();
  Problem p;
  p.H = MatrixX::Zero(num_variables, num_variables);
  p.g = VectorX::Zero(num_variables);
  p.lb = VectorX::Constant(num_variables, -inf);
  p.ub = VectorX::Constant(num_variables, inf);
  p.A = MatrixX::Zero(num_rows, num_variables);
  p.lA = VectorX::Constant(num_rows, -inf);
  p.uA = VectorX::Constant(num_rows, inf);
  p.Aeq = MatrixX::Zero(num_equalities, num_variables);
  p.beq = VectorX::Zero(num_equalities);
  return p;
}

namespace {

std::string size_text(Eigen::Index rows, Eigen::Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

// The message is built only on failure: validate() runs inside allocation-free solves.
template <class Message>
void require(bool ok, Message&& what) {
  if (!ok) throw ArgumentError("qp::Problem: " + what());
}

// Bounds may be ±inf (no bound) but never NaN.
bool no_nan(const VectorX& v) { return !v.array().isNaN().any(); }

}  // namespace

void Problem::validate() const {
  const Eigen::Index n = g.size();
  const Eigen::Index m = A.rows();
  const Eigen::Index p = Aeq.rows();
  require(H.rows() == n && H.cols() == n, [&] {
    return std::string("H is " + size_text(H.rows(), H.cols()) + ", expected " + size_text(n, n));
  });
  require(lb.size() == n && ub.size() == n, [&] {
    return std::string("lb/ub have sizes " + std::to_string(lb.size()) + "/" +
                       std::to_string(ub.size()) + ", expected " + std::to_string(n));
  });
  require(A.cols() == n || m == 0, [&] {
    return std::string("A is " + size_text(m, A.cols()) + ", expected " + std::to_string(n) +
                       " columns");
  });
  require(lA.size() == m && uA.size() == m, [&] {
    return std::string("lA/uA have sizes " + std::to_string(lA.size()) + "/" +
                       std::to_string(uA.size()) + ", expected " + std::to_string(m));
  });
  require(Aeq.cols() == n || p == 0, [&] {
    return std::string("Aeq is " + size_text(p, Aeq.cols()) + ", expected " + std::to_string(n) +
                       " columns");
  });
  require(beq.size() == p, [&] {
    return std::string("beq has size " + std::to_string(beq.size()) + ", expected " +
                       std::to_string(p));
  });
  require(H.allFinite(), [&] { return std::string("H has a non-finite entry"); });
  require(g.allFinite(), [&] { return std::string("g has a non-finite entry"); });
  require(A.allFinite(), [&] { return std::string("A has a non-finite entry"); });
  require(Aeq.allFinite(), [&] { return std::string("Aeq has a non-finite entry"); });
  require(beq.allFinite(), [&] { return std::string("beq has a non-finite entry"); });
  require(no_nan(lb) && no_nan(ub) && no_nan(lA) && no_nan(uA),
          [&] { return std::string("a bound is NaN"); });
  // Only symmetric H defines the objective ½xᵀHx unambiguously; allow rounding-level asymmetry
  // (H = EᵀKE formed by a product is not bit-symmetric).
  const double h_max = H.cwiseAbs().maxCoeff();
  double asymmetry = 0.0;
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i)
      asymmetry = std::max(asymmetry, std::abs(H(i, j) - H(j, i)));
  require(n == 0 || asymmetry <= 1e-10 * h_max, [&] {
    return std::string("H is not symmetric (max |H - H^T| = " + format_number(asymmetry) + ")");
  });
}

}  // namespace cdpr::qp
