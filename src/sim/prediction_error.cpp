#include "cdpr/sim/prediction_error.hpp"

#include <cmath>
#include <string>

#include "cdpr/control/mpc.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::sim {

std::string_view to_string(PredictionModel model) {
  switch (model) {
    case PredictionModel::lti:
      return "lti";
    case PredictionModel::ltv:
      return "ltv";
  }
  return "unknown";
}

namespace {

const PredictionErrorSettings& checked(const PredictionErrorSettings& s) {
  if (s.horizon < 1)
    throw ArgumentError("PredictionErrorEvaluator: horizon must be >= 1, got " +
                        std::to_string(s.horizon));
  if (s.substeps < 1)
    throw ArgumentError("PredictionErrorEvaluator: substeps must be >= 1, got " +
                        std::to_string(s.substeps));
  if (!(s.time_step > 0.0) || !std::isfinite(s.time_step))
    throw ArgumentError(
        "PredictionErrorEvaluator: time step must be a positive finite number "
        "of seconds, got " +
        format_number(s.time_step));
  return s;
}

void fill_errors(const std::vector<control::MpcState>& predicted,
                 const std::vector<model::PlatformPose>& truth, StageErrors& out) {
  const auto n = static_cast<Eigen::Index>(predicted.size());
  out.translation.resize(n);
  out.rotation.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const control::MpcState& y = predicted[static_cast<std::size_t>(k)];
    const model::PlatformPose& p = truth[static_cast<std::size_t>(k)];
    out.translation[k] = (y.head<3>() - p.position_world).norm();
    out.rotation[k] = rotation_angle(rotation_from_rpy(y.segment<3>(3)) * p.rotation.transpose());
  }
}

}  // namespace

PredictionErrorEvaluator::PredictionErrorEvaluator(const model::RobotModel& model,
                                                   const PredictionErrorSettings& settings)
    : model_(model),
      settings_(checked(settings)),
      discretizer_(model, settings.time_step, settings.propagation),
      start_model_(discretizer_.make_model()),
      stage_model_(discretizer_.make_model()),
      truth_(model),
      tension_(VectorX::Zero(model.num_cables())),
      lti_states_(static_cast<std::size_t>(settings.horizon)),
      ltv_states_(static_cast<std::size_t>(settings.horizon)),
      true_poses_(static_cast<std::size_t>(settings.horizon)) {}

void PredictionErrorEvaluator::evaluate(double t, const model::PlatformPose& pose,
                                        const TwistVector& twist, const VectorX& plan,
                                        const trajectory::Trajectory& reference, StageErrors& lti,
                                        StageErrors& ltv) {
  const int n = settings_.horizon, m = model_.num_cables();
  const double dt = settings_.time_step;
  if (plan.size() != static_cast<Eigen::Index>(n) * m)
    throw ArgumentError("PredictionErrorEvaluator: the plan has " + std::to_string(plan.size()) +
                        " tensions, expected horizon x cables = " + std::to_string(n * m));
  const control::PlatformState start = control::make_state(pose, twist);
  const control::MpcState y0 = control::mpc_state(start);
  discretizer_.discretize(start, start_model_);

  // LTI: the model at y_0 held over the horizon (the paper's MPC).
  control::MpcState y = y0;
  for (int k = 0; k < n; ++k) {
    y = start_model_.A * y + start_model_.B * plan.segment(k * m, m) + start_model_.v;
    lti_states_[static_cast<std::size_t>(k)] = y;
  }
  // LTV: stage 0 at y_0 (the same model), stage k ≥ 1 at the reference at t + k·Δt.
  y = y0;
  for (int k = 0; k < n; ++k) {
    const control::DiscreteModel* stage = &start_model_;
    if (k > 0) {
      discretizer_.discretize(control::reference_state(reference.sample(t + k * dt)), stage_model_);
      stage = &stage_model_;
    }
    y = stage->A * y + stage->B * plan.segment(k * m, m) + stage->v;
    ltv_states_[static_cast<std::size_t>(k)] = y;
  }
  // The truth: the nonlinear model of the same robot, the same zero-order hold.
  truth_.set_state(pose, twist);
  for (int k = 0; k < n; ++k) {
    tension_ = plan.segment(k * m, m);
    truth_.advance(t + k * dt, dt, settings_.substeps, tension_, no_disturbances_);
    true_poses_[static_cast<std::size_t>(k)] = truth_.pose();
  }
  fill_errors(lti_states_, true_poses_, lti);
  fill_errors(ltv_states_, true_poses_, ltv);
}

PredictionErrorObserver::PredictionErrorObserver(const model::RobotModel& model,
                                                 const trajectory::Trajectory& reference,
                                                 const PredictionErrorSettings& settings, int every)
    : reference_(reference), evaluator_(model, settings) {
  if (every < 1)
    throw ArgumentError("PredictionErrorObserver: every must be >= 1 control step, got " +
                        std::to_string(every));
  record_.horizon = settings.horizon;
  record_.time_step = settings.time_step;
  record_.every = every;
}

void PredictionErrorObserver::on_tick(const Tick& tick) {
  if (tick.index % record_.every != 0) return;
  const auto* mpc = dynamic_cast<const control::MpcController*>(tick.controller);
  if (mpc == nullptr)
    throw ArgumentError("PredictionErrorObserver: the controller is " +
                        std::string(tick.controller->name()) + ", not the MPC");
  if (mpc->settings().horizon != record_.horizon)
    throw ArgumentError("PredictionErrorObserver: the MPC's horizon is " +
                        std::to_string(mpc->settings().horizon) + " steps, the settings' " +
                        std::to_string(record_.horizon));
  const control::MpcTensionSource source = mpc->last_source();
  if (source != control::MpcTensionSource::qp_solution &&
      source != control::MpcTensionSource::feasible_iterate) {
    ++record_.skipped;
    return;
  }
  if (record_.samples.empty()) {
    const long long expected = tick.last_index / record_.every + 1;
    record_.samples.reserve(static_cast<std::size_t>(expected));
  }
  PredictionSample& sample = record_.samples.emplace_back();
  const Plant& plant = *tick.plant;
  sample.t = tick.time;
  sample.pose = plant.pose().to_vector();
  sample.reference_speed = tick.reference->velocity.head<3>().norm();
  sample.platform_speed = plant.twist().head<3>().norm();
  sample.reference_angular_speed = tick.reference->velocity.tail<3>().norm();
  sample.platform_angular_speed = plant.twist().tail<3>().norm();
  evaluator_.evaluate(tick.time, plant.pose(), plant.twist(), mpc->last_result().x, reference_,
                      sample.lti, sample.ltv);
}

}  // namespace cdpr::sim
