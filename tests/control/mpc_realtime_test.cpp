// The MPC with its default QP solver (qp::RateLimitedSolver, hot-started) against the dense
// Goldfarb–Idnani solver on the same QPs, over the paper scenario closed loop and two where
// limits bind (the paper's gust ×10 for 0.2 s, and scenarios/paper_disturbance_strong.yaml's
// 8 kN along +x for 0.2 s): every checked step's applied tension equals
// the dense answer, every step is KKT-certified, and the closed-loop metrics agree with a run
// that uses the dense solver at a tight tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "cdpr/control/mpc.hpp"
#include "cdpr/qp/dense_solver.hpp"
#include "cdpr/qp/kkt.hpp"
#include "cdpr/qp/rate_limited_solver.hpp"
#include "cdpr/sim/simulation.hpp"
#include "control/mpc_test_support.hpp"

namespace cdpr::control {
namespace {

constexpr double kPeriod = 1e-3;

//! Forwards to the MPC; on the checked steps solves the step's canonical QP with the dense
//! solver and records the largest difference of the applied first block.
class CheckedMpc final : public Controller {
 public:
  CheckedMpc(MpcController& mpc, double check_from, double check_to)
      : mpc_(mpc), from_(check_from), to_(check_to), dense_(160, 160, 0) {}
  std::string_view name() const override { return mpc_.name(); }
  double control_period() const override { return mpc_.control_period(); }
  void reset(double t0, const PlatformState& s, const trajectory::Trajectory& r) override {
    mpc_.reset(t0, s, r);
    step_ = 0;
  }
  void step(double t, const PlatformState& s, const trajectory::Trajectory& r, VectorX& tau,
            ControlDiagnostics& d) override {
    mpc_.step(t, s, r, tau, d);
    max_kkt = std::max(max_kkt, d.kkt_residual);
    if (d.qp_status != qp::Status::solved) ++unsolved;
    max_iterations = std::max(max_iterations, d.qp_iterations);
    const bool check = (t >= from_ && t <= to_) || step_ % 25 == 0;
    ++step_;
    if (!check) return;
    ++checked;
    const qp::Problem& p = mpc_.last_problem();
    if (!qp::RateLimitedSolver::has_rate_structure(p, 8)) structure_ok = false;
    dense_.solve(p, reference_);
    if (reference_.status != qp::Status::solved) {
      ++dense_failures;
      return;
    }
    const double scale = std::max(1.0, reference_.x.head(8).lpNorm<Eigen::Infinity>());
    max_tau_difference = std::max(max_tau_difference,
                                  (tau - reference_.x.head(8)).lpNorm<Eigen::Infinity>() / scale);
    // The certificate of the MPC's answer, recomputed from its canonical problem.
    max_recomputed_kkt =
        std::max(max_recomputed_kkt, qp::kkt_certificate(p, mpc_.last_result()).max_relative());
  }

  double max_tau_difference = 0.0, max_kkt = 0.0, max_recomputed_kkt = 0.0;
  int checked = 0, unsolved = 0, dense_failures = 0, max_iterations = 0;
  bool structure_ok = true;

 private:
  MpcController& mpc_;
  double from_, to_;
  qp::DenseSolver dense_;
  qp::Result reference_;
  int step_ = 0;
};

const Vector6 kPaperGust = (Vector6() << 55, 55, 550, 0, 0, 0).finished();

sim::SimulationConfig scenario(const Vector6& gust, double gust_duration) {
  sim::SimulationConfig config;
  config.control_period = kPeriod;
  config.substeps = 10;
  config.disturbances.push_back({2.0, gust_duration, gust});
  return config;
}

void expect_close(double a, double b, double relative, const char* what) {
  EXPECT_LE(std::abs(a - b), relative * std::max(std::abs(a), std::abs(b)))
      << what << ": " << a << " vs " << b;
}

void run_and_compare(const Vector6& gust, double gust_duration, double duration) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  sim::SimulationConfig config = scenario(gust, gust_duration);
  config.duration = duration;

  MpcController fast(robot, MpcSettings{}, kPeriod);
  CheckedMpc checked(fast, 1.99, 2.0 + gust_duration + 0.3);
  const sim::SimulationResult run = sim::simulate(*robot, ref, checked, config);
  ASSERT_EQ(run.status, sim::SimulationStatus::completed) << run.message;
  EXPECT_TRUE(checked.structure_ok);
  EXPECT_EQ(checked.unsolved, 0);
  EXPECT_EQ(checked.dense_failures, 0);
  EXPECT_GT(checked.checked, 300);
  EXPECT_LT(checked.max_tau_difference, 1e-6);
  EXPECT_LT(checked.max_kkt, 1e-6);
  EXPECT_LT(checked.max_recomputed_kkt, 1e-6);

  // The reference closed loop: the dense solver, tight tolerance.
  MpcSettings tight;
  tight.solver = MpcQpSolver::dense;
  tight.qp.feasibility_tolerance = 1e-12;
  MpcController dense(robot, tight, kPeriod);
  const sim::SimulationResult reference = sim::simulate(*robot, ref, dense, config);
  ASSERT_EQ(reference.status, sim::SimulationStatus::completed) << reference.message;

  const sim::Metrics a = sim::compute_metrics(run.record, kPeriod);
  const sim::Metrics b = sim::compute_metrics(reference.record, kPeriod);
  std::printf(
      "gust |f| %.0f N: %d checked steps, max |dtau|/tau %.2e, max KKT %.2e, max iterations %d; "
      "e_trans max %.4e / %.4e m, rms %.4e / %.4e; energy %.6g / %.6g J\n",
      gust.head<3>().norm(), checked.checked, checked.max_tau_difference, checked.max_kkt,
      checked.max_iterations, a.max_translation_error, b.max_translation_error,
      a.rms_translation_error, b.rms_translation_error, a.energy, b.energy);
  expect_close(a.max_translation_error, b.max_translation_error, 1e-3, "max e_trans");
  expect_close(a.rms_translation_error, b.rms_translation_error, 1e-3, "rms e_trans");
  expect_close(a.max_rotation_error, b.max_rotation_error, 1e-3, "max e_rot");
  expect_close(a.rms_rotation_error, b.rms_rotation_error, 1e-3, "rms e_rot");
  expect_close(a.max_tension, b.max_tension, 1e-3, "max tension");
  expect_close(a.min_tension, b.min_tension, 1e-3, "min tension");
  expect_close(a.max_tension_rate, b.max_tension_rate, 1e-3, "max tension rate");
  expect_close(a.energy, b.energy, 1e-3, "energy");
}

TEST(MpcRealtime, PaperScenarioMatchesTheDenseSolver) { run_and_compare(kPaperGust, 0.1, 3.0); }

TEST(MpcRealtime, StrongGustWhereLimitsBindMatchesTheDenseSolver) {
  run_and_compare(10.0 * kPaperGust, 0.2, 3.0);
}

TEST(MpcRealtime, CommittedStrongScenarioMatchesTheDenseSolver) {
  run_and_compare((Vector6() << 8000, 0, 0, 0, 0, 0).finished(), 0.2, 3.0);
}

TEST(MpcRealtime, FirstStepAfterResetIsHotStarted) {
  // reset() solves the initial QP once (set-up), so the first step at the same state changes
  // no constraint of the working set; without the warm-up a cold start changes about 22.
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  const trajectory::TrajectorySample start = ref.sample(0.0);
  const PlatformState state = test::state_at(start.pose, start.velocity);
  for (MpcQpSolver solver : {MpcQpSolver::rate_limited, MpcQpSolver::dense}) {
    MpcSettings settings;
    settings.solver = solver;
    MpcController mpc(robot, settings, kPeriod);
    mpc.reset(0.0, state, ref);
    ASSERT_EQ(mpc.last_result().status, qp::Status::solved);
    const VectorX warm_up = mpc.last_result().x;
    VectorX tau(8);
    ControlDiagnostics d;
    mpc.step(0.0, state, ref, tau, d);
    EXPECT_EQ(d.qp_status, qp::Status::solved);
    // (The dual dense solver re-adds its working set from the guess; its count is not 0.)
    if (solver == MpcQpSolver::rate_limited) {
      EXPECT_EQ(d.qp_iterations, 0);
    }
    EXPECT_LT((mpc.last_result().x - warm_up).lpNorm<Eigen::Infinity>(), 1e-6 * 1e4);
  }
}

}  // namespace
}  // namespace cdpr::control
