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

//! Orthonormal basis (columns) of the null space of the columns chosen so far: 6 × (6 − k).
using NullBasis = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

//! Depth-first visit of the 5-column sets in lexicographic order (see the header).
class FacetSearch {
 public:
  FacetSearch(CapacityMarginData& data, double tolerance, const Vector6& required_center,
              const Vector6& required_half, CapacityMarginResult& result)
      : data_(data),
        m_(static_cast<int>(data.scaled.cols())),
        tolerance_(tolerance),
        center_(required_center),
        half_(required_half),
        result_(result) {}

  void run() { visit(0, 0, NullBasis::Identity(6, 6)); }

 private:
  void visit(int depth, int first, const NullBasis& basis) {
    if (depth == kSetSize - 1) return last_column(first, basis);
    const auto d = basis.cols();
    for (int i = first; i <= m_ - (kSetSize - depth); ++i) {
      // v: column i in the basis; |v| its distance from the span of the chosen columns.
      SmallVector v = basis.transpose() * data_.scaled.col(i);
      const double distance = v.norm();
      if (!(distance > tolerance_)) continue;  // dependent: every set with these is degenerate
      // Householder reflection H = I − β u uᵀ, u = v + sign(v₀)|v| e₀: H's first column is along
      // v, the others are orthonormal and orthogonal to it, so basis·H[:, 1:] spans what is left.
      v[0] += v[0] >= 0.0 ? distance : -distance;
      const double beta = 2.0 / v.squaredNorm();
      const NullBasis next =
          basis.rightCols(d - 1) - beta * (basis * v) * v.tail(d - 1).transpose();
      chosen_[static_cast<std::size_t>(depth)] = i;
      visit(depth + 1, i + 1, next);
    }
  }

  //! Four columns chosen; the null space is span(n1, n2). The fifth column j has the normal
  //! e ∝ (n2·w_j) n1 − (n1·w_j) n2, so every projection e·w_k comes from n1ᵀW and n2ᵀW.
  void last_column(int first, const NullBasis& basis) {
    const Vector6 n1 = basis.col(0), n2 = basis.col(1);
    VectorX& p1 = data_.first_projection;
    VectorX& p2 = data_.second_projection;
    p1.noalias() = data_.scaled.transpose() * n1;
    p2.noalias() = data_.scaled.transpose() * n2;
    const double mid1 = data_.tension_mid.dot(p1), mid2 = data_.tension_mid.dot(p2);
    const double center1 = n1.dot(center_), center2 = n2.dot(center_);
    for (int j = first; j < m_; ++j) {
      const double a = p1[j], b = p2[j];
      const double distance = std::hypot(a, b);  // of column j from the span of the four
      if (!(distance > tolerance_)) continue;
      ++result_.facets;
      const double inverse = 1.0 / distance;
      // Along e = (b n1 − a n2)/|…|: Σ τmid_k l_k − e·c and Σ τhalf_k |l_k| − Σ r_k |e_k|.
      const double offset = ((b * mid1 - a * mid2) - (b * center1 - a * center2)) * inverse;
      const Vector6 normal = (b * n1 - a * n2) * inverse;
      const double half_width =
          (data_.tension_half.array() * (b * p1 - a * p2).array().abs()).sum() * inverse -
          half_.dot(normal.cwiseAbs());
      const double margin = half_width - std::abs(offset);
      if (margin < result_.margin) {
        result_.margin = margin;
        std::copy(chosen_.begin(), chosen_.end() - 1, result_.nearest_facet.begin());
        result_.nearest_facet[kSetSize - 1] = j;
      }
    }
  }

  CapacityMarginData& data_;
  int m_;
  double tolerance_;
  Vector6 center_, half_;
  CapacityMarginResult& result_;
  std::array<int, kSetSize> chosen_{};
};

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
      scaled(6, model.num_cables()),
      tension_mid(0.5 * (model.tension_max() + model.tension_min())),
      tension_half(0.5 * (model.tension_max() - model.tension_min())),
      first_projection(model.num_cables()),
      second_projection(model.num_cables()) {}

CapacityMarginResult capacity_margin(const model::RobotModel& model, const Matrix6X& wrench_matrix,
                                     const Vector6& gravity_wrench,
                                     const CapacityMarginSettings& settings,
                                     CapacityMarginData& data) {
  const int m = model.num_cables();
  if (wrench_matrix.cols() != m || data.scaled.cols() != m)
    throw ArgumentError("capacity_margin: W and the data must be sized for the model's cables");
  const double inverse_length = 1.0 / settings.moment_length;
  data.scaled.topRows<3>() = wrench_matrix.topRows<3>();
  data.scaled.bottomRows<3>() = wrench_matrix.bottomRows<3>() * inverse_length;

  // The required set F = −g − [w_min, w_max]: its centre and half-widths, scaled.
  Vector6 required_center =
      -gravity_wrench - 0.5 * (settings.external_wrench_min + settings.external_wrench_max);
  Vector6 required_half = 0.5 * (settings.external_wrench_max - settings.external_wrench_min);
  required_center.tail<3>() *= inverse_length;
  required_half.tail<3>() *= inverse_length;

  CapacityMarginResult result;
  result.margin = std::numeric_limits<double>::infinity();
  const double tolerance = settings.degeneracy_tolerance * data.scaled.cwiseAbs().maxCoeff();
  FacetSearch(data, tolerance, required_center, required_half, result).run();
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
