#include "cdpr/control/mpc.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cdpr/control/mpc_prediction.hpp"
#include "cdpr/control/mpc_time_varying_prediction.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/rate_limited_solver.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "mpc_cost_terms.hpp"
#include "mpc_stage_cache.hpp"

namespace cdpr::control {

std::string_view to_string(MpcTensionSource source) {
  switch (source) {
    case MpcTensionSource::qp_solution:
      return "qp_solution";
    case MpcTensionSource::previous_plan:
      return "previous_plan";
    case MpcTensionSource::projected_iterate:
      return "projected_iterate";
    case MpcTensionSource::feasible_iterate:
      return "feasible_iterate";
  }
  return "unknown";
}

std::string_view to_string(MpcPredictionModel model) {
  switch (model) {
    case MpcPredictionModel::lti:
      return "lti";
    case MpcPredictionModel::ltv:
      return "ltv";
  }
  return "unknown";
}

std::string_view to_string(MpcTensionReference reference) {
  switch (reference) {
    case MpcTensionReference::zero:
      return "zero";
    case MpcTensionReference::static_pose:
      return "static";
    case MpcTensionReference::dynamic:
      return "dynamic";
  }
  return "unknown";
}

namespace {

void validate(const MpcSettings& s, double control_period) {
  const auto fail = [](const std::string& what) { throw ArgumentError("MpcSettings: " + what); };
  // B's pose rows are zero (τ changes the velocity first), so with one step the predicted pose
  // does not depend on τ₀ and the pose weight cannot act: at least two steps.
  if (s.horizon < 2) fail("horizon must be >= 2, got " + std::to_string(s.horizon));
  if (s.warm_start_shift < 0 || s.warm_start_shift >= s.horizon)
    fail("warm_start_shift must be in [0, horizon), got " + std::to_string(s.warm_start_shift));
  if (!s.weight_pose.allFinite() || (s.weight_pose.array() < 0.0).any())
    fail("weight_pose must be finite and >= 0");
  if (!s.weight_velocity.allFinite() || (s.weight_velocity.array() < 0.0).any())
    fail("weight_velocity must be finite and >= 0");
  // K_U > 0 keeps H positive definite: EᵀK_Y·E is singular along the internal-force directions
  // (W·τ = 0) for m > 6.
  if (!(s.weight_tension > 0.0) || !std::isfinite(s.weight_tension))
    fail("weight_tension must be finite and > 0, got " + format_number(s.weight_tension));
  if (!(s.max_tension_rate > 0.0) || !std::isfinite(s.max_tension_rate))
    fail("max_tension_rate must be finite and > 0 N/s, got " + format_number(s.max_tension_rate));
  if (!(s.weight_tension_rate >= 0.0) || !std::isfinite(s.weight_tension_rate))
    fail("weight_tension_rate must be finite and >= 0, got " +
         format_number(s.weight_tension_rate));
  if (s.prediction_model != MpcPredictionModel::lti &&
      s.prediction_model != MpcPredictionModel::ltv)
    fail("prediction_model must be lti or ltv");
  if (s.tension_reference != MpcTensionReference::zero &&
      s.tension_reference != MpcTensionReference::static_pose &&
      s.tension_reference != MpcTensionReference::dynamic)
    fail("tension_reference must be zero, static_pose or dynamic");
  if (!(control_period > 0.0) || !std::isfinite(control_period))
    fail("control period must be finite and > 0 s, got " + format_number(control_period));
  // d̂ comes from the observer: offset-free needs one.
  if (s.offset_free && s.estimator == MpcEstimator::none)
    fail("offset_free needs an estimator (estimator = kalman)");
  if (s.estimator == MpcEstimator::kalman) s.observer.validate();
}

double microseconds(std::chrono::steady_clock::time_point a,
                    std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

struct MpcController::Impl {
  Impl(std::shared_ptr<const model::RobotModel> robot, MpcSettings s, double period)
      : model(std::move(robot)),
        settings(std::move(s)),
        dt(period),
        m(model->num_cables()),
        horizon(settings.horizon),
        n(m * horizon),
        rate_step(settings.max_tension_rate * period),
        discretizer(*model, period, EulerPropagation::rate_map),
        discrete(discretizer.make_model()),
        prediction(m, horizon),
        solver(n, n, 0, settings.qp),
        rate_solver(horizon, m, settings.qp),
        distributor(*model) {
    stage_weights << settings.weight_pose, settings.weight_velocity;
    const bool ltv = settings.prediction_model == MpcPredictionModel::ltv;
    const bool static_reference = settings.tension_reference != MpcTensionReference::zero;
    const bool dynamic_reference = settings.tension_reference == MpcTensionReference::dynamic;
    if (ltv || static_reference)
      stage_cache.emplace(*model, dt, horizon, ltv, static_reference, dynamic_reference);
    if (ltv) {
      varying_prediction.emplace(m, horizon);
      stage_models.assign(static_cast<std::size_t>(horizon), nullptr);
    }
    if (static_reference) reference_tensions.setZero(n);
    problem = qp::Problem::zeros(n, n, 0);
    for (int k = 0; k < horizon; ++k) {
      problem.lb.segment(k * m, m) = model->tension_min();
      problem.ub.segment(k * m, m) = model->tension_max();
    }
    // Rate rows, constant: block k is τ_k − τ_{k−1} (k ≥ 1) and τ_0 alone for k = 0, whose
    // bounds carry the previously applied tension.
    problem.A.setZero();
    for (int i = 0; i < n; ++i) {
      problem.A(i, i) = 1.0;
      if (i >= m) problem.A(i, i - m) = -1.0;
    }
    problem.lA.setConstant(-rate_step);
    problem.uA.setConstant(rate_step);
    free.setZero(12 * horizon);
    residual.setZero(12 * horizon);
    plan.setZero(n);
    previous.setZero(m);
    applied.setZero(m);
    guess.bounds.setZero(n);
    guess.rows.setZero(n);
    result.x.setZero(n);
    if (settings.estimator == MpcEstimator::kalman) observer.emplace(*model, settings.observer, dt);
    if (settings.drive.enabled) {
      drive.emplace(*model, settings.drive, dt);
      command.setZero(m);
    }
  }

  void set_previous(const VectorX& tau) { previous = tau; }

  //! Model, prediction, reference and the QP terms at this state, for the prediction's
  //! disturbance wrench `disturbance_wrench` (an observer sets it before this is called).
  void build(double t, const PlatformState& state, const trajectory::Trajectory& reference) {
    problem.lA.head(m) = previous.array() - rate_step;
    problem.uA.head(m) = previous.array() + rate_step;
    discretizer.discretize(state, discrete);
    timing.stages_computed = stage_cache ? stage_cache->prepare(t, reference) : 0;
    timing.reference_solves = 0;
    const MpcState y0 = mpc_state(state);
    if (varying_prediction) {
      // Stage 0 at the measured state, stage k >= 1 at the reference (reference_state()).
      stage_models[0] = &discrete;
      for (int k = 1; k < horizon; ++k)
        stage_models[static_cast<std::size_t>(k)] = &stage_cache->stage(k).model;
      varying_prediction->update(stage_models.data());
      varying_prediction->free_response(y0, disturbance_wrench, free);
    } else {
      // The LTI model holds over the horizon, so the wrench is part of its constant v.
      if (!disturbance_wrench.isZero(0.0)) discrete.v.noalias() += discrete.Bd * disturbance_wrench;
      prediction.update(discrete);
      prediction.free_response(y0, free);
    }
    const Vector3 rpy_now = state.pose_vector.tail<3>();
    for (int i = 0; i < horizon; ++i) {
      const trajectory::TrajectorySample ref = reference.sample(t + (i + 1) * dt);
      MpcState w;
      w.head<3>() = ref.pose.head<3>();
      // Euler reference unwrapped next to the current angles, so a yaw near ±π does not show
      // up as a 2π error.
      for (int a = 0; a < 3; ++a) w(3 + a) = rpy_now(a) + wrap_angle(ref.pose(3 + a) - rpy_now(a));
      w.tail<6>() = ref.velocity;
      residual.segment<12>(12 * i) = free.segment<12>(12 * i) - w;
    }
    if (varying_prediction) {
      varying_prediction->hessian(stage_weights, settings.weight_tension, problem.H);
      varying_prediction->gradient(stage_weights, residual, problem.g);
    } else {
      prediction.hessian(stage_weights, settings.weight_tension, problem.H);
      prediction.gradient(stage_weights, residual, problem.g);
    }
    cost_constant = 0.0;
    for (int i = 0; i < horizon; ++i) {
      const auto r = residual.segment<12>(12 * i);
      cost_constant += r.dot(stage_weights.cwiseProduct(r));
    }
    if (settings.tension_reference != MpcTensionReference::zero) {
      // τ_k acts towards the pose of t + (k+1)·Δt (stage k+1): there it holds the platform
      // against gravity and the assumed wrench d, W·τ_ref = −g − d.
      // With d ≠ 0 (offset-free) the limits-aware distribution of −(g + d), not W⁺·(−d) on top
      // of the static tensions: at the goal pose that would put two cables below τmin, a target
      // the QP cannot reach, and leave ≈ 36 µm of offset (docs/mpc.md).
      const double tolerance = 1e-3 * std::max(model->mass() * model->gravity(), 1.0);  // N
      for (int k = 0; k < horizon; ++k)
        timing.reference_solves += stage_cache->reference_tension(
            k + 1, disturbance_wrench, tolerance, reference_tensions.segment(k * m, m));
      cost_constant +=
          detail::add_tension_reference(settings.weight_tension, reference_tensions, problem.g);
    }
    if (settings.weight_tension_rate > 0.0)
      cost_constant += detail::add_tension_rate(settings.weight_tension_rate, horizon, previous,
                                                problem.H, problem.g);
  }

  //! The state the QP starts from: the measurement, or the observer's estimate after one tick
  //! (predicted with the tension applied over the last period, corrected with the measurement).
  const PlatformState& qp_state(double t, const PlatformState& measured) {
    if (!observer) return measured;
    // reset() estimated the state of its own instant: a step at that instant brings nothing new.
    if (std::abs(t - observer_time) > 0.5 * dt) {
      observer->update(measured, previous);
      observer_time = t;
    }
    if (settings.offset_free) disturbance_wrench = observer->disturbance();
    return observer->estimated_state();
  }

  //! Clips τ into the rate window around the previous tension intersected with the limits; when
  //! they do not meet (previous tension outside the limits) the limits win. NaN → previous.
  //! Returns the largest change, N.
  double make_admissible(VectorX& tau) const {
    double change = 0.0;
    for (int i = 0; i < m; ++i) {
      const double low = model->tension_min()[i], high = model->tension_max()[i];
      double lo = std::max(low, previous[i] - rate_step);
      double hi = std::min(high, previous[i] + rate_step);
      if (lo > hi) lo = hi = std::clamp(previous[i], low, high);
      double value = tau[i];
      if (!std::isfinite(value)) value = std::clamp(previous[i], lo, hi);
      const double clipped = std::clamp(value, lo, hi);
      change = std::isfinite(tau[i]) ? std::max(change, std::abs(clipped - tau[i])) : HUGE_VAL;
      tau[i] = clipped;
    }
    return change;
  }

  //! Warm start for the next step: the active set shifted by one stage, the last stage repeated.
  void shift_guess(const qp::ActiveSet& last) {
    for (int k = 0; k + 1 < horizon; ++k) {
      guess.bounds.segment(k * m, m) = last.bounds.segment((k + 1) * m, m);
      guess.rows.segment(k * m, m) = last.rows.segment((k + 1) * m, m);
    }
    guess.bounds.tail(m) = last.bounds.tail(m);
    guess.rows.tail(m) = last.rows.tail(m);
  }

  std::shared_ptr<const model::RobotModel> model;
  MpcSettings settings;
  double dt;
  int m, horizon, n;
  double rate_step;  //!< max |τ_k − τ_{k−1}| per period, N
  MpcState stage_weights;
  Discretizer discretizer;
  DiscreteModel discrete;
  CondensedPrediction prediction;                           //!< `model: lti`
  std::optional<TimeVaryingPrediction> varying_prediction;  //!< `model: ltv`
  std::vector<const DiscreteModel*> stage_models;           //!< ltv: stage k's model
  //! Per reference time: LTV stage models, static tensions (ltv or tension_reference: static).
  std::optional<detail::MpcStageCache> stage_cache;
  VectorX reference_tensions;  //!< τ_ref stacked over the horizon (tension_reference: static)
  //! The constant external wrench d the prediction assumes (world frame, N and N·m, the sign of
  //! sim disturbances): every stage gets + Bd_k·d. Zero for the paper's MPC.
  Vector6 disturbance_wrench = Vector6::Zero();
  qp::DenseSolver solver;
  qp::RateLimitedSolver rate_solver;
  tension::TensionDistributor distributor;
  qp::Problem problem;
  qp::Result result;
  qp::ActiveSet guess;
  bool have_guess = false;
  VectorX free, residual;
  double cost_constant = 0.0;
  VectorX plan;        //!< last solved U
  int plan_next = -1;  //!< stage of `plan` to apply at the next step; -1: no plan
  VectorX previous;    //!< tension applied at the last step (or the start-up one)
  VectorX applied;     //!< tension applied at this step
  MpcTensionSource source = MpcTensionSource::qp_solution;
  MpcStepTiming timing;
  std::optional<MpcObserver> observer;  //!< estimator = kalman
  double observer_time = 0.0;           //!< instant of the observer's estimate, s
  std::optional<WinchDriveStage> drive;  //!< settings.drive
  VectorX command;                       //!< the drive stage's tension command (N)
};

MpcController::MpcController(std::shared_ptr<const model::RobotModel> model, MpcSettings settings,
                             double control_period) {
  if (!model) throw ArgumentError("MpcController: null robot model");
  validate(settings, control_period);
  impl_ = std::make_unique<Impl>(std::move(model), std::move(settings), control_period);
}

MpcController::~MpcController() = default;

void MpcController::reset(double t0, const PlatformState& state,
                          const trajectory::Trajectory& reference) {
  Impl& s = *impl_;
  // Start-up tension: the static min-norm distribution that holds the platform at the initial
  // pose (W·τ = −g); the first rate row is measured against it.
  const model::CableState cables = model::cable_state(*s.model, state.pose);
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(*s.model, state.pose, terms);
  VectorX tau(s.m);
  s.distributor.solve(cables.wrench_matrix, -terms.gravity_wrench, tau);
  s.set_previous(tau);
  s.applied = tau;
  s.plan_next = -1;
  s.have_guess = false;
  s.guess.bounds.setZero();
  s.guess.rows.setZero();
  s.result = qp::Result{};
  s.result.x.setZero(s.n);  // sized here so that the first step after reset allocates nothing
  s.result.y_bounds.setZero(s.n);
  s.result.y_rows.setZero(s.n);
  s.timing = {};
  if (s.stage_cache) s.stage_cache->clear();  // a new reference: nothing cached is known to hold
  // Offset-free: the estimate starts from no wrench; otherwise a user's known load is kept.
  if (s.settings.offset_free) s.disturbance_wrench.setZero();
  if (s.observer) {
    s.observer->reset(state);
    s.observer_time = t0;
  }
  // Warm-up: solve the QP of the initial state once, here in the set-up, so that the first
  // control step is hot-started like every later one (a cold start changes ≈ 22 constraints of
  // the working set; docs/performance.md). Its answer is not applied.
  s.build(t0, s.qp_state(t0, state), reference);
  if (s.settings.solver == MpcQpSolver::rate_limited) {
    s.rate_solver.solve(s.problem, s.result);
    s.have_guess = s.result.status == qp::Status::solved;
  } else {
    s.solver.solve(s.problem, s.result);
    s.have_guess = s.result.status == qp::Status::solved;
    if (s.have_guess) s.guess = s.solver.active_set();
  }
}

void MpcController::set_previous_tensions(const VectorX& tensions) {
  Impl& s = *impl_;
  if (tensions.size() != s.m || !tensions.allFinite())
    throw ArgumentError("MpcController::set_previous_tensions: need " + std::to_string(s.m) +
                        " finite tensions, got " + std::to_string(tensions.size()));
  s.set_previous(tensions);
}

void MpcController::step(double t, const PlatformState& state,
                         const trajectory::Trajectory& reference, VectorX& tensions,
                         ControlDiagnostics& diagnostics) {
  Impl& s = *impl_;
  using clock = std::chrono::steady_clock;
  const auto t_start = clock::now();
  const PlatformState& start = s.qp_state(t, state);
  s.build(t, start, reference);
  const auto t_built = clock::now();
  if (s.settings.solver == MpcQpSolver::rate_limited) {
    // Hot start: the last plan shifted by one stage with its working set (the solver keeps both).
    if (s.have_guess)
      s.rate_solver.solve_shifted(s.problem, s.result, s.settings.warm_start_shift);
    else
      s.rate_solver.solve(s.problem, s.result);
  } else if (s.have_guess) {
    s.solver.solve(s.problem, s.guess, s.result);
  } else {
    s.solver.solve(s.problem, s.result);
  }
  const auto t_solved = clock::now();
  s.timing.build_us = microseconds(t_start, t_built);
  s.timing.solve_us = microseconds(t_built, t_solved);

  const bool solved = s.result.status == qp::Status::solved && s.result.x.allFinite();
  // The primal solver's iterate is feasible at every iteration and its cost never above that of
  // the shifted last plan it started from: at the iteration cap it is the better answer.
  const bool early_exit = s.settings.solver == MpcQpSolver::rate_limited &&
                          s.result.status == qp::Status::iteration_limit && s.result.x.allFinite();
  if (solved || early_exit) {
    s.source = solved ? MpcTensionSource::qp_solution : MpcTensionSource::feasible_iterate;
    s.applied = s.result.x.head(s.m);
    s.plan = s.result.x;
    s.plan_next = 1;
    if (s.settings.solver == MpcQpSolver::dense) s.shift_guess(s.solver.active_set());
    s.have_guess = true;
  } else {
    if (s.plan_next >= 1 && s.plan_next < s.horizon) {
      // The last solved plan was admissible along its own chain of tensions; its next stage is
      // the best informed answer left.
      s.source = MpcTensionSource::previous_plan;
      s.applied = s.plan.segment(s.plan_next * s.m, s.m);
      ++s.plan_next;
    } else {
      s.source = MpcTensionSource::projected_iterate;
      s.plan_next = -1;
      if (s.result.x.size() == s.n)
        s.applied = s.result.x.head(s.m);
      else
        s.applied = s.previous;
    }
    s.have_guess = false;  // the failed active set is no guide: cold start next time
  }
  // A solved QP meets its bounds to the solver's relative tolerance; only a larger change counts
  // as the safety net acting.
  const double change = s.make_admissible(s.applied);
  const bool clipped = change > 1e-6 * std::max(1.0, s.model->tension_max().maxCoeff());

  if (s.drive) {
    s.drive->command(t, state, start, reference, s.applied, s.command);
    tensions = s.command;
  } else {
    tensions = s.applied;
  }
  diagnostics = ControlDiagnostics{};
  diagnostics.qp_status = s.result.status;
  diagnostics.qp_iterations = s.result.iterations;
  diagnostics.kkt_residual = s.result.kkt.max_relative();
  diagnostics.clipped = clipped || !solved;
  s.set_previous(s.applied);
}

double MpcController::control_period() const { return impl_->dt; }
double MpcController::max_tension_rate() const { return impl_->settings.max_tension_rate; }
const qp::Problem& MpcController::last_problem() const { return impl_->problem; }
const qp::Result& MpcController::last_result() const { return impl_->result; }
const VectorX& MpcController::last_tensions() const { return impl_->applied; }
MpcTensionSource MpcController::last_source() const { return impl_->source; }
const MpcStepTiming& MpcController::last_timing() const { return impl_->timing; }
const qp::RateLimitedSolver::Stats& MpcController::rate_solver_stats() const {
  return impl_->rate_solver.stats();
}
double MpcController::cost(const VectorX& plan) const {
  const Impl& s = *impl_;
  if (plan.size() != s.n)
    throw ArgumentError("MpcController::cost: need " + std::to_string(s.n) + " tensions, got " +
                        std::to_string(plan.size()));
  return 0.5 * plan.dot(s.problem.H * plan) + s.problem.g.dot(plan) + s.cost_constant;
}

double MpcController::last_cost() const {
  const Impl& s = *impl_;
  return s.result.x.size() == s.n ? cost(s.result.x) : 0.0;
}

const VectorX& MpcController::previous_tensions() const { return impl_->previous; }

void MpcController::set_disturbance_wrench(const Vector6& wrench) {
  if (!wrench.allFinite())
    throw ArgumentError("MpcController::set_disturbance_wrench: the wrench must be finite");
  impl_->disturbance_wrench = wrench;
}
const Vector6& MpcController::disturbance_wrench() const { return impl_->disturbance_wrench; }
const MpcSettings& MpcController::settings() const { return impl_->settings; }
const MpcObserver* MpcController::observer() const {
  return impl_->observer ? &*impl_->observer : nullptr;
}

}  // namespace cdpr::control
