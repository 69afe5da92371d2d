#include "multipliers.hpp"

#include <algorithm>

namespace cdpr::qp::rate_limited {

namespace {
// Wrong-signed multipliers below this fraction of the dual scale are rounding, not a reason to
// drop (dropping on noise could cycle); the certificate's 1e-9 target is well above it.
constexpr double kDualTolerance = 1e-11;
}  // namespace

void Multipliers::resize(int n) {
  bounds.setZero(n);
  rows.setZero(n);
  drop_scale.setOnes(n);
  wrong_ids_.setZero(2 * n);
  order_.setZero(2 * n);
  wrongness_.setZero(2 * n);
}

int Multipliers::select_most_wrong(int count) {
  for (int k = 0; k < num_wrong_; ++k) order_(k) = k;
  const int chosen = std::min(count, num_wrong_);
  std::partial_sort(order_.data(), order_.data() + chosen, order_.data() + num_wrong_,
                    [this](int a, int b) { return wrongness_(a) > wrongness_(b); });
  return chosen;
}

void Multipliers::clear() {
  bounds.setZero();
  rows.setZero();
}

int Multipliers::compute(const WorkingSet& working_set, const Limits& limits, const VectorX& G,
                         double dual_scale) {
  const int N = working_set.shape().stages, m = working_set.shape().chains;
  const int n = working_set.shape().size;
  const Eigen::VectorXi& bound_side = working_set.bound_side;
  const Eigen::VectorXi& row_side = working_set.row_side;
  clear();
  // The most wrong sign so far, found while the multipliers are written (one pass over n).
  const double tolerance = kDualTolerance * dual_scale;
  double worst = 0.0;
  int id = -1;
  num_wrong_ = 0;
  auto note_wrong = [&](int constraint, double wrong) {
    wrong_ids_(num_wrong_) = constraint;
    wrongness_(num_wrong_++) = wrong;
  };
  auto check_row = [&](int j) {
    const double wrong = -row_side(j) * rows(j);
    if (wrong > tolerance && !limits.row_is_equality(j)) {
      const double score = wrong * drop_scale(j);
      note_wrong(n + j, score);
      if (score > worst) worst = score, id = n + j;
    }
  };
  for (int i = 0; i < m; ++i) {
    int a = 0;
    while (a < N) {
      int b = a;
      while (b + 1 < N && row_side((b + 1) * m + i) != 0) ++b;
      int f = -1;  // fixing stage; −2: the stage-0 row
      if (a == 0 && row_side(i) != 0) {
        f = -2;
      } else {
        for (int s = a; s <= b && f < 0; ++s)
          if (bound_side(s * m + i) != 0) f = s;
      }
      const int split = f >= 0 ? f : a;  // rows s > split from the top, s ≤ split from below
      double sum = 0.0;
      for (int s = b; s > split; --s) {
        sum += G(s * m + i);
        rows(s * m + i) = -sum;
        check_row(s * m + i);
      }
      double below = 0.0;
      for (int s = a; s < split; ++s) {
        below += G(s * m + i);
        rows((s + 1) * m + i) = below;
        check_row((s + 1) * m + i);
      }
      const double total = sum + below + G(split * m + i);
      if (f >= 0) {
        const int j = f * m + i;
        bounds(j) = -total;
        const double wrong = -bound_side(j) * bounds(j);
        if (wrong > tolerance && !limits.bound_is_equality(j)) {
          const double score = wrong * drop_scale(j);
          note_wrong(j, score);
          if (score > worst) worst = score, id = j;
        }
      }
      if (f == -2) {
        rows(i) = -total;
        check_row(i);
      }
      a = b + 1;
    }
  }
  return id;
}

}  // namespace cdpr::qp::rate_limited
