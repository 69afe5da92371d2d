#pragma once
//! What the MPC needs at each reference instant of its horizon, kept across steps (private to the
//! MPC; docs/mpc.md, "Per-stage cache").
//!
//! Stage k of the horizon at time t refers to the reference at t + k·Δt. Everything derived from
//! the reference alone — the LTV stage model (`model: ltv`), the static tensions and the wrench
//! matrix's pseudo-inverse (`tension_reference: static`) — depends only on that time, so a step at
//! t + Δt finds stages 1 … N−1 already computed by the step at t (as its stages 2 … N) and computes
//! only the stage entering the horizon. Entries are found by their time (to 1e-6·Δt), so a step
//! that skips or repeats a time, or a new reference, recomputes what it needs and nothing is stale.
#include <cmath>
#include <limits>
#include <vector>

#include "cdpr/control/mpc_prediction.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "cdpr/trajectory/trajectory.hpp"

namespace cdpr::control::detail {

struct MpcStage {
  double time = std::numeric_limits<double>::quiet_NaN();  //!< s; NaN: empty
  trajectory::TrajectorySample sample;                     //!< the reference at `time`
  //! Discretised at reference_state(sample) (only when the cache computes models).
  DiscreteModel model;
  //! The static min-norm tensions at the sample's pose, W·τ = −g within the limits, N (only
  //! when the cache computes tensions).
  VectorX static_tension;
  //! (W⁺)ᵀ = (W·Wᵀ)⁻¹·W at the sample's pose (6×m), so that W⁺·f = pseudo_inverse_tᵀ·f.
  Matrix6X pseudo_inverse_t;
  //! W and g at the sample's pose (only when the cache computes tensions); with a dynamic
  //! reference `gravity` is g − M·ẍ_d − C·ẋ_d, what the cables hold against besides d.
  Matrix6X wrench_matrix;
  Vector6 gravity = Vector6::Zero();
  //! The static tensions that hold −(g + holding_wrench) within the limits (see
  //! MpcStageCache::reference_tension); holding_wrench NaN: not computed for this time yet.
  Vector6 holding_wrench = Vector6::Constant(std::numeric_limits<double>::quiet_NaN());
  VectorX holding_tension;
};

class MpcStageCache {
 public:
  //! Stages k = 1 … `stages` (the horizon N); `models`: discretise each stage (LTV); `tensions`:
  //! the static tensions and W⁺ of each stage.
  //! `dynamic` (with `tensions`): the reference tensions hold the inverse dynamics along the
  //! reference, W·τ = M·ẍ_d + C·ẋ_d − g − d, instead of the static W·τ = −g − d.
  MpcStageCache(const model::RobotModel& model, double time_step, int stages, bool models,
                bool tensions, bool dynamic = false);

  //! Makes stage(k), k = 1 … N, hold reference time t + k·Δt; returns how many stages it had to
  //! compute (N after clear() or a jump in time, 1 on consecutive steps). Allocates nothing.
  int prepare(double t, const trajectory::Trajectory& reference);
  //! k = 1 … N, after prepare().
  const MpcStage& stage(int k) const {
    return ring_[static_cast<std::size_t>((head_ + k - 1) % size())];
  }
  void clear();

  //! τ_ref of stage k (1 … N) when the prediction assumes the external wrench d (N, N·m): the
  //! tensions within the limits that hold the platform at the stage's pose against g + d,
  //! W·τ = −(g + d). d = 0 gives static_tension. Otherwise the distribution is re-solved only
  //! when d has moved by more than `tolerance` (max norm) since this stage last solved it; in
  //! between, the exact linear correction W⁺·(d_solved − d) keeps W·τ = −(g + d) (a wrench
  //! estimate moves a little every step, and a solve costs ≈ 2 µs per stage). Returns whether it
  //! solved. Allocates nothing.
  bool reference_tension(int k, const Vector6& d, double tolerance, Eigen::Ref<VectorX> out);

 private:
  int size() const { return static_cast<int>(ring_.size()); }
  bool same_time(double a, double b) const { return std::abs(a - b) <= time_tolerance_; }
  void compute(MpcStage& stage, double time, const trajectory::Trajectory& reference);

  const model::RobotModel* model_;
  double time_step_, time_tolerance_;
  bool models_, tensions_, dynamic_;
  std::vector<MpcStage> ring_;
  int head_ = 0;  //!< ring_[head_] is stage 1
  const trajectory::Trajectory* reference_ = nullptr;
  Discretizer discretizer_;
  tension::TensionDistributor distributor_;
  model::CableState cables_;
  model::DynamicsTerms terms_;
};

}  // namespace cdpr::control::detail
