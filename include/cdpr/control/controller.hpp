#pragma once
//! One interface for every controller (PID+, sliding mode, MPC). The simulator calls reset()
//! once, then step() every control period; step() allocates nothing and always returns finite
//! tensions inside [τmin, τmax] (a controller that cannot must clip and say so in diagnostics).
#include <string_view>

#include "cdpr/model/pose.hpp"
#include "cdpr/qp/problem.hpp"
#include "cdpr/qp/result.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

namespace cdpr::control {

//! The measured platform state: exact in the ideal loop; with a `plant`, what the sensing stage
//! (sim/sensor.hpp) makes of the true state.
struct PlatformState {
  model::PlatformPose pose;                     //!< position and rotation
  PoseVector pose_vector = PoseVector::Zero();  //!< the same pose as [x y z roll pitch yaw]
  TwistVector twist = TwistVector::Zero();      //!< [ṗ; ω_world]
  //! Winch encoders, when the plant has winches (else empty): the change of each cable's
  //! paid-out length since the start of the run (m, + = paid out) and its rate (m/s). A
  //! controller that works in cable space homes them on its own model's lengths at reset().
  VectorX cable_length_changes;
  VectorX cable_length_change_rates;
};

PlatformState make_state(const model::PlatformPose& pose, const TwistVector& twist);

//! What a step did, for the time series. Fields a controller does not use stay at their defaults.
struct ControlDiagnostics {
  tension::TensionCase tension_case = tension::TensionCase::exact;  //!< PID+, SMC
  double wrench_error_norm = 0.0;                 //!< PID+, SMC: ‖Wτ − f‖_P
  qp::Status qp_status = qp::Status::not_solved;  //!< the QP behind τ
  int qp_iterations = 0;
  double kkt_residual = 0.0;  //!< max relative KKT residual of that QP
  bool clipped = false;       //!< τ was clipped into the limits by the safety net
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string_view name() const = 0;
  //! The control period the controller was designed for (s); simulate() refuses another one.
  virtual double control_period() const = 0;
  //! The cap the controller puts on every |τ̇_i| (N/s), or 0 when it has none (PID+, SMC): what
  //! the run's `rate_limited_steps` counts against.
  virtual double max_tension_rate() const { return 0.0; }

  //! Called once before the loop, at time t0 with the initial state. Sizes all workspaces.
  virtual void reset(double t0, const PlatformState& state,
                     const trajectory::Trajectory& reference) = 0;

  //! Tensions (size m, N) to hold over [t, t + control_period).
  virtual void step(double t, const PlatformState& state, const trajectory::Trajectory& reference,
                    VectorX& tensions, ControlDiagnostics& diagnostics) = 0;

  //! The QP the last step solved, for controllers that solve one per step (the MPC); null for
  //! the others. Valid until the next step.
  virtual const qp::Problem* last_qp_problem() const { return nullptr; }
  virtual const qp::Result* last_qp_result() const { return nullptr; }
};

//! Safety net every controller applies last: NaN → τmin, then clip into [τmin, τmax].
//! Returns true if anything changed.
bool clip_tensions(const model::RobotModel& model, VectorX& tensions);

//! The last part of every wrench-based controller (PID+, SMC): the tension distribution of the
//! wrench f at the pose whose wrench matrix is W, its diagnostics, then the safety net.
void distribute_wrench(const model::RobotModel& model, tension::TensionDistributor& distributor,
                       const Matrix6X& wrench_matrix, const Vector6& wrench, VectorX& tensions,
                       ControlDiagnostics& diagnostics);

}  // namespace cdpr::control
