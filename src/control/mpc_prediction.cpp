#include "cdpr/control/mpc_prediction.hpp"

#include <Eigen/Cholesky>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::control {

MpcState mpc_state(const PlatformState& state) {
  MpcState y;
  y << state.pose_vector, state.twist;
  return y;
}

PlatformState reference_state(const trajectory::TrajectorySample& sample) {
  PlatformState state;
  state.pose = {sample.pose.head<3>(), sample.rotation};
  state.pose_vector = sample.pose;
  state.twist = sample.velocity;
  return state;
}

Discretizer::Discretizer(const model::RobotModel& model, double time_step,
                         EulerPropagation propagation)
    : model_(&model),
      time_step_(time_step),
      propagation_(propagation),
      cables_(model::make_cable_state(model)) {
  if (!(time_step > 0.0))
    throw ArgumentError("Discretizer: time step must be > 0 s, got " + format_number(time_step));
}

DiscreteModel Discretizer::make_model() const {
  DiscreteModel m;
  m.B = MpcInputMatrix::Zero(kMpcStateSize, model_->num_cables());
  return m;
}

void Discretizer::discretize(const PlatformState& state, DiscreteModel& out) {
  model::compute_cable_state(*model_, state.pose, cables_);
  model::compute_dynamics(*model_, state.pose, state.twist, dynamics_);
  const double dt = time_step_;
  // M is symmetric positive definite (mass and inertia about the reference point): LDLᵀ on the
  // fixed-size 6×6 allocates nothing.
  const Eigen::LDLT<Matrix6> mass(dynamics_.mass_matrix);

  out.A.setIdentity();
  Matrix3 euler_rate = Matrix3::Identity();
  out.euler_singular = false;
  if (propagation_ == EulerPropagation::rate_map) {
    const RpyRateMap map = rpy_rates_from_angular_velocity(state.pose_vector.tail<3>());
    if (map.singular)
      out.euler_singular = true;  // no T⁻¹ at gimbal lock: keep the paper's identity
    else
      euler_rate = map.matrix;
  }
  out.A.block<3, 3>(0, 6) = dt * Matrix3::Identity();
  out.A.block<3, 3>(3, 9) = dt * euler_rate;
  out.A.block<6, 6>(6, 6) -= dt * mass.solve(dynamics_.coriolis_matrix);

  out.B.topRows<6>().setZero();
  out.B.bottomRows<6>() = mass.solve(cables_.wrench_matrix);  // solved in place, no temporary
  out.B.bottomRows<6>() *= dt;
  out.v.head<6>().setZero();
  out.v.tail<6>() = dt * mass.solve(dynamics_.gravity_wrench);
  out.Bd.topRows<6>().setZero();
  out.Bd.bottomRows<6>() = mass.solve(Matrix6::Identity());
  out.Bd.bottomRows<6>() *= dt;
}

CondensedPrediction::CondensedPrediction(int num_inputs, int horizon)
    : num_inputs_(num_inputs), horizon_(horizon) {
  if (num_inputs < 1 || horizon < 1)
    throw ArgumentError("CondensedPrediction: need num_inputs >= 1 and horizon >= 1, got " +
                        std::to_string(num_inputs) + " and " + std::to_string(horizon));
  model_.B = MpcInputMatrix::Zero(kMpcStateSize, num_inputs);
  markov_.assign(static_cast<std::size_t>(horizon),
                 MpcInputMatrix::Zero(kMpcStateSize, num_inputs));
  markov_all_ = MpcInputMatrix::Zero(kMpcStateSize, num_inputs * horizon);
  weighted_all_ = markov_all_;
  markov_t_all_ = MatrixX::Zero(num_inputs, kMpcStateSize * horizon);
  block_sum_ = MatrixX::Zero(num_inputs, num_inputs);
}

void CondensedPrediction::update(const DiscreteModel& model) {
  if (model.B.cols() != num_inputs_)
    throw ArgumentError("CondensedPrediction::update: B has " + std::to_string(model.B.cols()) +
                        " columns, expected " + std::to_string(num_inputs_));
  model_.A = model.A;
  model_.B = model.B;
  model_.v = model.v;
  model_.Bd = model.Bd;
  model_.euler_singular = model.euler_singular;
  // Coefficient-based (lazy) products: at 12×12 by 12×m Eigen's blocked GEMM costs more in
  // set-up than in flops.
  const int m = num_inputs_;
  markov_all_.leftCols(m) = model.B;
  for (int k = 1; k < horizon_; ++k)
    markov_all_.middleCols(k * m, m) = model_.A.lazyProduct(markov_all_.middleCols((k - 1) * m, m));
  for (int k = 0; k < horizon_; ++k)
    markov_[static_cast<std::size_t>(k)] = markov_all_.middleCols(k * m, m);
}

void CondensedPrediction::free_response(const MpcState& y0, VectorX& out) const {
  MpcState y = y0;
  for (int i = 0; i < horizon_; ++i) {
    y = model_.A * y + model_.v;
    out.segment<kMpcStateSize>(i * kMpcStateSize) = y;
  }
}

void CondensedPrediction::forced_response(const VectorX& inputs, VectorX& out) const {
  MpcState z = MpcState::Zero();
  for (int i = 0; i < horizon_; ++i) {
    z = model_.A * z;
    z.noalias() += model_.B * inputs.segment(i * num_inputs_, num_inputs_);
    out.segment<kMpcStateSize>(i * kMpcStateSize) = z;
  }
}

namespace {

//! The blocks of EᵀK_Y·E (see CondensedPrediction::hessian) for m = M (Eigen::Dynamic: any m).
//! Pᵀ is given explicitly (m×12, column-major), so each column of Pᵀ·W is twelve scaled copies
//! of contiguous m-vectors, which vectorises along the column; a transposed view would make every
//! entry a strided 12-term dot product. At fixed M the compiler also keeps a result column in
//! registers and unrolls the mirrored (transposed) store.
template <int M>
void hessian_blocks(int m, int horizon, const double* markov_t, const double* weighted,
                    double* sum_storage, MatrixX& hessian) {
  using Block = Eigen::Matrix<double, M, M>;
  using Stride = Eigen::OuterStride<>;
  const Eigen::Index ld = hessian.rows();
  Eigen::Map<Block> sum(sum_storage, m, m);
  for (int d = 0; d < horizon; ++d) {
    sum.setZero();
    for (int s = 0; s + d < horizon; ++s) {
      const Eigen::Map<const Eigen::Matrix<double, M, kMpcStateSize>> pt(
          markov_t + (s + d) * kMpcStateSize * m, m, kMpcStateSize);
      const Eigen::Map<const Eigen::Matrix<double, kMpcStateSize, M>> w(
          weighted + s * m * kMpcStateSize, kMpcStateSize, m);
      sum.noalias() += pt.lazyProduct(w);
      const int l = horizon - 1 - s, j = l - d;
      Eigen::Map<Block, 0, Stride> upper(hessian.data() + l * m * ld + j * m, m, m, Stride(ld));
      upper = sum;
      if (d > 0) {
        Eigen::Map<Block, 0, Stride> lower(hessian.data() + j * m * ld + l * m, m, m, Stride(ld));
        lower = sum.transpose();
      } else {
        // Diagonal blocks: PᵀKP rounds differently above and below; mirror the upper triangle
        // so that H is exactly symmetric (the QP dump and the Cholesky see one matrix).
        for (int a = 0; a < m; ++a)
          for (int b = a + 1; b < m; ++b) upper(b, a) = upper(a, b);
      }
    }
  }
}

}  // namespace

void CondensedPrediction::hessian(const MpcState& stage_weights, double input_weight,
                                  MatrixX& hessian) {
  const int m = num_inputs_, n = horizon_;
  // The factor 2 of H = 2·(EᵀK_Y·E + K_U) is folded into the weighted blocks.
  weighted_all_ = (2.0 * stage_weights).asDiagonal() * markov_all_;
  for (int k = 0; k < n; ++k)
    markov_t_all_.middleCols(k * kMpcStateSize, kMpcStateSize) =
        markov_all_.middleCols(k * m, m).transpose();
  // Block (j, l), j ≤ l, of EᵀK_Y·E is Σ_{i=l}^{N−1} P_{i−j}ᵀ·K·P_{i−l}. With d = l − j and
  // s = i − l it is S(d, N−1−l), S(d, L) = Σ_{s=0}^{L} P_{s+d}ᵀ·K·P_s: for each diagonal d a
  // running sum over s gives every block of that diagonal, N(N+1)/2 m×12×m products in all.
  // (Measured, N = 20, m = 8, AVX-512: strided Pᵀ views, 32 µs for the whole build; one
  // (N·m)×12×(N·m) GEMM of all pairs, twice the flops, 44 µs; this, see docs/performance.md.)
  const double* pt = markov_t_all_.data();
  const double* w = weighted_all_.data();
  double* sum = block_sum_.data();
  switch (m) {
    case 6:
      hessian_blocks<6>(m, n, pt, w, sum, hessian);
      break;
    case 7:
      hessian_blocks<7>(m, n, pt, w, sum, hessian);
      break;
    case 8:
      hessian_blocks<8>(m, n, pt, w, sum, hessian);
      break;
    case 10:
      hessian_blocks<10>(m, n, pt, w, sum, hessian);
      break;
    case 12:
      hessian_blocks<12>(m, n, pt, w, sum, hessian);
      break;
    default:
      hessian_blocks<Eigen::Dynamic>(m, n, pt, w, sum, hessian);
      break;
  }
  hessian.diagonal().array() += 2.0 * input_weight;
}

void CondensedPrediction::gradient(const MpcState& stage_weights, const VectorX& residual,
                                   VectorX& gradient) {
  // g_j = 2·Σ_{i≥j} P_{i−j}ᵀ·K·r_i = 2·Bᵀ·q_j with q_j = K·r_j + Aᵀ·q_{j+1}, q_N = 0.
  costate_.setZero();
  for (int j = horizon_ - 1; j >= 0; --j) {
    const MpcState weighted =
        stage_weights.cwiseProduct(residual.segment<kMpcStateSize>(j * kMpcStateSize));
    costate_ = weighted + model_.A.transpose() * costate_;
    gradient.segment(j * num_inputs_, num_inputs_).noalias() =
        2.0 * model_.B.transpose() * costate_;
  }
}

MatrixX CondensedPrediction::prediction_matrix_D() const {
  MatrixX D(num_outputs(), kMpcStateSize);
  MpcStateMatrix power = model_.A;
  for (int i = 0; i < horizon_; ++i) {
    D.middleRows(i * kMpcStateSize, kMpcStateSize) = power;
    power = model_.A * power;
  }
  return D;
}

MatrixX CondensedPrediction::prediction_matrix_E() const {
  MatrixX E = MatrixX::Zero(num_outputs(), num_variables());
  for (int i = 0; i < horizon_; ++i)
    for (int j = 0; j <= i; ++j)
      E.block(i * kMpcStateSize, j * num_inputs_, kMpcStateSize, num_inputs_) =
          markov_[static_cast<std::size_t>(i - j)];
  return E;
}

VectorX CondensedPrediction::prediction_vector_F() const {
  VectorX F(num_outputs());
  MpcState sum = MpcState::Zero(), power_v = model_.v;
  for (int i = 0; i < horizon_; ++i) {
    sum += power_v;  // Σ_{k=0..i} A^k·v
    F.segment<kMpcStateSize>(i * kMpcStateSize) = sum;
    power_v = model_.A * power_v;
  }
  return F;
}

}  // namespace cdpr::control
