#include "working_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdpr::qp::rate_limited {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A constraint of the starting guess counts as active when it holds to this relative distance
// (the answer of the previous step, shifted, meets its constraints to rounding).
constexpr double kActiveTolerance = 1e-9;

double as_lower(double v) { return is_bound(v) ? v : -kInf; }
double as_upper(double v) { return is_bound(v) ? v : kInf; }
bool near(double value, double bound) {
  return std::isfinite(bound) &&
         std::abs(value - bound) <= kActiveTolerance * std::max(1.0, std::abs(bound));
}

}  // namespace

void Limits::resize(int n) {
  for (VectorX* v : {&bound_lower, &bound_upper, &row_lower, &row_upper}) v->setZero(n);
}

void Limits::load(const Problem& problem) {
  for (Eigen::Index j = 0; j < bound_lower.size(); ++j) {
    bound_lower(j) = as_lower(problem.lb(j));
    bound_upper(j) = as_upper(problem.ub(j));
    row_lower(j) = as_lower(problem.lA(j));
    row_upper(j) = as_upper(problem.uA(j));
  }
}

WorkingSet::WorkingSet(const Shape& shape) : shape_(shape) {
  for (Eigen::VectorXi* v : {&bound_side, &row_side, &free_segment_of_, &segment_last_})
    v->setZero(shape.size);
  for (Eigen::VectorXi* v : {&free_in_chain_, &changed_, &changed_list_}) v->setZero(shape.chains);
  offset_.setZero(shape.size);
}

void WorkingSet::clear() {
  bound_side.setZero();
  row_side.setZero();
}

void WorkingSet::select_active(const Limits& limits, const VectorX& x,
                               const Eigen::VectorXi& guess_bounds,
                               const Eigen::VectorXi& guess_rows, bool any_side) {
  const int m = shape_.chains;
  for (int j = 0; j < shape_.size; ++j) {
    const int want_bound = any_side ? 0 : guess_bounds(j);
    bound_side(j) = 0;
    if ((any_side || want_bound < 0) && near(x(j), limits.bound_lower(j)))
      bound_side(j) = -1;
    else if ((any_side || want_bound > 0) && near(x(j), limits.bound_upper(j)))
      bound_side(j) = 1;
    const double row_value = j >= m ? x(j) - x(j - m) : x(j);
    const int want_row = any_side ? 0 : guess_rows(j);
    row_side(j) = 0;
    if ((any_side || want_row < 0) && near(row_value, limits.row_lower(j)))
      row_side(j) = -1;
    else if ((any_side || want_row > 0) && near(row_value, limits.row_upper(j)))
      row_side(j) = 1;
  }
}

void WorkingSet::rebuild(const Limits& limits, VectorX& x) {
  for (int i = 0; i < shape_.chains; ++i) rebuild_chain(i, limits, x);
}

void WorkingSet::change(int id, int side, const Limits& limits, VectorX& x) {
  const int n = shape_.size;
  if (id < n)
    bound_side(id) = side;
  else
    row_side(id - n) = side;
  rebuild_chain((id < n ? id : id - n) % shape_.chains, limits, x);
}

void WorkingSet::clear_changed_chains() {
  for (int k = 0; k < num_changed_; ++k) changed_(changed_list_(k)) = 0;
  num_changed_ = 0;
}

void WorkingSet::rebuild_chain(int i, const Limits& limits, VectorX& x) {
  const int N = shape_.stages, m = shape_.chains;
  if (!changed_(i)) {
    changed_(i) = 1;
    changed_list_(num_changed_++) = i;
  }
  num_free_ -= free_in_chain_(i);
  int free = 0;
  int a = 0;
  while (a < N) {
    int b = a;  // the segment is stages a…b: extend it over the active rows above a
    while (b + 1 < N && row_side((b + 1) * m + i) != 0) ++b;
    offset_(a * m + i) = 0.0;
    for (int s = a + 1; s <= b; ++s)
      offset_(s * m + i) = offset_((s - 1) * m + i) + active_row_value(s * m + i, limits);
    bool fixed = false;
    double z = x(a * m + i);
    if (a == 0 && row_side(i) != 0) {
      fixed = true;
      z = active_row_value(i, limits);
    }
    for (int s = a; s <= b; ++s) {
      const int j = s * m + i;
      if (bound_side(j) == 0) continue;
      if (fixed) {
        bound_side(j) = 0;  // dependent on the constraint that already fixes this segment
      } else {
        fixed = true;
        z = active_bound_value(j, limits) - offset_(j);
      }
    }
    const int first = a * m + i;
    segment_last_(first) = b;
    if (!fixed) ++free;
    for (int s = a; s <= b; ++s) {
      const int j = s * m + i;
      x(j) = z + offset_(j);
      free_segment_of_(j) = fixed ? -1 : first;
    }
    a = b + 1;
  }
  free_in_chain_(i) = free;
  num_free_ += free;
}

bool make_feasible(const Shape& shape, const Limits& limits, const VectorX& guess,
                   VectorX& reach_lower, VectorX& reach_upper, VectorX& x) {
  const int N = shape.stages, m = shape.chains;
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < N; ++k) {
      const int j = k * m + i;
      double l = std::max(limits.bound_lower(j),
                          k == 0 ? limits.row_lower(j) : reach_lower(j - m) + limits.row_lower(j));
      double h = std::min(limits.bound_upper(j),
                          k == 0 ? limits.row_upper(j) : reach_upper(j - m) + limits.row_upper(j));
      if (l > h) {
        // Touching ends (r = 0, lb = ub) may cross by rounding: that is one point, not none.
        if (l - h > 1e-12 * std::max({1.0, std::abs(l), std::abs(h)})) return false;
        l = h = 0.5 * (l + h);
      }
      reach_lower(j) = l;
      reach_upper(j) = h;
    }
    for (int k = N - 1; k >= 0; --k) {
      const int j = k * m + i;
      double l = reach_lower(j), h = reach_upper(j);
      if (k + 1 < N) {
        const int up = j + m;
        l = std::max(l, x(up) - limits.row_upper(up));
        h = std::min(h, x(up) - limits.row_lower(up));
      }
      const double value = std::isfinite(guess(j)) ? guess(j) : 0.0;
      x(j) = std::min(std::max(value, l), std::max(l, h));
      if (!std::isfinite(x(j))) x(j) = std::isfinite(l) ? l : (std::isfinite(h) ? h : 0.0);
    }
  }
  return true;
}

}  // namespace cdpr::qp::rate_limited
