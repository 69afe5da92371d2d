#include "mpc_stage_cache.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace cdpr::control::detail {

MpcStageCache::MpcStageCache(const model::RobotModel& model, double time_step, int stages,
                             bool models, bool tensions, bool dynamic)
    : model_(&model),
      time_step_(time_step),
      time_tolerance_(1e-6 * time_step),
      models_(models),
      tensions_(tensions),
      dynamic_(dynamic),
      discretizer_(model, time_step, EulerPropagation::rate_map),
      distributor_(model),
      cables_(model::make_cable_state(model)) {
  ring_.resize(static_cast<std::size_t>(stages));
  const int m = model.num_cables();
  for (MpcStage& stage : ring_) {
    stage.model = discretizer_.make_model();
    stage.static_tension = VectorX::Zero(m);
    stage.pseudo_inverse_t = Matrix6X::Zero(6, m);
    stage.wrench_matrix = Matrix6X::Zero(6, m);
    stage.holding_tension = VectorX::Zero(m);
  }
}

void MpcStageCache::clear() {
  for (MpcStage& stage : ring_) stage.time = std::numeric_limits<double>::quiet_NaN();
  head_ = 0;
  reference_ = nullptr;
}

int MpcStageCache::prepare(double t, const trajectory::Trajectory& reference) {
  if (&reference != reference_) clear();
  reference_ = &reference;
  // Where stage 1 (t + Δt) is, if it is cached: one step later it is the old stage 2.
  const double first = t + time_step_;
  for (int i = 0; i < size(); ++i) {
    if (same_time(ring_[static_cast<std::size_t>(i)].time, first)) {
      head_ = i;
      break;
    }
  }
  int computed = 0;
  for (int k = 1; k <= size(); ++k) {
    MpcStage& stage = ring_[static_cast<std::size_t>((head_ + k - 1) % size())];
    const double time = t + k * time_step_;
    if (same_time(stage.time, time)) continue;
    compute(stage, time, reference);
    ++computed;
  }
  return computed;
}

void MpcStageCache::compute(MpcStage& stage, double time, const trajectory::Trajectory& reference) {
  stage.time = time;
  stage.sample = reference.sample(time);
  stage.holding_wrench.setConstant(std::numeric_limits<double>::quiet_NaN());
  const Matrix6X* wrench_matrix = nullptr;
  const Vector6* gravity = nullptr;
  if (models_) {
    discretizer_.discretize(reference_state(stage.sample), stage.model);
    wrench_matrix = &discretizer_.cables().wrench_matrix;
    gravity = &discretizer_.dynamics().gravity_wrench;
  }
  if (!tensions_) return;
  if (wrench_matrix == nullptr) {  // not discretised: the kinematics and gravity alone
    const model::PlatformPose pose{stage.sample.pose.head<3>(), stage.sample.rotation};
    model::compute_cable_state(*model_, pose, cables_);
    model::compute_mass_and_gravity(*model_, pose, terms_);
    wrench_matrix = &cables_.wrench_matrix;
    gravity = &terms_.gravity_wrench;
  }
  stage.wrench_matrix = *wrench_matrix;
  stage.gravity = *gravity;
  if (dynamic_) {
    // The wrench the cables add to g must also accelerate the platform along the reference.
    const model::PlatformPose pose{stage.sample.pose.head<3>(), stage.sample.rotation};
    model::compute_dynamics(*model_, pose, stage.sample.velocity, terms_);
    stage.gravity.noalias() -= terms_.mass_matrix * stage.sample.acceleration;
    stage.gravity -= terms_.coriolis_wrench;
  }
  distributor_.solve(*wrench_matrix, -stage.gravity, stage.static_tension);
  // W has full row rank wherever the robot can hold the platform: W·Wᵀ is positive definite.
  const Matrix6 gram = wrench_matrix->lazyProduct(wrench_matrix->transpose());
  stage.pseudo_inverse_t = Eigen::LDLT<Matrix6>(gram).solve(*wrench_matrix);
}

bool MpcStageCache::reference_tension(int k, const Vector6& d, double tolerance,
                                      Eigen::Ref<VectorX> out) {
  MpcStage& stage = ring_[static_cast<std::size_t>((head_ + k - 1) % size())];
  if (d.isZero(0.0)) {
    out = stage.static_tension;
    return false;
  }
  // NaN (never solved for this time) fails the comparison: solve.
  const bool solve = !((d - stage.holding_wrench).cwiseAbs().maxCoeff() <= tolerance);
  if (solve) {
    const Vector6 held = -(stage.gravity + d);
    distributor_.solve(stage.wrench_matrix, held, stage.holding_tension);
    stage.holding_wrench = d;
  }
  out = stage.holding_tension;
  out.noalias() += stage.pseudo_inverse_t.transpose() * (stage.holding_wrench - d);
  return solve;
}

}  // namespace cdpr::control::detail
