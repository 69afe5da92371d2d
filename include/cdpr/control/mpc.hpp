#pragma once
//! Linear MPC of the paper (Section 3.2): the decision variables are the cable tensions over the
//! horizon, so redundancy resolution, tension limits and tension-rate limits live in one QP.
//! (Implementation and documentation: see src/control/mpc*.cpp and docs/mpc.md.)
#include <memory>
#include <optional>

#include "cdpr/control/controller.hpp"
#include "cdpr/control/mpc_observer.hpp"
#include "cdpr/control/winch_drive_stage.hpp"
#include "cdpr/qp/problem.hpp"
#include "cdpr/qp/rate_limited_solver.hpp"

namespace cdpr::control {

//! Which QP solver the MPC uses (both exact; docs/mpc.md and docs/performance.md compare them).
enum class MpcQpSolver {
  rate_limited,  //!< qp::RateLimitedSolver: primal active set on the bound/rate structure, hot
                 //!< start
  dense,         //!< qp::DenseSolver: Goldfarb–Idnani dual active set on the general form
};

//! The prediction model over the horizon (scenario key `model`; docs/mpc.md).
enum class MpcPredictionModel {
  lti,  //!< the paper's: the model at the current state held over the whole horizon
  ltv,  //!< stage 0 at the current state, stage k >= 1 at the reference's pose and twist at
        //!< t + k·Δt (reference_state() in mpc_prediction.hpp)
};

//! What the tension penalty K_U is measured from (scenario key `tension_reference`).
enum class MpcTensionReference {
  zero,         //!< the paper's: K_U·τ, which pulls every tension towards 0 N
  static_pose,  //!< K_U·(τ_k − τ_ref,k), τ_ref,k the static min-norm tensions (within the
                //!< limits) that hold the reference pose of t + (k+1)·Δt against g + d, d the
                //!< prediction's disturbance wrench
  dynamic,  //!< K_U·(τ_k − τ_ref,k), τ_ref,k the min-norm tensions (within the limits) of the
            //!< inverse dynamics along the reference at t + (k+1)·Δt:
            //!< W·τ_ref = M·ẍ_d + C·ẋ_d − g − d (feedforward of the acceleration)
};

std::string_view to_string(MpcPredictionModel model);       //!< "lti", "ltv"
std::string_view to_string(MpcTensionReference reference);  //!< "zero", "static", "dynamic"

//! What the MPC builds its QP from (docs/mpc.md, "Estimator and offset-free MPC").
enum class MpcEstimator {
  none,    //!< the measured state as it is (the paper)
  kalman,  //!< MpcObserver: a Kalman filter on [y; d] that measures the pose (and the twist)
};

struct MpcSettings {
  int horizon = 20;  //!< N >= 2 (the pose one step ahead does not depend on τ₀)
  Vector6 weight_pose = Vector6::Constant(6.0e9);     //!< diagonal of K_Y on pose errors
  Vector6 weight_velocity = Vector6::Constant(1e-2);  //!< diagonal of K_Y on velocity errors
  double weight_tension = 2.0e-5;                     //!< K_U = weight_tension · I
  double max_tension_rate = 8.0e5;                    //!< |τ̇_i| ≤ this, N/s
  MpcPredictionModel prediction_model = MpcPredictionModel::lti;
  MpcTensionReference tension_reference = MpcTensionReference::zero;
  //! w_r >= 0, 1/N²: adds w_r·Σ_{k=0}^{N−1} ‖τ_k − τ_{k−1}‖² to J (τ_{−1} the last applied
  //! tension); 0 gives the paper's cost.
  double weight_tension_rate = 0.0;
  MpcQpSolver solver = MpcQpSolver::rate_limited;
  //! Hot start of the rate-limited solver: the last plan and working set moved by this many
  //! stages (docs/performance.md: the plan's tail is stationary in the horizon frame, so 0 needs
  //! fewer working-set changes than the textbook shift by 1).
  int warm_start_shift = 0;
  qp::Settings qp;
  //! The state the QP starts from: the measurement (none) or the observer's estimate (kalman).
  MpcEstimator estimator = MpcEstimator::none;
  MpcObserverSettings observer;  //!< used with estimator = kalman
  //! The observer's disturbance-wrench estimate d̂ enters every stage of the prediction
  //! (v + Bd·d̂), so a constant push or model error leaves no steady-state error from d. Needs
  //! estimator = kalman.
  bool offset_free = false;
  //! The winches the controller knows (`profile: as_built` on a plant with winches): the applied
  //! tension goes through WinchDriveStage (inertia and friction feedforward, a damper on the
  //! cables' stretch rate) before the winch drives. Absent (default): τ is sent as it is.
  WinchDriveSettings drive;
};

//! Where the applied tension of a step came from (docs/mpc.md, "When the QP fails").
enum class MpcTensionSource {
  qp_solution,        //!< first block of the solved QP
  previous_plan,      //!< QP not solved: the next tension of the last solved plan
  projected_iterate,  //!< QP not solved, no plan left: the solver's iterate, projected
  feasible_iterate,   //!< rate-limited solver stopped at its iteration cap: its feasible iterate
};

std::string_view to_string(MpcTensionSource source);

//! Wall time of the last step, µs: building the QP (model, prediction, H, g) and solving it.
struct MpcStepTiming {
  double build_us = 0.0;
  double solve_us = 0.0;
  //! Horizon stages whose reference data (LTV model, static tensions) this step computed; the
  //! others came from the per-stage cache (1 on consecutive steps; 0 for the paper's MPC).
  int stages_computed = 0;
  //! Tension distributions this step solved for the reference tensions of a nonzero disturbance
  //! wrench (offset-free with `tension_reference: static`; 0 otherwise): a stage re-solves only
  //! when the wrench moved by more than 0.1 % of the platform's weight since it last did.
  int reference_solves = 0;
};

class MpcController final : public Controller {
 public:
  MpcController(std::shared_ptr<const model::RobotModel> model, MpcSettings settings,
                double control_period);
  ~MpcController() override;
  std::string_view name() const override { return "mpc"; }
  double control_period() const override;
  double max_tension_rate() const override;
  const qp::Problem* last_qp_problem() const override { return &last_problem(); }
  const qp::Result* last_qp_result() const override { return &last_result(); }
  //! Start-up tension (see set_previous_tensions), then one warm-up solve of the QP at (t0,
  //! state) so that the first step() is hot-started; its answer is not applied.
  void reset(double t0, const PlatformState& state,
             const trajectory::Trajectory& reference) override;
  void step(double t, const PlatformState& state, const trajectory::Trajectory& reference,
            VectorX& tensions, ControlDiagnostics& diagnostics) override;

  //! The tensions the first rate row is measured against (N, size m). reset() sets them to the
  //! static min-norm distribution at the initial pose; call this after reset() to hand over from
  //! another controller without a jump. Throws cdpr::ArgumentError on a wrong size or non-finite
  //! values. Values outside the limits are accepted (the QP is then infeasible if they are more
  //! than one rate step away; the fallback still applies admissible tensions).
  void set_previous_tensions(const VectorX& tensions);
  //! The tensions the next step's first rate row is measured against (N).
  const VectorX& previous_tensions() const;

  //! The constant external wrench d on the platform that the prediction assumes from the next
  //! step on (world frame, N and N·m at the reference point, the sign of sim disturbances:
  //! M·ẍ + C·ẋ = W·τ + g + d): every stage gets + Bd_k·d, and with `tension_reference: static`
  //! the reference tensions hold it too (W·τ_ref = −(g + d)). Zero after construction (the paper's
  //! MPC); kept by reset(). A known load (feedforward) sets it; with offset_free every step() sets
  //! it to the observer's estimate (so the value last used is what this returns). Throws
  //! cdpr::ArgumentError for non-finite values.
  void set_disturbance_wrench(const Vector6& wrench);
  const Vector6& disturbance_wrench() const;

  //! The canonical QP of the last step, in SI units (variables τ in N, stacked over the horizon):
  //! minimise ½UᵀHU + gᵀU s.t. lb ≤ U ≤ ub (tension limits), lA ≤ A·U ≤ uA (rate rows).
  const qp::Problem& last_problem() const;
  const qp::Result& last_result() const;
  //! The tensions applied at the last step (N).
  const VectorX& last_tensions() const;
  MpcTensionSource last_source() const;
  const MpcStepTiming& last_timing() const;
  //! Cumulative work of the rate-limited solver's reduced factor since construction
  //! (refactorisations, bordered and deleted rows, preconditioned CG iterations).
  const qp::RateLimitedSolver::Stats& rate_solver_stats() const;
  //! J of eq. (15) for a plan U (N·m tensions, N) at the last step's state and reference:
  //! ½UᵀHU + gᵀU + rᵀK_Y·r with r = D·y + F − w. Allocates (diagnostics, not per step).
  double cost(const VectorX& plan) const;
  //! cost() of the last QP answer (meaningful when it solved).
  double last_cost() const;
  const MpcSettings& settings() const;
  //! The state estimator (estimator = kalman), or null; its estimate is what the last QP
  //! started from.
  const MpcObserver* observer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cdpr::control
