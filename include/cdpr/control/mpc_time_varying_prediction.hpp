#pragma once
//! The condensed prediction of the LTV MPC (`model: ltv`): every stage of the horizon has its own
//! discrete model (see reference_state() in mpc_prediction.hpp for which state each stage is
//! linearised at),
//!
//!   y_{k+1} = A_k·y_k + B_k·τ_k + v_k + Bd_k·d,   k = 0 … N−1,
//!
//! with d a constant external wrench the prediction assumes (zero for the paper's MPC).
//! Condensed, Y = [y_1; …; y_N] = Φ·y_0 + E·U + F with the block lower-triangular
//!
//!   E(i, j) = A_i·A_{i−1}⋯A_{j+1}·B_j   (i ≥ j; E(j, j) = B_j),
//!
//! and the QP terms are those of the LTI prediction, H = 2·(EᵀK_Y·E + K_U), g = 2·EᵀK_Y·r.
//! E is never formed per step and nothing is O(N³). With the cost-to-go S_{N−1} = K_Y,
//! S_l = K_Y + A_{l+1}ᵀ·S_{l+1}·A_{l+1}, the sum Σ_{i≥l} E(i, j)ᵀ·K_Y·E(i, l) collapses to
//! H(j, l) = 2·B_jᵀ·Q_j^l for j ≤ l, with Q_l^l = S_l·B_l and Q_{j−1}^l = A_jᵀ·Q_j^l: per block
//! one Aᵀ by 12×m product and one m×6 by 6×m (B's pose rows are zero), N(N+1)/2 blocks. The
//! structure of A (pose rows [I, Δt·G], zero lower-left block) leaves Q's pose rows unchanged
//! under Aᵀ, so only its twist rows are updated. g by the costate q_{N−1} = K_Y·r_{N−1},
//! q_j = K_Y·r_j + A_{j+1}ᵀ·q_{j+1}, g_j = 2·B_jᵀ·q_j. With every stage equal this is
//! CondensedPrediction's answer to rounding.
#include <vector>

#include "cdpr/control/mpc_prediction.hpp"

namespace cdpr::control {

class TimeVaryingPrediction {
 public:
  //! Throws cdpr::ArgumentError for num_inputs < 1 or horizon < 1.
  TimeVaryingPrediction(int num_inputs, int horizon);

  int horizon() const { return horizon_; }
  int num_inputs() const { return num_inputs_; }
  int num_variables() const { return horizon_ * num_inputs_; }  //!< N·m
  int num_outputs() const { return horizon_ * kMpcStateSize; }  //!< 12·N

  //! Takes stage k's model from stages[k], k = 0 … N−1 (pointers, kept until the next update: the
  //! caller owns the models and keeps them alive and unchanged). Throws cdpr::ArgumentError for a
  //! null pointer, a B with the wrong number of columns, or a model without the structure of
  //! eqs. (10)–(13) that the products use (A = [I, ·; 0, ·] by 6×6 blocks, B = [0; ·]).
  void update(const DiscreteModel* const* stages);

  //! Φ·y_0 + F (12·N) for the disturbance wrench d (world frame, N and N·m): iterates
  //! y_{k+1} = A_k·y_k + v_k + Bd_k·d.
  void free_response(const MpcState& y0, const Vector6& disturbance, VectorX& out) const;

  //! E·U (12·N), by iterating z_{k+1} = A_k·z_k + B_k·τ_k from z_0 = 0.
  void forced_response(const VectorX& inputs, VectorX& out) const;

  //! H = 2·(EᵀK_Y·E + K_U), K_Y = blockdiag(diag(stage_weights)), K_U = input_weight·I;
  //! `hessian` must be (N·m)×(N·m). Fills both triangles (exactly symmetric).
  void hessian(const MpcState& stage_weights, double input_weight, MatrixX& hessian);

  //! g = 2·EᵀK_Y·r for a residual r (12·N); `gradient` must have N·m entries.
  void gradient(const MpcState& stage_weights, const VectorX& residual, VectorX& gradient);

  const DiscreteModel& stage(int k) const { return *stages_[static_cast<std::size_t>(k)]; }

  //! The explicit E (12N×Nm) by E(i, j) = A_i·E(i−1, j) (allocates: tests and inspection).
  MatrixX prediction_matrix_E() const;

 private:
  int num_inputs_, horizon_;
  std::vector<const DiscreteModel*> stages_;
  MpcStateMatrix cost_to_go_ = MpcStateMatrix::Zero();  //!< S_l of the hessian recursion
  Matrix6 scratch_pv_ = Matrix6::Zero(), scratch_vv_ = Matrix6::Zero();
  MatrixX sweep_;                        //!< 2·(Q_j^l)ᵀ (m×12, + m×6) in the hessian's sweep
  MpcState costate_ = MpcState::Zero();  //!< q_j of the gradient recursion
};

}  // namespace cdpr::control
