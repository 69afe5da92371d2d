// The MPC's prediction error against independent truths: a platform at rest under its static
// tensions (every error 0), the free fall of a body whose CoM is its reference point (explicit
// Euler against the parabola: e_k = ½·g·k·Δt², LTI = LTV), the order of the one-step error
// (O(Δt²): halving Δt divides it by 4, with the Taylor constant ½‖p̈₀‖), a turning move driven
// by inverse-dynamics tensions (the LTV model, linearised along the motion, beats the LTI one
// held at the start), and the nonlinear truth against sim::simulate fed the same tensions.
#include "cdpr/sim/prediction_error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "cdpr/control/pid_plus.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/simulation.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "support/standin.hpp"

namespace cdpr::sim {
namespace {

//! p(t) = p0 + v·t, roll(t) = roll0 + roll_rate·t, pitch = yaw = 0: R = Rx(roll), so
//! ω = roll_rate·e_x (world) and the Euler map T is the identity.
class UniformMotion final : public trajectory::Trajectory {
 public:
  UniformMotion(Vector3 p0, Vector3 velocity, double roll0, double roll_rate)
      : p0_(p0), velocity_(velocity), roll0_(roll0), roll_rate_(roll_rate) {}
  double duration() const override { return 10.0; }
  trajectory::TrajectorySample sample(double t) const override {
    trajectory::TrajectorySample s;
    s.pose << p0_ + velocity_ * t, roll0_ + roll_rate_ * t, 0.0, 0.0;
    s.rotation = rotation_from_rpy(s.pose.tail<3>());
    s.velocity << velocity_, roll_rate_, 0.0, 0.0;
    return s;
  }

 private:
  Vector3 p0_, velocity_;
  double roll0_, roll_rate_;
};

model::PlatformPose pose_of(const trajectory::TrajectorySample& s) {
  return {s.pose.head<3>(), s.rotation};
}

//! The tensions that drive the platform along `reference` (inverse dynamics at the midpoint of
//! each stage), N stages: τ_k = min-norm solution of W·τ = M·ẍ + C·ẋ − g.
VectorX inverse_dynamics_plan(const model::RobotModel& model,
                              const trajectory::Trajectory& reference, double t, double dt,
                              int horizon) {
  const int m = model.num_cables();
  model::CableState cables = model::make_cable_state(model);
  model::DynamicsTerms dynamics;
  tension::TensionDistributor distributor(model);
  VectorX plan(horizon * m), tau(m);
  for (int k = 0; k < horizon; ++k) {
    const trajectory::TrajectorySample s = reference.sample(t + (k + 0.5) * dt);
    model::compute_cable_state(model, pose_of(s), cables);
    model::compute_dynamics(model, pose_of(s), s.velocity, dynamics);
    const Vector6 wrench = dynamics.mass_matrix * s.acceleration +
                           dynamics.coriolis_matrix * s.velocity - dynamics.gravity_wrench;
    const tension::TensionResult r = distributor.solve(cables.wrench_matrix, wrench, tau);
    EXPECT_EQ(r.kind, tension::TensionCase::exact) << "stage " << k;
    plan.segment(k * m, m) = tau;
  }
  return plan;
}

PredictionErrorSettings settings(double dt, int horizon = 20) {
  PredictionErrorSettings s;
  s.horizon = horizon;
  s.time_step = dt;
  s.substeps = 10;
  return s;
}

TEST(PredictionError, AtRestUnderTheStaticTensionsEveryErrorIsZero) {
  const auto robot = test::standin_robot();
  const UniformMotion rest(Vector3(2.0, -1.0, 4.0), Vector3::Zero(), 0.0, 0.0);
  const int n = 20;
  const VectorX plan = inverse_dynamics_plan(*robot, rest, 0.0, 1e-3, n);
  PredictionErrorEvaluator evaluator(*robot, settings(1e-3, n));
  StageErrors lti, ltv;
  evaluator.evaluate(0.0, pose_of(rest.sample(0.0)), TwistVector::Zero(), plan, rest, lti, ltv);
  ASSERT_EQ(lti.translation.size(), n);
  ASSERT_EQ(ltv.rotation.size(), n);
  // W·τ = −g to the distributor's tolerance: a residual acceleration of ~1e-9 m/s² moves the
  // platform by ~1e-13 m in 20 ms.
  EXPECT_LT(lti.translation.maxCoeff(), 1e-11);
  EXPECT_LT(ltv.translation.maxCoeff(), 1e-11);
  EXPECT_LT(lti.rotation.maxCoeff(), 1e-11);
  EXPECT_LT(ltv.rotation.maxCoeff(), 1e-11);
}

TEST(PredictionError, FreeFallIsExplicitEulerAgainstTheParabola) {
  // CoM at the reference point: without tensions the platform falls without turning, and the
  // models' velocity rows (C = 0 at ω = 0) integrate the position by explicit Euler:
  // p_k = p0 + k·Δt·v0 − g·Δt²·k(k−1)/2 against p0 + k·Δt·v0 − g·(k·Δt)²/2, so e_k = ½·g·k·Δt².
  model::RobotDescription d = test::standin_description(0.0, 14000.0);
  d.com_platform.setZero();
  const model::RobotModel robot(d);
  const Vector3 v0(0.3, -0.2, 0.4);
  const UniformMotion line(Vector3(2.0, -1.0, 4.0), v0, 0.0, 0.0);
  const int n = 20;
  const double dt = 2e-3;
  TwistVector twist;
  twist << v0, Vector3::Zero();
  PredictionErrorEvaluator evaluator(robot, settings(dt, n));
  StageErrors lti, ltv;
  evaluator.evaluate(0.0, pose_of(line.sample(0.0)), twist, VectorX::Zero(n * 8), line, lti, ltv);
  for (int k = 1; k <= n; ++k) {
    const double expected = 0.5 * 9.81 * k * dt * dt;
    EXPECT_NEAR(lti.translation[k - 1], expected, 1e-12 + 1e-9 * expected) << "stage " << k;
    EXPECT_NEAR(ltv.translation[k - 1], expected, 1e-12 + 1e-9 * expected) << "stage " << k;
    EXPECT_LT(lti.rotation[k - 1], 1e-12);
    EXPECT_LT(ltv.rotation[k - 1], 1e-12);
  }
}

TEST(PredictionError, FirstStageErrorIsSecondOrderInTheStep) {
  // Both models advance the pose by Δt·(pose rate) from y_0, the truth by its Taylor series:
  // e_1 = ½·Δt²·‖p̈₀‖ + O(Δt³). Stage 0 is the same model for LTI and LTV, so their e_1 agree.
  const auto robot = test::standin_robot(0.0, 1e6);
  const model::PlatformPose pose{Vector3(2.0, -0.5, 4.2),
                                 rotation_from_rpy(Vector3(0.1, -0.05, 0.2))};
  TwistVector twist;
  twist << 0.3, -0.2, 0.1, 0.4, -0.3, 0.5;
  const UniformMotion reference(pose.position_world, twist.head<3>(), 0.2, 0.5);
  const int m = robot->num_cables(), n = 4;
  VectorX tau(m);
  for (int i = 0; i < m; ++i) tau[i] = 2000.0 + 700.0 * i;  // far from equilibrium: p̈ ≠ 0
  VectorX plan(n * m);
  for (int k = 0; k < n; ++k) plan.segment(k * m, m) = tau;

  RigidPlant plant(*robot);
  const Vector6 acceleration = plant.acceleration(pose, twist, tau, Vector6::Zero());
  ASSERT_GT(acceleration.head<3>().norm(), 1.0);

  double previous_trans = 0.0, previous_rot = 0.0;
  for (double dt : {4e-3, 2e-3, 1e-3, 5e-4}) {
    PredictionErrorEvaluator evaluator(*robot, settings(dt, n));
    StageErrors lti, ltv;
    evaluator.evaluate(0.0, pose, twist, plan, reference, lti, ltv);
    EXPECT_EQ(lti.translation[0], ltv.translation[0]);
    EXPECT_EQ(lti.rotation[0], ltv.rotation[0]);
    const double taylor = 0.5 * dt * dt * acceleration.head<3>().norm();
    EXPECT_NEAR(lti.translation[0], taylor, 0.05 * taylor) << "dt = " << dt;
    if (previous_trans > 0.0) {
      EXPECT_NEAR(previous_trans / lti.translation[0], 4.0, 0.25) << "dt = " << dt;
      EXPECT_NEAR(previous_rot / lti.rotation[0], 4.0, 0.25) << "dt = " << dt;
    }
    previous_trans = lti.translation[0];
    previous_rot = lti.rotation[0];
  }
}

TEST(PredictionError, OnATurningMoveTheLtvModelBeatsTheLtiModel) {
  // The stand-in rolls at 1.5 rad/s while it translates at 1 m/s, driven by the tensions
  // that realise that motion. The LTI model keeps W, M and the Euler map of the start; the LTV
  // model takes them along the reference, which the platform follows.
  const auto robot = test::standin_robot(0.0, 1e6);
  const UniformMotion turn(Vector3(2.0, -1.0, 4.5), Vector3(0.0, 0.8, 0.6), -0.3, 1.5);
  const int n = 20;
  const double dt = 1e-3;
  const trajectory::TrajectorySample start = turn.sample(0.0);
  const VectorX plan = inverse_dynamics_plan(*robot, turn, 0.0, dt, n);
  PredictionErrorEvaluator evaluator(*robot, settings(dt, n));
  StageErrors lti, ltv;
  evaluator.evaluate(0.0, pose_of(start), start.velocity, plan, turn, lti, ltv);
  // The truth follows the reference (the plan realises it up to the zero-order hold).
  const trajectory::TrajectorySample end = turn.sample(n * dt);
  EXPECT_LT((evaluator.true_poses().back().position_world - end.pose.head<3>()).norm(), 1e-5);
  EXPECT_LT(ltv.translation[n - 1], 0.2 * lti.translation[n - 1]);
  EXPECT_LT(ltv.rotation[n - 1], 0.2 * lti.rotation[n - 1]);
  EXPECT_GT(lti.translation[n - 1], 1e-6);  // the LTI error is not rounding
}

//! Replays a fixed tension sequence, one block per control step.
class PlanController final : public control::Controller {
 public:
  PlanController(VectorX plan, int cables, double period)
      : plan_(std::move(plan)), cables_(cables), period_(period) {}
  std::string_view name() const override { return "plan"; }
  double control_period() const override { return period_; }
  void reset(double, const control::PlatformState&, const trajectory::Trajectory&) override {}
  void step(double t, const control::PlatformState&, const trajectory::Trajectory&,
            VectorX& tensions, control::ControlDiagnostics&) override {
    const auto k = static_cast<int>(std::llround(t / period_));
    const int blocks = static_cast<int>(plan_.size()) / cables_;
    tensions = plan_.segment(std::min(k, blocks - 1) * cables_, cables_);
  }

 private:
  VectorX plan_;
  int cables_;
  double period_;
};

TEST(PredictionError, TruthIsTheSimulatorFedTheSameTensions) {
  const auto robot = test::standin_robot(0.0, 1e6);
  const UniformMotion turn(Vector3(2.0, -1.0, 4.5), Vector3(0.0, 0.8, 0.6), -0.3, 1.5);
  const int n = 15, m = robot->num_cables();
  const double dt = 1e-3;
  VectorX plan = inverse_dynamics_plan(*robot, turn, 0.0, dt, n);
  for (int i = 0; i < plan.size(); ++i) plan[i] += 300.0 * std::sin(0.7 * i);  // not smooth
  SimulationConfig config;
  config.control_period = dt;
  config.substeps = 10;
  config.duration = n * dt;
  PlanController controller(plan, m, dt);
  const SimulationResult run = simulate(*robot, turn, controller, config);
  ASSERT_EQ(run.record.size(), static_cast<std::size_t>(n + 1));

  PredictionErrorEvaluator evaluator(*robot, settings(dt, n));
  StageErrors lti, ltv;
  const trajectory::TrajectorySample start = turn.sample(0.0);
  evaluator.evaluate(0.0, pose_of(start), TwistVector::Zero(), plan, turn, lti, ltv);
  for (int k = 1; k <= n; ++k) {
    const PoseVector truth = evaluator.true_poses()[static_cast<std::size_t>(k - 1)].to_vector();
    EXPECT_LT((truth - run.record.pose[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff(), 1e-13)
        << "stage " << k;
  }
}

TEST(PredictionError, RefusesBadSettingsAPlanOfTheWrongSizeAndAControllerThatIsNotTheMpc) {
  const auto robot = test::standin_robot();
  EXPECT_THROW(PredictionErrorEvaluator(*robot, settings(1e-3, 0)), ArgumentError);
  EXPECT_THROW(PredictionErrorEvaluator(*robot, settings(0.0, 5)), ArgumentError);
  PredictionErrorEvaluator evaluator(*robot, settings(1e-3, 5));
  const UniformMotion rest(Vector3(2.0, -1.0, 4.0), Vector3::Zero(), 0.0, 0.0);
  StageErrors lti, ltv;
  EXPECT_THROW(evaluator.evaluate(0.0, pose_of(rest.sample(0.0)), TwistVector::Zero(),
                                  VectorX::Zero(4 * 8), rest, lti, ltv),
               ArgumentError);

  const UniformMotion hold(Vector3(2.0, -1.0, 4.0), Vector3::Zero(), 0.0, 0.0);
  PredictionErrorObserver observer(*robot, hold, settings(1e-3, 5), 1);
  EXPECT_THROW(PredictionErrorObserver(*robot, hold, settings(1e-3, 5), 0), ArgumentError);
  const VectorX gain = VectorX::Constant(8, 1e4);
  control::PidPlusController pid(robot, control::PidPlusGains{gain, gain, gain}, 1e-3);
  SimulationConfig config;
  config.duration = 0.01;
  std::vector<TickObserver*> observers{&observer};
  EXPECT_THROW((void)simulate(*robot, hold, pid, config, observers), ArgumentError);
}

}  // namespace
}  // namespace cdpr::sim
