#pragma once
//! How wrong the MPC's prediction models are over the horizon (the paper's conclusion: the
//! modelling error of one LTI model over the horizon "should be quantified").
//!
//! From a state y_0 = [p; rpy; ṗ; ω] at time t and a tension plan U = [τ_0; …; τ_{N−1}] (N),
//! three open-loop predictions of y_1 … y_N, with τ_k held over [t + k·Δt, t + (k+1)·Δt):
//!
//! - LTI (the paper's MPC): the discrete model at y_0 (control::Discretizer, as the MPC builds it)
//!   held over the horizon, y_{k+1} = A·y_k + B·τ_k + v;
//! - LTV (`model: ltv`): y_{k+1} = A_k·y_k + B_k·τ_k + v_k, stage 0 discretised at y_0, stage
//!   k ≥ 1 at control::reference_state(reference.sample(t + k·Δt)) (control/mpc_prediction.hpp);
//! - the truth: the nonlinear rigid-body dynamics of the same robot model (sim::RigidPlant: RKMK4
//!   on SO(3), `substeps` steps per Δt), without disturbances — the MPC does not know them, and
//!   what is measured is the error of its model, not of its knowledge of the world.
//!
//! Errors per stage k = 1 … N: e_trans = ‖p_pred − p_true‖ (m) and e_rot = angle of
//! R(rpy_pred)·R_trueᵀ (rad).
#include <string_view>
#include <vector>

#include "cdpr/control/mpc_prediction.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/tick_observer.hpp"
#include "cdpr/trajectory/trajectory.hpp"

namespace cdpr::sim {

//! The MPC's two prediction models (the values of `controllers.mpc.model`).
enum class PredictionModel { lti, ltv };
std::string_view to_string(PredictionModel model);

struct PredictionErrorSettings {
  int horizon = 20;         //!< N, stages (>= 1)
  double time_step = 1e-3;  //!< Δt, s: the MPC's control period and prediction step
  int substeps = 10;        //!< RKMK4 steps per Δt of the nonlinear truth (>= 1)
  control::EulerPropagation propagation = control::EulerPropagation::rate_map;  //!< as the MPC
};

//! Errors per stage: entry k − 1 is stage k (k = 1 … N).
struct StageErrors {
  VectorX translation;  //!< e_trans, m
  VectorX rotation;     //!< e_rot, rad
};

//! The three predictions from one state and plan. Sizes every workspace at construction.
class PredictionErrorEvaluator {
 public:
  //! Keeps a reference to `model` (it must outlive the evaluator). Throws cdpr::ArgumentError
  //! for horizon < 1, substeps < 1 or a time step that is not positive and finite.
  PredictionErrorEvaluator(const model::RobotModel& model, const PredictionErrorSettings& settings);

  //! From (pose, twist) at time t with the plan (N·m tensions, N; stage k is entries k·m …),
  //! fills `lti` and `ltv` (sized N). The reference gives the LTV stages' linearisation points.
  //! Throws cdpr::ArgumentError for a plan of another size.
  void evaluate(double t, const model::PlatformPose& pose, const TwistVector& twist,
                const VectorX& plan, const trajectory::Trajectory& reference, StageErrors& lti,
                StageErrors& ltv);

  //! Of the last evaluate(), entry k − 1 for stage k: the predicted states and the true poses.
  const std::vector<control::MpcState>& lti_states() const { return lti_states_; }
  const std::vector<control::MpcState>& ltv_states() const { return ltv_states_; }
  const std::vector<model::PlatformPose>& true_poses() const { return true_poses_; }

  const PredictionErrorSettings& settings() const { return settings_; }

 private:
  const model::RobotModel& model_;
  PredictionErrorSettings settings_;
  control::Discretizer discretizer_;
  control::DiscreteModel start_model_, stage_model_;
  RigidPlant truth_;
  VectorX tension_;
  std::vector<Disturbance> no_disturbances_;
  std::vector<control::MpcState> lti_states_, ltv_states_;
  std::vector<model::PlatformPose> true_poses_;
};

//! One sampled step of the closed loop.
struct PredictionSample {
  double t = 0.0;                        //!< s
  PoseVector pose = PoseVector::Zero();  //!< true pose at t (y_0's pose)
  double reference_speed = 0.0;          //!< ‖ṗ_ref(t)‖, m/s
  double platform_speed = 0.0;           //!< ‖ṗ(t)‖ (true), m/s
  double reference_angular_speed = 0.0;  //!< ‖ω_ref(t)‖, rad/s
  double platform_angular_speed = 0.0;   //!< ‖ω(t)‖ (true), rad/s
  StageErrors lti, ltv;
};

struct PredictionErrorRecord {
  int horizon = 0;
  double time_step = 0.0;  //!< s
  int every = 1;           //!< one sample every `every` control steps
  std::vector<PredictionSample> samples;
  //! Sampled steps left out because the MPC did not apply its QP's answer (its QP failed and it
  //! fell back on an earlier plan: the plan of the step is not what drove the loop).
  long long skipped = 0;
};

//! Watches a closed loop whose controller is a control::MpcController: at every `every`-th tick
//! (from tick 0) the prediction error of the plan the MPC applied (last_result().x), from the TRUE
//! plant state (not the measurement: the model's error, not the sensor's).
class PredictionErrorObserver final : public TickObserver {
 public:
  //! `model` is the MPC's robot model, `reference` the loop's trajectory (both must outlive the
  //! observer). Throws cdpr::ArgumentError for every < 1 (and as PredictionErrorEvaluator).
  PredictionErrorObserver(const model::RobotModel& model, const trajectory::Trajectory& reference,
                          const PredictionErrorSettings& settings, int every);

  //! Throws cdpr::ArgumentError when the controller is not the MPC or its horizon is not the
  //! settings' one.
  void on_tick(const Tick& tick) override;

  const PredictionErrorRecord& record() const { return record_; }

 private:
  const trajectory::Trajectory& reference_;
  PredictionErrorEvaluator evaluator_;
  PredictionErrorRecord record_;
};

}  // namespace cdpr::sim
