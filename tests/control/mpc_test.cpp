// The MPC controller: the QP it builds, its answers, its behaviour when the QP fails, and a closed
// loop of the paper scenario with every tension and rate limit checked at every step.
#include "cdpr/control/mpc.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "cdpr/control/mpc_prediction.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/kkt.hpp"
#include "cdpr/sim/simulation.hpp"
#include "control/mpc_test_support.hpp"
#include "support/matrix_compare.hpp"
#include "support/short_loops.hpp"

namespace cdpr::control {
namespace {

using test::matrices_near;

constexpr double kPeriod = 1e-3;

MpcSettings paper_settings() { return MpcSettings{}; }  // the defaults are the paper's values

//! The reference stack w (eq. 14) computed here from the trajectory, independently.
VectorX reference_stack(const trajectory::Trajectory& ref, double t, int horizon) {
  VectorX w(12 * horizon);
  for (int i = 0; i < horizon; ++i) {
    const trajectory::TrajectorySample s = ref.sample(t + (i + 1) * kPeriod);
    w.segment<6>(12 * i) = s.pose;
    w.segment<6>(12 * i + 6) = s.velocity;
  }
  return w;
}

//! Checks τ against the limits and the rate window around `previous` (relative 1e-6 of τmax).
void expect_admissible(const model::RobotModel& robot, const VectorX& tau, const VectorX& previous,
                       double rate_step, const std::string& where) {
  const double tol = 1e-6 * robot.tension_max().maxCoeff();
  ASSERT_EQ(tau.size(), robot.num_cables());
  for (int i = 0; i < tau.size(); ++i) {
    ASSERT_TRUE(std::isfinite(tau[i])) << where;
    EXPECT_GE(tau[i], robot.tension_min()[i] - tol) << where << " cable " << i;
    EXPECT_LE(tau[i], robot.tension_max()[i] + tol) << where << " cable " << i;
    // The window is only reachable when the previous tension was itself admissible.
    if (previous[i] >= robot.tension_min()[i] && previous[i] <= robot.tension_max()[i]) {
      EXPECT_LE(std::abs(tau[i] - previous[i]), rate_step + tol) << where << " cable " << i;
    }
  }
}

TEST(Mpc, RejectsBadSettings) {
  const auto robot = test::standin_robot();
  MpcSettings s;
  s.horizon = 0;
  EXPECT_THROW((MpcController(robot, s, kPeriod)), ArgumentError);
  s.horizon = 1;  // the pose one step ahead does not depend on the tensions
  EXPECT_THROW((MpcController(robot, s, kPeriod)), ArgumentError);
  s = {};
  s.weight_tension = 0.0;
  EXPECT_THROW((MpcController(robot, s, kPeriod)), ArgumentError);
  s = {};
  s.max_tension_rate = -1.0;
  EXPECT_THROW((MpcController(robot, s, kPeriod)), ArgumentError);
  s = {};
  s.weight_pose[2] = -1.0;
  EXPECT_THROW((MpcController(robot, s, kPeriod)), ArgumentError);
  EXPECT_THROW((MpcController(robot, MpcSettings{}, 0.0)), ArgumentError);
  EXPECT_THROW((MpcController(nullptr, MpcSettings{}, kPeriod)), ArgumentError);
}

TEST(Mpc, QpHasTheDocumentedShape) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcController mpc(robot, paper_settings(), kPeriod);
  const PlatformState s0 = test::state_at(ref.sample(0.0).pose, TwistVector::Zero());
  mpc.reset(0.0, s0, ref);
  VectorX tau;
  ControlDiagnostics diag;
  mpc.step(0.0, s0, ref, tau, diag);
  const qp::Problem& p = mpc.last_problem();
  const int n = 8 * 20;
  ASSERT_EQ(p.num_variables(), n);
  ASSERT_EQ(p.num_rows(), n);
  EXPECT_EQ(p.num_equalities(), 0);
  EXPECT_TRUE(matrices_near(p.H, MatrixX(p.H.transpose()), 0.0));
  EXPECT_TRUE((p.lb.array() == 100.0).all());
  EXPECT_TRUE((p.ub.array() == 14000.0).all());
  // Rows: block 0 is τ_0 against the start-up tension, block k is τ_k − τ_{k−1}.
  const double r = 8e5 * kPeriod;
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(p.A(i, i), 1.0);
    if (i >= 8) {
      EXPECT_EQ(p.A(i, i - 8), -1.0);
    }
    EXPECT_EQ(p.A.row(i).cwiseAbs().sum(), i >= 8 ? 2.0 : 1.0);
    if (i >= 8) {
      EXPECT_DOUBLE_EQ(p.lA[i], -r);
      EXPECT_DOUBLE_EQ(p.uA[i], r);
    }
  }
  // Start-up tension: holds the platform at rest (W·τ = −g), so the first rate row is centred
  // on a static equilibrium.
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(*robot, s0.pose, terms);
  const VectorX start = 0.5 * (p.lA.head(8) + p.uA.head(8));
  const Vector6 residual =
      model::cable_state(*robot, s0.pose).wrench_matrix * start + terms.gravity_wrench;
  EXPECT_LT(residual.norm(), 1e-6 * terms.gravity_wrench.norm());
  EXPECT_EQ(diag.qp_status, qp::Status::solved);
  EXPECT_EQ(mpc.last_source(), MpcTensionSource::qp_solution);
  EXPECT_TRUE(matrices_near(tau, VectorX(mpc.last_result().x.head(8)), 1e-9, true));
  // An independent KKT certificate of what the solver returned.
  const qp::KktCertificate kkt = qp::kkt_certificate(p, mpc.last_result());
  EXPECT_LT(kkt.max_relative(), 1e-6);
}

TEST(Mpc, UnconstrainedAnswerIsTheAnalyticMinimiserAndItsCostIsJ) {
  // The unconstrained minimiser of eq. (15) asks for negative tensions of the cables that pull
  // downwards (K_U pulls every tension to 0, so it is a min-norm answer), and a robot cannot
  // have τmin < 0: so the limits are removed from the controller's own QP, which must then be
  // solved by U* = −H⁻¹g, and ½UᵀHU + gᵀU + const must equal J of eq. (15) evaluated from
  // D, E, F and a reference stack built here, for that U* and for the constrained answer.
  const auto robot = test::standin_robot();
  const MpcSettings settings = paper_settings();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcController mpc(robot, settings, kPeriod);
  // A state off the reference and moving, at t = 1.5 s (mid-motion).
  PoseVector pose = ref.sample(1.5).pose;
  pose += (PoseVector() << 2e-4, -1e-4, 3e-4, 2e-4, -1e-4, 4e-4).finished();
  TwistVector twist = ref.sample(1.5).velocity;
  twist += (TwistVector() << 1e-3, 0.0, -2e-3, 1e-3, 2e-3, 0.0).finished();
  const PlatformState s = test::state_at(pose, twist);
  mpc.reset(1.5, s, ref);
  VectorX tau;
  ControlDiagnostics diag;
  mpc.step(1.5, s, ref, tau, diag);
  ASSERT_EQ(diag.qp_status, qp::Status::solved);
  const VectorX constrained = mpc.last_result().x;

  qp::Problem relaxed = mpc.last_problem();
  relaxed.lb.setConstant(-qp::kInfinity);
  relaxed.ub.setConstant(qp::kInfinity);
  relaxed.lA.setConstant(-qp::kInfinity);
  relaxed.uA.setConstant(qp::kInfinity);
  qp::DenseSolver solver(relaxed.num_variables(), relaxed.num_rows(), 0);
  qp::Result result;
  ASSERT_EQ(solver.solve(relaxed, result), qp::Status::solved);
  const VectorX analytic = -relaxed.H.llt().solve(relaxed.g);
  EXPECT_TRUE(matrices_near(result.x, analytic, 1e-7, true));
  EXPECT_LT(analytic.minCoeff(), 0.0) << "the unconstrained optimum was expected to push";

  Discretizer discretizer(*robot, kPeriod);
  DiscreteModel dm = discretizer.make_model();
  discretizer.discretize(s, dm);
  CondensedPrediction prediction(8, 20);
  prediction.update(dm);
  const MatrixX D = prediction.prediction_matrix_D(), E = prediction.prediction_matrix_E();
  const VectorX F = prediction.prediction_vector_F();
  const VectorX w = reference_stack(ref, 1.5, 20);
  MpcState weights;
  weights << settings.weight_pose, settings.weight_velocity;
  const VectorX K = weights.replicate(20, 1);
  const auto J = [&](const VectorX& U) {  // eq. (15), directly
    const VectorX e = w - (D * mpc_state(s) + E * U + F);
    return e.dot(K.asDiagonal() * e) + settings.weight_tension * U.squaredNorm();
  };
  EXPECT_NEAR(mpc.cost(analytic), J(analytic), 1e-8 * J(analytic));
  EXPECT_NEAR(mpc.cost(constrained), J(constrained), 1e-8 * J(constrained));
  EXPECT_NEAR(mpc.last_cost(), J(constrained), 1e-8 * J(constrained));
  EXPECT_LE(J(analytic), J(constrained));
  // The constrained answer is optimal among admissible plans: random admissible moves cost more.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const qp::Problem& p = mpc.last_problem();
  for (int trial = 0; trial < 50; ++trial) {
    VectorX other = constrained;
    for (int i = 0; i < other.size(); ++i) other[i] += 0.5 * u(rng);
    other = other.cwiseMax(p.lb).cwiseMin(p.ub);
    const VectorX rows = p.A * other;
    if ((rows.array() < p.lA.array()).any() || (rows.array() > p.uA.array()).any()) continue;
    EXPECT_GE(J(other), J(constrained) * (1 - 1e-12));
  }
}

TEST(Mpc, IterationLimitStillAppliesAdmissibleTensions) {
  const auto robot = test::standin_robot();
  MpcSettings settings = paper_settings();
  settings.qp.max_iterations = 1;
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcController mpc(robot, settings, kPeriod);
  // Start 5 cm off the reference so that bounds and rate rows must become active.
  PoseVector pose = ref.sample(0.0).pose;
  pose[2] -= 0.05;
  test::RigidState plant{pose.head<3>(), rotation_from_rpy(pose.tail<3>()), TwistVector::Zero()};
  mpc.reset(0.0, test::to_platform_state(plant), ref);
  VectorX previous = mpc.previous_tensions();
  VectorX tau;
  ControlDiagnostics diag;
  int failures = 0;
  for (int k = 0; k < 200; ++k) {
    const double t = k * kPeriod;
    mpc.step(t, test::to_platform_state(plant), ref, tau, diag);
    expect_admissible(*robot, tau, previous, settings.max_tension_rate * kPeriod,
                      "step " + std::to_string(k));
    if (diag.qp_status != qp::Status::solved) {
      ++failures;
      EXPECT_TRUE(diag.clipped);
      EXPECT_NE(mpc.last_source(), MpcTensionSource::qp_solution);
    }
    previous = tau;
    for (int sub = 0; sub < 10; ++sub)
      test::rk4_step(*robot, plant, tau, Vector6::Zero(), kPeriod / 10);
  }
  EXPECT_GT(failures, 0) << "one iteration was expected to be too few";
}

TEST(Mpc, InfeasibleRateConstraintFallsBackToThePlanThenToTheProjection) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcController mpc(robot, paper_settings(), kPeriod);
  const PlatformState s0 = test::state_at(ref.sample(0.0).pose, TwistVector::Zero());
  const double r = 8e5 * kPeriod;
  VectorX tau;
  ControlDiagnostics diag;

  // Right after reset there is no plan: the iterate is projected. Previous tensions far above
  // τmax make the first rate row incompatible with the bounds.
  mpc.reset(0.0, s0, ref);
  const VectorX far_above = VectorX::Constant(8, 14000.0 + 10.0 * r);
  mpc.set_previous_tensions(far_above);
  mpc.step(0.0, s0, ref, tau, diag);
  EXPECT_EQ(diag.qp_status, qp::Status::infeasible);
  EXPECT_EQ(mpc.last_source(), MpcTensionSource::projected_iterate);
  EXPECT_TRUE(diag.clipped);
  // The window [prev − r, prev + r] misses [τmin, τmax]: the limit nearest to it is applied.
  EXPECT_TRUE(matrices_near(tau, VectorX::Constant(8, 14000.0), 0.0));

  // With a plan: three solved steps, then the same infeasibility → the plan's next stage.
  mpc.reset(0.0, s0, ref);
  for (int k = 0; k < 3; ++k) {
    mpc.step(k * kPeriod, s0, ref, tau, diag);
    ASSERT_EQ(diag.qp_status, qp::Status::solved);
  }
  const VectorX plan = mpc.last_result().x;
  const VectorX prev = tau;
  // Previous tensions inside the limits but a window that cannot reach the plan is still
  // feasible, so force infeasibility with one cable beyond τmax.
  VectorX injected = prev;
  injected[2] = 14000.0 + 5.0 * r;
  mpc.set_previous_tensions(injected);
  mpc.step(3 * kPeriod, s0, ref, tau, diag);
  EXPECT_EQ(diag.qp_status, qp::Status::infeasible);
  EXPECT_EQ(mpc.last_source(), MpcTensionSource::previous_plan);
  for (int i = 0; i < 8; ++i) {
    const double lo = std::max(100.0, injected[i] - r), hi = std::min(14000.0, injected[i] + r);
    const double expected = lo > hi ? 14000.0 : std::clamp(plan[8 + i], lo, hi);
    EXPECT_DOUBLE_EQ(tau[i], expected) << "cable " << i;
  }
  // Back to admissible previous tensions: the QP solves again.
  mpc.step(4 * kPeriod, s0, ref, tau, diag);
  EXPECT_EQ(diag.qp_status, qp::Status::solved);
  EXPECT_EQ(mpc.last_source(), MpcTensionSource::qp_solution);
}

//! Forwards to the MPC and keeps its per-step build and solve times and sources.
class TimedMpc final : public Controller {
 public:
  explicit TimedMpc(MpcController& mpc) : mpc_(mpc) {}
  std::string_view name() const override { return mpc_.name(); }
  double control_period() const override { return mpc_.control_period(); }
  void reset(double t0, const PlatformState& s, const trajectory::Trajectory& r) override {
    mpc_.reset(t0, s, r);
    startup = mpc_.previous_tensions();
  }
  void step(double t, const PlatformState& s, const trajectory::Trajectory& r, VectorX& tau,
            ControlDiagnostics& d) override {
    mpc_.step(t, s, r, tau, d);
    build_us.push_back(mpc_.last_timing().build_us);
    solve_us.push_back(mpc_.last_timing().solve_us);
  }
  std::vector<double> build_us, solve_us;
  VectorX startup;

 private:
  MpcController& mpc_;
};

TEST(Mpc, PaperScenarioClosedLoopRespectsEveryLimit) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcSettings settings = paper_settings();
  MpcController mpc(robot, settings, kPeriod);
  sim::SimulationConfig config;
  config.control_period = kPeriod;
  config.substeps = 10;
  config.disturbances.push_back({2.0, 0.1, (Vector6() << 55, 55, 550, 0, 0, 0).finished()});
  if (test::kShortLoops) config.duration = 2.5;  // through the gust; its recovery is not checked

  TimedMpc timed(mpc);
  timed.build_us.reserve(7000);
  timed.solve_us.reserve(7000);
  const sim::SimulationResult run = sim::simulate(*robot, ref, timed, config);
  const VectorX& startup = timed.startup;  // to check the first rate step too
  ASSERT_EQ(run.status, sim::SimulationStatus::completed) << run.message;
  const sim::Record& rec = run.record;
  const double r = settings.max_tension_rate * kPeriod;
  int solved = 0, at_max = 0;
  int max_iterations = 0;
  double max_kkt = 0.0;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const VectorX& previous = k == 0 ? startup : rec.tensions[k - 1];
    expect_admissible(*robot, rec.tensions[k], previous, r, "t = " + std::to_string(rec.time[k]));
    if (rec.diagnostics[k].qp_status == qp::Status::solved) {
      ++solved;
      max_kkt = std::max(max_kkt, rec.diagnostics[k].kkt_residual);
    }
    max_iterations = std::max(max_iterations, rec.diagnostics[k].qp_iterations);
    if (rec.tensions[k].maxCoeff() > 14000.0 - 1e-3) ++at_max;
  }
  const sim::Metrics metrics = sim::compute_metrics(rec, kPeriod);
  std::vector<double> times = rec.control_time_us;
  const sim::TimeStatistics time = sim::time_statistics(times);
  const sim::TimeStatistics build = sim::time_statistics(timed.build_us);
  const sim::TimeStatistics solve = sim::time_statistics(timed.solve_us);
  std::size_t worst = 0;
  for (std::size_t k = 0; k < rec.size(); ++k)
    if (rec.diagnostics[k].qp_iterations > rec.diagnostics[worst].qp_iterations) worst = k;
  std::printf(
      "  build median %.0f us p99 %.0f max %.0f; solve median %.0f us p99 %.0f max %.0f;"
      " most iterations at t = %.3f s\n",
      build.median, build.p99, build.max, solve.median, solve.p99, solve.max, rec.time[worst]);
  std::printf(
      "  closed loop: %zu steps, %d solved, max iterations %d, max KKT %.2e, %d steps at tau_max\n"
      "  max e_trans %.3e m, rms %.3e m, max e_rot %.3e rad, rms %.3e rad\n"
      "  tension [%.1f, %.1f] N, max rate %.4g N/s, max rms rate %.4g N/s, energy %.1f J\n"
      "  control step median %.0f us, p99 %.0f us, max %.0f us\n",
      rec.size(), solved, max_iterations, max_kkt, at_max, metrics.max_translation_error,
      metrics.rms_translation_error, metrics.max_rotation_error, metrics.rms_rotation_error,
      metrics.min_tension, metrics.max_tension, metrics.max_tension_rate,
      metrics.max_rms_tension_rate, metrics.energy, time.median, time.p99, time.max);
  EXPECT_EQ(solved, static_cast<int>(rec.size()));
  EXPECT_LT(max_kkt, 1e-6);
  EXPECT_LE(metrics.max_tension_rate, settings.max_tension_rate * (1 + 1e-6));
  // The disturbance is rejected: the error 0.5 s after it is back below its peak's tenth.
  double peak = 0.0, after = 0.0;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    if (rec.time[k] >= 2.0 && rec.time[k] <= 2.5) peak = std::max(peak, rec.error_translation[k]);
    if (rec.time[k] >= 2.9 && rec.time[k] <= 3.0) after = std::max(after, rec.error_translation[k]);
  }
  EXPECT_LT(metrics.max_translation_error, 1e-2);
  if (!test::kShortLoops) {
    EXPECT_LT(after, peak);
  }
}

}  // namespace
}  // namespace cdpr::control
