#include "cdpr/analysis/capacity_margin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "cdpr/core/error.hpp"
#include "cdpr/model/dynamics.hpp"

namespace cdpr::analysis {
namespace {

constexpr int kSetSize = 5;  // n − 1 columns span a hyperplane of the 6-D wrench space

//! Unit normal of the hyperplane spanned by five 6-vectors (the rows of `rows`), by Gaussian
//! elimination with complete pivoting; false when a pivot is at most `tolerance` (rank < 5).
bool hyperplane_normal(double rows[kSetSize][6], double tolerance, Vector6& normal) {
  int col[6] = {0, 1, 2, 3, 4, 5};  // column permutation
  for (int k = 0; k < kSetSize; ++k) {
    int pivot_row = k, pivot_col = k;
    double best = -1.0;
    for (int r = k; r < kSetSize; ++r)
      for (int c = k; c < 6; ++c)
        if (const double v = std::abs(rows[r][col[c]]); v > best) {
          best = v;
          pivot_row = r;
          pivot_col = c;
        }
    if (!(best > tolerance)) return false;
    if (pivot_row != k)
      for (int c = 0; c < 6; ++c) std::swap(rows[k][c], rows[pivot_row][c]);
    std::swap(col[k], col[pivot_col]);
    const double pivot = rows[k][col[k]];
    for (int r = k + 1; r < kSetSize; ++r) {
      const double factor = rows[r][col[k]] / pivot;
      for (int c = k + 1; c < 6; ++c) rows[r][col[c]] -= factor * rows[k][col[c]];
    }
  }
  // Back substitution with the free coordinate set to 1.
  normal[col[5]] = 1.0;
  for (int k = kSetSize - 1; k >= 0; --k) {
    double sum = 0.0;
    for (int c = k + 1; c < 6; ++c) sum += rows[k][col[c]] * normal[col[c]];
    normal[col[k]] = -sum / rows[k][col[k]];
  }
  normal /= normal.norm();
  return true;
}

}  // namespace

void validate(const CapacityMarginSettings& s) {
  if (!(s.moment_length > 0.0) || !std::isfinite(s.moment_length))
    throw ArgumentError("capacity_margin: moment_length must be positive and finite");
  if (!s.external_wrench_min.allFinite() || !s.external_wrench_max.allFinite())
    throw ArgumentError("capacity_margin: the external wrench box must be finite");
  if ((s.external_wrench_min.array() > s.external_wrench_max.array()).any())
    throw ArgumentError("capacity_margin: external_wrench_min must not exceed external_wrench_max");
  if (!(s.degeneracy_tolerance >= 0.0) || !std::isfinite(s.degeneracy_tolerance))
    throw ArgumentError("capacity_margin: degeneracy_tolerance must be finite and non-negative");
}

CapacityMarginData::CapacityMarginData(const model::RobotModel& model)
    : cables(model::make_cable_state(model)),
      scaled_(6, model.num_cables()),
      tension_mid_(0.5 * (model.tension_max() + model.tension_min())),
      tension_half_(0.5 * (model.tension_max() - model.tension_min())),
      projections_(model.num_cables()) {
  // All 5-subsets of {0, …, m−1} in lexicographic order.
  const int m = model.num_cables();
  int set[kSetSize] = {0, 1, 2, 3, 4};
  while (true) {
    column_sets_.insert(column_sets_.end(), set, set + kSetSize);
    int i = kSetSize - 1;
    while (i >= 0 && set[i] == m - kSetSize + i) --i;
    if (i < 0) break;
    ++set[i];
    for (int j = i + 1; j < kSetSize; ++j) set[j] = set[j - 1] + 1;
  }
}

CapacityMarginResult capacity_margin(const model::RobotModel& model, const Matrix6X& wrench_matrix,
                                     const Vector6& gravity_wrench,
                                     const CapacityMarginSettings& settings,
                                     CapacityMarginData& data) {
  const int m = model.num_cables();
  if (wrench_matrix.cols() != m || data.scaled_.cols() != m)
    throw ArgumentError("capacity_margin: W and the data must be sized for the model's cables");
  const double inverse_length = 1.0 / settings.moment_length;
  data.scaled_.topRows<3>() = wrench_matrix.topRows<3>();
  data.scaled_.bottomRows<3>() = wrench_matrix.bottomRows<3>() * inverse_length;

  // The required set F = −g − [w_min, w_max]: its centre and half-widths, scaled.
  Vector6 required_center =
      -gravity_wrench - 0.5 * (settings.external_wrench_min + settings.external_wrench_max);
  Vector6 required_half = 0.5 * (settings.external_wrench_max - settings.external_wrench_min);
  required_center.tail<3>() *= inverse_length;
  required_half.tail<3>() *= inverse_length;

  const double tolerance = settings.degeneracy_tolerance * data.scaled_.cwiseAbs().maxCoeff();
  CapacityMarginResult result;
  result.margin = std::numeric_limits<double>::infinity();
  Vector6 normal;
  double rows[kSetSize][6];
  const int sets = data.num_column_sets();
  for (int k = 0; k < sets; ++k) {
    const int* set = data.column_set(k);
    for (int r = 0; r < kSetSize; ++r)
      for (int c = 0; c < 6; ++c) rows[r][c] = data.scaled_(c, set[r]);
    if (!hyperplane_normal(rows, tolerance, normal)) continue;
    ++result.facets;
    data.projections_.noalias() = data.scaled_.transpose() * normal;
    const double offset = data.tension_mid_.dot(data.projections_) - normal.dot(required_center);
    const double half_width =
        data.tension_half_.dot(data.projections_.cwiseAbs()) - required_half.dot(normal.cwiseAbs());
    const double distance = half_width - std::abs(offset);
    if (distance < result.margin) {
      result.margin = distance;
      result.nearest_facet = k;
    }
  }
  if (result.facets == 0) result.margin = -std::numeric_limits<double>::infinity();
  result.feasible = result.margin >= 0.0;
  return result;
}

CapacityMarginResult capacity_margin(const model::RobotModel& model,
                                     const model::PlatformPose& pose,
                                     const CapacityMarginSettings& settings,
                                     CapacityMarginData& data) {
  model::compute_cable_state(model, pose, data.cables);
  // g from the model's own dynamics, so the wrench is exactly the one `cdpr inspect` reports.
  model::DynamicsTerms dynamics;
  model::compute_mass_and_gravity(model, pose, dynamics);
  return capacity_margin(model, data.cables.wrench_matrix, dynamics.gravity_wrench, settings, data);
}

}  // namespace cdpr::analysis
