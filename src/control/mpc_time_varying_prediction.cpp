#include "cdpr/control/mpc_time_varying_prediction.hpp"

#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::control {

TimeVaryingPrediction::TimeVaryingPrediction(int num_inputs, int horizon)
    : num_inputs_(num_inputs), horizon_(horizon) {
  if (num_inputs < 1 || horizon < 1)
    throw ArgumentError("TimeVaryingPrediction: need num_inputs >= 1 and horizon >= 1, got " +
                        std::to_string(num_inputs) + " and " + std::to_string(horizon));
  stages_.assign(static_cast<std::size_t>(horizon), nullptr);
  markov_rows_ = MatrixX::Zero(kMpcStateSize, row_offset(horizon));
  weighted_input_ = MpcInputMatrix::Zero(kMpcStateSize, num_inputs);
}

void TimeVaryingPrediction::update(const DiscreteModel* const* stages) {
  const int m = num_inputs_;
  for (int k = 0; k < horizon_; ++k) {
    const DiscreteModel* stage = stages[k];
    if (stage == nullptr)
      throw ArgumentError("TimeVaryingPrediction::update: stage " + std::to_string(k) +
                          " has no model");
    if (stage->B.cols() != m)
      throw ArgumentError("TimeVaryingPrediction::update: B of stage " + std::to_string(k) +
                          " has " + std::to_string(stage->B.cols()) + " columns, expected " +
                          std::to_string(m));
    stages_[static_cast<std::size_t>(k)] = stage;
  }
  // E_row(l) = [A_l·E_row(l−1), B_l]: one 12×12 by 12×l·m product per stage. Coefficient-based
  // (lazy) products: at these sizes Eigen's blocked GEMM costs more in set-up than in flops.
  markov_rows_.leftCols(m) = stages_[0]->B;
  for (int l = 1; l < horizon_; ++l) {
    const DiscreteModel& stage = *stages_[static_cast<std::size_t>(l)];
    const auto previous = markov_rows_.middleCols(row_offset(l - 1), l * m);
    auto current = markov_rows_.middleCols(row_offset(l), (l + 1) * m);
    current.leftCols(l * m).noalias() = stage.A.lazyProduct(previous);
    current.rightCols(m) = stage.B;
  }
}

void TimeVaryingPrediction::free_response(const MpcState& y0, const Vector6& disturbance,
                                          VectorX& out) const {
  MpcState y = y0;
  for (int k = 0; k < horizon_; ++k) {
    const DiscreteModel& stage = *stages_[static_cast<std::size_t>(k)];
    y = stage.A * y + stage.v;
    y.noalias() += stage.Bd * disturbance;
    out.segment<kMpcStateSize>(k * kMpcStateSize) = y;
  }
}

void TimeVaryingPrediction::forced_response(const VectorX& inputs, VectorX& out) const {
  MpcState z = MpcState::Zero();
  for (int k = 0; k < horizon_; ++k) {
    const DiscreteModel& stage = *stages_[static_cast<std::size_t>(k)];
    z = stage.A * z;
    z.noalias() += stage.B * inputs.segment(k * num_inputs_, num_inputs_);
    out.segment<kMpcStateSize>(k * kMpcStateSize) = z;
  }
}

void TimeVaryingPrediction::hessian(const MpcState& stage_weights, double input_weight,
                                    MatrixX& hessian) {
  const int m = num_inputs_;
  // Backwards over l: S_l, then column block l of the upper triangle,
  // H(0…l, l) = E_row(l)ᵀ·(2·S_l·B_l), mirrored into row block l of the lower triangle.
  cost_to_go_.setZero();
  cost_to_go_.diagonal() = stage_weights;
  for (int l = horizon_ - 1; l >= 0; --l) {
    if (l + 1 < horizon_) {
      const MpcStateMatrix& next = stages_[static_cast<std::size_t>(l + 1)]->A;
      scratch_.noalias() = cost_to_go_.lazyProduct(next);
      cost_to_go_.noalias() = next.transpose().lazyProduct(scratch_);
      cost_to_go_.diagonal() += stage_weights;
    }
    weighted_input_.noalias() =
        (2.0 * cost_to_go_).lazyProduct(stages_[static_cast<std::size_t>(l)]->B);
    const Eigen::Index rows = static_cast<Eigen::Index>(l + 1) * m;
    hessian.block(0, l * m, rows, m).noalias() =
        markov_rows_.middleCols(row_offset(l), rows).transpose().lazyProduct(weighted_input_);
    hessian.block(l * m, 0, m, l * m) = hessian.block(0, l * m, l * m, m).transpose();
    // The diagonal block B_lᵀ·2S_l·B_l rounds differently above and below its diagonal: mirror
    // the upper triangle so that H is exactly symmetric.
    for (int a = 0; a < m; ++a)
      for (int b = a + 1; b < m; ++b) hessian(l * m + b, l * m + a) = hessian(l * m + a, l * m + b);
  }
  hessian.diagonal().array() += 2.0 * input_weight;
}

void TimeVaryingPrediction::gradient(const MpcState& stage_weights, const VectorX& residual,
                                     VectorX& gradient) {
  costate_.setZero();
  for (int j = horizon_ - 1; j >= 0; --j) {
    const MpcState weighted =
        stage_weights.cwiseProduct(residual.segment<kMpcStateSize>(j * kMpcStateSize));
    if (j + 1 < horizon_)
      costate_ = weighted + stages_[static_cast<std::size_t>(j + 1)]->A.transpose() * costate_;
    else
      costate_ = weighted;
    gradient.segment(j * num_inputs_, num_inputs_).noalias() =
        2.0 * stages_[static_cast<std::size_t>(j)]->B.transpose() * costate_;
  }
}

MatrixX TimeVaryingPrediction::prediction_matrix_E() const {
  MatrixX E = MatrixX::Zero(num_outputs(), num_variables());
  for (int i = 0; i < horizon_; ++i)
    for (int j = 0; j <= i; ++j)
      E.block(i * kMpcStateSize, j * num_inputs_, kMpcStateSize, num_inputs_) = block_E(i, j);
  return E;
}

}  // namespace cdpr::control
