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
  sweep_ = MatrixX::Zero(num_inputs, 18);
}

void TimeVaryingPrediction::update(const DiscreteModel* const* stages) {
  const int m = num_inputs_;
  // The message is built only on failure: update() runs every control step.
  const auto fail = [](int k, const std::string& what) {
    throw ArgumentError("TimeVaryingPrediction::update: stage " + std::to_string(k) + " " + what);
  };
  for (int k = 0; k < horizon_; ++k) {
    const DiscreteModel* stage = stages[k];
    if (stage == nullptr) fail(k, "has no model");
    if (stage->B.cols() != m)
      fail(k, "has a B with " + std::to_string(stage->B.cols()) + " columns, expected " +
                  std::to_string(m));
    if (!stage->A.topLeftCorner<6, 6>().isIdentity(0.0) ||
        !stage->A.bottomLeftCorner<6, 6>().isZero(0.0) || !stage->B.topRows<6>().isZero(0.0))
      fail(k, "is not of the form A = [I, *; 0, *], B = [0; *] by 6-row blocks (eqs. 10-13)");
    stages_[static_cast<std::size_t>(k)] = stage;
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

namespace {

//! The hessian's sweep (see the header) for m = M (Eigen::Dynamic: any m), on Qᵀ (m×12) rather
//! than Q: every product then runs down contiguous m-long columns (Qᵀ·A, Qᵀ·B), which vectorises
//! along m, and at fixed M the compiler keeps a column in registers (as CondensedPrediction).
//! Coefficient-based (lazy) products throughout: at m×6 by 6×m Eigen would otherwise pick its
//! blocked GEMM, whose packing costs more than the flops (measured: 40 % of the build).
template <int M>
void hessian_sweep(const std::vector<const DiscreteModel*>& stages, const MpcState& weights, int m,
                   MpcStateMatrix& cost_to_go, Matrix6& x_pv, Matrix6& x_vv, double* sweep,
                   MatrixX& hessian) {
  using Cols6 = Eigen::Matrix<double, M, 6>;
  using Block = Eigen::Matrix<double, M, M>;
  using Strided = Eigen::OuterStride<>;
  const int horizon = static_cast<int>(stages.size());
  const Eigen::Index ld = hessian.rows();
  // 2·Qᵀ: its pose columns (constant along a sweep) and twist columns, ping-ponged.
  Eigen::Map<Cols6> qt_pose(sweep, m, 6);
  double* twist_buffers[2] = {sweep + 6 * m, sweep + 12 * m};
  const auto twist_rows = [m](const DiscreteModel& stage) {  // B's lower 6 rows, 6×m
    return Eigen::Map<const Eigen::Matrix<double, 6, M>, 0, Strided>(stage.B.data() + 6, 6, m,
                                                                     Strided(kMpcStateSize));
  };
  MpcStateMatrix& S = cost_to_go;
  S.setZero();
  S.diagonal() = weights;
  for (int l = horizon - 1; l >= 0; --l) {
    if (l + 1 < horizon) {
      // S ← K + AᵀSA with A = [I, P; 0, V]: the pose block of S stays, the rest is six 6×6
      // products (S symmetric: the lower-left block is the upper-right one transposed).
      const MpcStateMatrix& A = stages[static_cast<std::size_t>(l + 1)]->A;
      const auto P = A.block<6, 6>(0, 6);
      const auto V = A.block<6, 6>(6, 6);
      x_pv.noalias() = S.topLeftCorner<6, 6>() * P;
      x_pv.noalias() += S.topRightCorner<6, 6>() * V;
      x_vv.noalias() = S.bottomLeftCorner<6, 6>() * P;
      x_vv.noalias() += S.bottomRightCorner<6, 6>() * V;
      S.topRightCorner<6, 6>() = x_pv;
      S.bottomLeftCorner<6, 6>() = x_pv.transpose();
      S.bottomRightCorner<6, 6>().noalias() = P.transpose() * x_pv;
      S.bottomRightCorner<6, 6>().noalias() += V.transpose() * x_vv;
      S.diagonal() += weights;
    }
    // 2·(Q_l^l)ᵀ = 2·B_lᵀ·S_l = 2·B_l,twistᵀ·S_l(twist, :).
    const auto b_l = twist_rows(*stages[static_cast<std::size_t>(l)]);
    int current = 0;
    qt_pose.noalias() = b_l.transpose().lazyProduct(2.0 * S.bottomLeftCorner<6, 6>());
    Eigen::Map<Cols6>(twist_buffers[current], m, 6).noalias() =
        b_l.transpose().lazyProduct(2.0 * S.bottomRightCorner<6, 6>());
    for (int j = l; j >= 0; --j) {
      const DiscreteModel& stage = *stages[static_cast<std::size_t>(j)];
      const Eigen::Map<Cols6> qt_twist(twist_buffers[current], m, 6);
      // H(l, j) = Q_jᵀ·B_j (row block l, column block j: the lower triangle), mirrored above.
      Eigen::Map<Block, 0, Strided> lower(hessian.data() + j * m * ld + l * m, m, m, Strided(ld));
      lower.noalias() = qt_twist.lazyProduct(twist_rows(stage));
      if (j < l) {
        Eigen::Map<Block, 0, Strided> upper(hessian.data() + l * m * ld + j * m, m, m, Strided(ld));
        upper = lower.transpose();
      } else {
        // B_lᵀ·2S_l·B_l rounds differently above and below its diagonal: mirror one triangle so
        // that H is exactly symmetric (the QP dump and the Cholesky see one matrix).
        for (int a = 0; a < m; ++a)
          for (int b = a + 1; b < m; ++b) lower(a, b) = lower(b, a);
      }
      if (j == 0) break;
      // Q_{j−1}ᵀ = Q_jᵀ·A_j: pose columns unchanged, twist columns Q_poseᵀ·P + Q_twistᵀ·V.
      Eigen::Map<Cols6> next(twist_buffers[1 - current], m, 6);
      next.noalias() = qt_pose.lazyProduct(stage.A.block<6, 6>(0, 6));
      next.noalias() += qt_twist.lazyProduct(stage.A.block<6, 6>(6, 6));
      current = 1 - current;
    }
  }
}

}  // namespace

void TimeVaryingPrediction::hessian(const MpcState& stage_weights, double input_weight,
                                    MatrixX& hessian) {
  const int m = num_inputs_;
  double* sweep = sweep_.data();
  switch (m) {
    case 6:
      hessian_sweep<6>(stages_, stage_weights, m, cost_to_go_, scratch_pv_, scratch_vv_, sweep,
                       hessian);
      break;
    case 7:
      hessian_sweep<7>(stages_, stage_weights, m, cost_to_go_, scratch_pv_, scratch_vv_, sweep,
                       hessian);
      break;
    case 8:
      hessian_sweep<8>(stages_, stage_weights, m, cost_to_go_, scratch_pv_, scratch_vv_, sweep,
                       hessian);
      break;
    case 10:
      hessian_sweep<10>(stages_, stage_weights, m, cost_to_go_, scratch_pv_, scratch_vv_, sweep,
                        hessian);
      break;
    case 12:
      hessian_sweep<12>(stages_, stage_weights, m, cost_to_go_, scratch_pv_, scratch_vv_, sweep,
                        hessian);
      break;
    default:
      hessian_sweep<Eigen::Dynamic>(stages_, stage_weights, m, cost_to_go_, scratch_pv_,
                                    scratch_vv_, sweep, hessian);
      break;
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
  const int m = num_inputs_;
  MatrixX E = MatrixX::Zero(num_outputs(), num_variables());
  for (int i = 0; i < horizon_; ++i) {
    const DiscreteModel& stage = *stages_[static_cast<std::size_t>(i)];
    if (i > 0)
      E.block(i * kMpcStateSize, 0, kMpcStateSize, i * m) =
          stage.A * E.block((i - 1) * kMpcStateSize, 0, kMpcStateSize, i * m);
    E.block(i * kMpcStateSize, i * m, kMpcStateSize, m) = stage.B;
  }
  return E;
}

}  // namespace cdpr::control
