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
//! Euclidean distance from F to the boundary of Z.
//!
//! Shared work: the sets are visited depth first in lexicographic order, carrying an orthonormal
//! basis of the null space of the columns chosen so far (6 − k vectors after k columns; one
//! Householder reflection per added column). Sets that share their first k columns share that
//! basis; for the 5th column only two dot products remain (the basis is then 2-D), so a set costs
//! O(m) and C(m, 4) small updates are shared among the C(m, 5) sets.
//! Degenerate sets: a column whose distance from the span of the columns before it in the set is
//! at most `degeneracy_tolerance` × max |W_ij| makes the set (and every set that contains those
//! columns) rank-deficient; it spans no hyperplane and is skipped. When no set is of rank 5 (W of
//! rank ≤ 4) the margin is −∞.
#include <array>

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
  //! A column closer than this fraction of the largest |W_ij| to the span of the columns before
  //! it in a set makes the set degenerate (rank < 5).
  double degeneracy_tolerance = 1e-10;
};

//! Throws cdpr::ArgumentError on a non-positive moment length, min > max or non-finite numbers.
void validate(const CapacityMarginSettings& settings);

struct CapacityMarginResult {
  double margin = 0.0;    //!< N (scaled wrench space); −∞ when W has rank ≤ 4
  bool feasible = false;  //!< margin ≥ 0
  int facets = 0;         //!< non-degenerate column sets (each a pair of facets ±e)
  std::array<int, 5> nearest_facet{-1, -1, -1, -1, -1};  //!< its 5 cables (0-based), −1: none
};

//! Preallocated workspace of capacity_margin() for one robot (Pinocchio's model/data split: plain
//! buffers, sized once). Allocates in construction only.
struct CapacityMarginData {
  explicit CapacityMarginData(const model::RobotModel& model);

  model::CableState cables;  //!< of the last pose given to capacity_margin(model, pose, …)
  Matrix6X scaled;           //!< W with its moment rows divided by L
  VectorX tension_mid, tension_half;  //!< (τmax ± τmin)/2, N
  //! Per depth of the search (4 columns chosen): the two null-space vectors projected on every
  //! column, n1ᵀ W and n2ᵀ W.
  VectorX first_projection, second_projection;
};

//! The margin for a wrench matrix W (6×m, unscaled) and a gravity wrench g (as
//! model::DynamicsTerms::gravity_wrench: the weight's force and moment). `settings` must pass
//! validate() (not re-checked here: this is the inner loop of a workspace). Allocates nothing.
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
