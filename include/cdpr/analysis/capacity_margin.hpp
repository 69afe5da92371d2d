#pragma once
//! Capacity margin of a pose by the hyperplane shifting method (Gouttefarde, Bouchard & Guay).
//!
//! The available wrench set of a pose is the zonotope Z = {W τ : τmin ≤ τ ≤ τmax} (world frame,
//! at the platform reference point). Moments are divided by a length L (1 m unless set), so that
//! all six coordinates are newtons and distances mean something; everything below is in those
//! scaled coordinates. Every set S of n − 1 = 5 linearly independent columns of W spans a
//! hyperplane with unit normal e_S (e_S · w_j = 0 for j ∈ S); shifted to touch Z it is a facet,
//! at offset h(e) = Σ_j (τmid_j l_j + τhalf_j |l_j|), l_j = e · w_j, on each side (±e). Every facet
//! of Z arises so.
//!
//! The required wrench set F is what the cables must produce: f = −g − w for every external
//! wrench w in an optional box [w_min, w_max] (none: the single point −g, the platform at rest).
//! The capacity margin is the signed distance from F to the nearest facet of Z:
//!
//!   margin = min over S, over ±e_S, over f ∈ F of (h(±e) − (±e) · f)
//!          = min over S of (b_S − |a_S|),  a = Σ τmid_j l_j − e · f_center,
//!                                           b = Σ τhalf_j |l_j| − Σ_k |e_k| f_halfwidth_k,
//!
//! ≥ 0 exactly when every f ∈ F is in Z (the pose is wrench-feasible for F), and then the
//! Euclidean distance from F to the boundary of Z. Degenerate column sets (rank < 5, detected by
//! the pivots of a fully pivoted elimination) define no hyperplane and are skipped; when no set
//! is of rank 5 (W of rank ≤ 4) the margin is −∞.
#include <vector>

#include "cdpr/model/kinematics.hpp"
#include "cdpr/model/pose.hpp"
#include "cdpr/model/robot_model.hpp"

namespace cdpr::analysis {

struct CapacityMarginSettings {
  double moment_length = 1.0;  //!< m; moments (N·m) are divided by it before distances are taken
  //! The box of external wrenches [Fx Fy Fz Mx My Mz] (N, N·m, world frame, at the reference
  //! point) the platform must resist at rest; both zero: gravity alone.
  Vector6 external_wrench_min = Vector6::Zero();
  Vector6 external_wrench_max = Vector6::Zero();
  //! A column set whose elimination pivot falls below this fraction of the largest |W_ij| is
  //! degenerate (rank < 5).
  double degeneracy_tolerance = 1e-10;
};

//! Throws cdpr::ArgumentError on a non-positive moment length, min > max or non-finite numbers.
void validate(const CapacityMarginSettings& settings);

struct CapacityMarginResult {
  double margin = 0.0;     //!< N (scaled wrench space); −∞ when W has rank ≤ 4
  bool feasible = false;   //!< margin ≥ 0
  int facets = 0;          //!< non-degenerate column sets (each a pair of facets ±e)
  int nearest_facet = -1;  //!< index of the column set of the nearest facet, −1 if none
};

//! Preallocated workspace of capacity_margin() for one robot (Pinocchio's model/data split):
//! the column sets, the scaled wrench matrix and the cable state. Allocates in construction only.
class CapacityMarginData {
 public:
  explicit CapacityMarginData(const model::RobotModel& model);

  int num_column_sets() const noexcept { return static_cast<int>(column_sets_.size() / 5); }
  //! The 5 cable indices of column set k (ascending).
  const int* column_set(int k) const noexcept {
    return &column_sets_[static_cast<std::size_t>(5 * k)];
  }

  model::CableState cables;  //!< of the last pose given to capacity_margin(model, pose, …)

 private:
  friend CapacityMarginResult capacity_margin(const model::RobotModel&, const Matrix6X&,
                                              const Vector6&, const CapacityMarginSettings&,
                                              CapacityMarginData&);
  std::vector<int> column_sets_;        //!< C(m, 5) sets of 5 indices, lexicographic
  Matrix6X scaled_;                     //!< W with its moment rows divided by L
  VectorX tension_mid_, tension_half_;  //!< (τmax ± τmin)/2, N
  VectorX projections_;                 //!< l_j = e · w_j of the current normal
};

//! The margin for a wrench matrix W (6×m, unscaled) and a gravity wrench g (as
//! model::DynamicsTerms::gravity_wrench: the weight's force and moment). Allocates nothing.
CapacityMarginResult capacity_margin(const model::RobotModel& model, const Matrix6X& wrench_matrix,
                                     const Vector6& gravity_wrench,
                                     const CapacityMarginSettings& settings,
                                     CapacityMarginData& data);

//! The margin at a pose: W and g from the model, then the above. Throws cdpr::ArgumentError when
//! a cable has zero length there (W undefined). Allocates nothing.
CapacityMarginResult capacity_margin(const model::RobotModel& model,
                                     const model::PlatformPose& pose,
                                     const CapacityMarginSettings& settings,
                                     CapacityMarginData& data);

}  // namespace cdpr::analysis
