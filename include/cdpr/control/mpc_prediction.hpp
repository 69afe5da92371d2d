#pragma once
//! The prediction model of the linear MPC (paper eqs. 10–16), on its own so that it can be tested
//! and benchmarked without a QP solver.
//!
//! State y = [x; ẋ] (12): x = [p; rpy] the pose with Euler angles, ẋ = [ṗ; ω_world] the twist.
//! At the current state the discrete model (eqs. 10–13)
//!
//!   y⁺ = A·y + B·τ + v,   A = [ I   Δt·G          ]   B = [ 0          ]   v = [ 0          ]
//!                             [ 0   I − Δt·M⁻¹·C  ]       [ Δt·M⁻¹·W   ]       [ Δt·M⁻¹·g   ]
//!
//! is held constant over the horizon (LTI). G maps the twist to the pose rate: the paper writes
//! G = I; G = blockdiag(I, T⁻¹(rpy)) is the exact rate d(rpy)/dt = T⁻¹(rpy)·ω at the current state
//! (docs/mpc.md says why the controller uses it). Both coincide at zero pitch and yaw.
//!
//! Condensed over N steps, Y = [y_1; …; y_N] = D·y_0 + E·U + F with U = [τ_0; …; τ_{N−1}] and
//! E the block lower-triangular Toeplitz matrix of the Markov blocks P_k = A^k·B. The QP terms of
//! J = (w − Y)ᵀK_Y(w − Y) + UᵀK_U·U (eq. 15), written as ½UᵀHU + gᵀU + const, are
//!
//!   H = 2·(EᵀK_Y·E + K_U),   g = 2·EᵀK_Y·(D·y_0 + F − w),   const = rᵀK_Y·r, r = D·y_0 + F − w
//!
//! (paper eq. 16: H = 2·H_c, g = 2·d). They are built from the P_k alone in O(N²) small blocks
//! (H) and O(N) (g, by the backward recursion q_j = K_Y·r_j + Aᵀ·q_{j+1}, g_j = 2·Bᵀ·q_j);
//! D, E and F are formed explicitly only on request (tests, inspection).
#include <vector>

#include "cdpr/control/controller.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/trajectory/trajectory_sample.hpp"

namespace cdpr::control {

inline constexpr int kMpcStateSize = 12;
using MpcState = Eigen::Matrix<double, 12, 1>;                     //!< y = [p; rpy; ṗ; ω]
using MpcStateMatrix = Eigen::Matrix<double, 12, 12>;              //!< A
using MpcInputMatrix = Eigen::Matrix<double, 12, Eigen::Dynamic>;  //!< B, P_k (12×m)

//! How the Euler-angle rows of A map the angular velocity to the angle increment.
enum class EulerPropagation {
  rate_map,  //!< G = blockdiag(I, T⁻¹(rpy)): exact d(rpy)/dt at the current state (default)
  identity,  //!< G = I as printed in the paper (eq. 12); exact only at zero pitch and yaw
};

//! y = [pose_vector; twist] of a measured state.
MpcState mpc_state(const PlatformState& state);

//! The reference's pose and twist at one instant as a PlatformState (no encoders). The LTV
//! prediction (`model: ltv`) discretises stage k ≥ 1 of the horizon, the model that maps y_k to
//! y_{k+1}, at reference_state(reference.sample(t + k·Δt)); stage 0 at the current state.
PlatformState reference_state(const trajectory::TrajectorySample& sample);

//! The discrete model y⁺ = A·y + B·τ + v of eqs. (10)–(13) at one state.
struct DiscreteModel {
  MpcStateMatrix A = MpcStateMatrix::Identity();
  MpcInputMatrix B;  //!< 12×m
  MpcState v = MpcState::Zero();
  //! How a constant external wrench d (world frame, N and N·m, the sign of sim disturbances:
  //! M·ẍ + C·ẋ = W·τ + g + d) enters: y⁺ = A·y + B·τ + v + Bd·d, Bd = [0; Δt·M⁻¹].
  Eigen::Matrix<double, 12, 6> Bd = Eigen::Matrix<double, 12, 6>::Zero();
  bool euler_singular = false;  //!< |cos pitch| ≈ 0: T⁻¹ does not exist, G = I was used instead
};

//! Computes DiscreteModel at a state; owns the kinematics and dynamics scratch (allocates nothing
//! after construction).
class Discretizer {
 public:
  Discretizer(const model::RobotModel& model, double time_step,
              EulerPropagation propagation = EulerPropagation::rate_map);

  //! Fills `out` (B must be 12×m, as make_model() returns) at the state.
  void discretize(const PlatformState& state, DiscreteModel& out);
  DiscreteModel make_model() const;  //!< correctly sized, for the caller to keep

  double time_step() const { return time_step_; }
  const model::CableState& cables() const { return cables_; }  //!< of the last discretize()
  const model::DynamicsTerms& dynamics() const { return dynamics_; }

 private:
  const model::RobotModel* model_;
  double time_step_;
  EulerPropagation propagation_;
  model::CableState cables_;
  model::DynamicsTerms dynamics_;
};

//! Condensed prediction over a horizon for one DiscreteModel: Markov blocks and the QP terms.
class CondensedPrediction {
 public:
  //! Throws cdpr::ArgumentError for num_inputs < 1 or horizon < 1.
  CondensedPrediction(int num_inputs, int horizon);

  int horizon() const { return horizon_; }
  int num_inputs() const { return num_inputs_; }
  int num_variables() const { return horizon_ * num_inputs_; }  //!< N·m
  int num_outputs() const { return horizon_ * kMpcStateSize; }  //!< 12·N

  //! Stores the model and computes P_k = A^k·B for k = 0 … N−1 (one 12×12 by 12×m product each).
  void update(const DiscreteModel& model);

  //! Free response D·y_0 + F (12·N): iterates y_{k+1} = A·y_k + v.
  void free_response(const MpcState& y0, VectorX& out) const;

  //! H = 2·(EᵀK_Y·E + K_U) with K_Y = blockdiag(diag(stage_weights)) over the horizon and
  //! K_U = input_weight·I. `hessian` must be (N·m)×(N·m). Fills both triangles.
  void hessian(const MpcState& stage_weights, double input_weight, MatrixX& hessian);

  //! g = 2·EᵀK_Y·r for a residual r = D·y_0 + F − w (12·N). `gradient` must have N·m entries.
  void gradient(const MpcState& stage_weights, const VectorX& residual, VectorX& gradient);

  //! E·U (12·N): the forced response, by iterating z_{k+1} = A·z_k + B·τ_k from z_0 = 0.
  void forced_response(const VectorX& inputs, VectorX& out) const;

  const MpcInputMatrix& markov(int k) const { return markov_[static_cast<std::size_t>(k)]; }
  const DiscreteModel& model() const { return model_; }

  //! The explicit matrices of the paper (allocate; for tests and inspection, not per step).
  MatrixX prediction_matrix_D() const;  //!< 12N×12: [A; A²; …; A^N]
  MatrixX prediction_matrix_E() const;  //!< 12N×Nm: block (i, j) = A^{i−j}·B for i ≥ j
  VectorX prediction_vector_F() const;  //!< 12N: block i = Σ_{k=0..i} A^k·v

 private:
  int num_inputs_, horizon_;
  DiscreteModel model_;
  std::vector<MpcInputMatrix> markov_;  //!< P_k = A^k·B
  MpcInputMatrix markov_all_;           //!< [P_0 … P_{N−1}] side by side (12×N·m)
  MpcInputMatrix weighted_all_;         //!< [2·K_Y·P_0 …] (hessian scratch)
  MatrixX markov_t_all_;  //!< [P_0ᵀ … P_{N−1}ᵀ] side by side (m×12·N, scratch)
  MatrixX block_sum_;     //!< m×m accumulator (hessian scratch)
  MpcState costate_ = MpcState::Zero();  //!< q_j of the gradient recursion
};

}  // namespace cdpr::control
