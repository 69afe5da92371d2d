// The MPC variants beyond the paper (docs/mpc.md): the LTV prediction (`model: ltv`), a disturbance
// wrench in the prediction, `tension_reference: static` and `weight_tension_rate`. Every QP term is
// checked against the explicit construction: stage models by the linearisation rule, the
// stage-by-stage recursion y_{k+1} = A_k·y_k + B_k·τ_k + v_k + Δt·[0; M⁻¹·d], E from explicit
// products of A's, the cost J summed term by term, and the QP answer against its KKT conditions.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "cdpr/control/mpc.hpp"
#include "cdpr/control/mpc_prediction.hpp"
#include "cdpr/control/mpc_time_varying_prediction.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/qp/kkt.hpp"
#include "cdpr/sim/simulation.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "control/mpc_test_support.hpp"
#include "sim/paper_setup.hpp"
#include "support/matrix_compare.hpp"
#include "support/short_loops.hpp"

namespace cdpr::control {
namespace {

using test::matrices_near;

constexpr double kPeriod = 1e-3;
constexpr int kHorizon = 20;
constexpr int kCables = 8;

//! The paper's line with a turn of the platform on the way: the LTV stages then differ in pose,
//! orientation (so in W, M, C and the Euler-rate map) and twist.
trajectory::LineTrajectory turning_reference() {
  trajectory::LineTrajectoryConfig c = test::paper_trajectory();
  c.goal << 2.3, 0.0, 4.5, 0.05, -0.04, 0.12;
  return trajectory::LineTrajectory(c);
}

//! A measured state off the reference at t and moving differently.
PlatformState perturbed_state(const trajectory::Trajectory& ref, double t) {
  PoseVector pose = ref.sample(t).pose;
  pose += (PoseVector() << 2e-4, -1e-4, 3e-4, 2e-4, -1e-4, 4e-4).finished();
  TwistVector twist = ref.sample(t).velocity;
  twist += (TwistVector() << 1e-3, 0.0, -2e-3, 1e-3, 2e-3, 0.0).finished();
  return test::state_at(pose, twist);
}

//! Stage models by the LTV rule, each from its own Discretizer call.
std::vector<DiscreteModel> rule_models(const model::RobotModel& robot,
                                       const trajectory::Trajectory& ref, double t,
                                       const PlatformState& state, int horizon, bool ltv) {
  Discretizer discretizer(robot, kPeriod);
  std::vector<DiscreteModel> models;
  for (int k = 0; k < horizon; ++k) {
    DiscreteModel dm = discretizer.make_model();
    discretizer.discretize(k == 0 || !ltv ? state : reference_state(ref.sample(t + k * kPeriod)),
                           dm);
    models.push_back(dm);
  }
  return models;
}

//! Δt·[0; M⁻¹·d] at a stage's state: how a constant wrench d moves y in one step (eq. 1 with
//! W·τ + g + d on the right, explicit Euler as eqs. 10–13).
MpcState disturbance_increment(const model::RobotModel& robot, const PlatformState& at,
                               const Vector6& d) {
  model::DynamicsTerms terms;
  model::compute_dynamics(robot, at.pose, at.twist, terms);
  MpcState out = MpcState::Zero();
  out.tail<6>() = kPeriod * terms.mass_matrix.fullPivLu().solve(d);
  return out;
}

//! Y = [y_1; …; y_N] by the stage-by-stage recursion.
VectorX recursion(const std::vector<DiscreteModel>& models, const std::vector<MpcState>& pushes,
                  const MpcState& y0, const VectorX& U) {
  const int m = static_cast<int>(models[0].B.cols());
  VectorX Y(12 * static_cast<int>(models.size()));
  MpcState y = y0;
  for (std::size_t k = 0; k < models.size(); ++k) {
    const int i = static_cast<int>(k);
    y = (models[k].A * y + models[k].B * U.segment(i * m, m) + models[k].v + pushes[k]).eval();
    Y.segment<12>(12 * i) = y;
  }
  return Y;
}

//! E(i, j) = A_i·A_{i−1}⋯A_{j+1}·B_j by explicit products (O(N³), nothing shared with the code).
MatrixX explicit_E(const std::vector<DiscreteModel>& models) {
  const int n = static_cast<int>(models.size()), m = static_cast<int>(models[0].B.cols());
  MatrixX E = MatrixX::Zero(12 * n, m * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j) {
      MatrixX block = models[static_cast<std::size_t>(j)].B;
      for (int k = j + 1; k <= i; ++k) block = models[static_cast<std::size_t>(k)].A * block;
      E.block(12 * i, m * j, 12, m) = block;
    }
  return E;
}

//! The reference stack w (eq. 14), as the MPC defines it (small angles: no unwrapping needed).
VectorX reference_stack(const trajectory::Trajectory& ref, double t, int horizon) {
  VectorX w(12 * horizon);
  for (int i = 0; i < horizon; ++i) {
    const trajectory::TrajectorySample s = ref.sample(t + (i + 1) * kPeriod);
    w.segment<6>(12 * i) = s.pose;
    w.segment<6>(12 * i + 6) = s.velocity;
  }
  return w;
}

//! τ_ref,k (N·m stacked): the static min-norm tensions within the limits that hold the reference
//! pose of t + (k+1)·Δt against g + d (one distribution solve per stage, from scratch).
VectorX reference_tensions(const model::RobotModel& robot, const trajectory::Trajectory& ref,
                           double t, int horizon, const Vector6& d) {
  const int m = robot.num_cables();
  tension::TensionDistributor distributor(robot);
  VectorX out(m * horizon), tau(m);
  for (int k = 0; k < horizon; ++k) {
    const model::PlatformPose pose =
        model::PlatformPose::from_vector(ref.sample(t + (k + 1) * kPeriod).pose);
    const model::CableState cables = model::cable_state(robot, pose);
    model::DynamicsTerms terms;
    model::compute_mass_and_gravity(robot, pose, terms);
    const Vector6 held = -terms.gravity_wrench - d;
    const tension::TensionResult r = distributor.solve(cables.wrench_matrix, held, tau);
    EXPECT_EQ(r.kind, tension::TensionCase::exact);
    out.segment(k * m, m) = tau;
    // What makes it the right reference: it holds the platform there against g and d.
    EXPECT_TRUE(matrices_near(cables.wrench_matrix * out.segment(k * m, m),
                              -terms.gravity_wrench - d, 1e-8, true));
  }
  return out;
}

//! The whole QP of one step built explicitly, and J(U) summed term by term.
struct ExplicitQp {
  MatrixX H;
  VectorX g;
  std::function<double(const VectorX&)> J;
};

ExplicitQp explicit_qp(const model::RobotModel& robot, const MpcSettings& settings,
                       const trajectory::Trajectory& ref, double t, const PlatformState& state,
                       const Vector6& d, const VectorX& previous) {
  const int N = settings.horizon, m = robot.num_cables(), n = N * m;
  const bool ltv = settings.prediction_model == MpcPredictionModel::ltv;
  const std::vector<DiscreteModel> models = rule_models(robot, ref, t, state, N, ltv);
  std::vector<MpcState> pushes;
  for (int k = 0; k < N; ++k)
    pushes.push_back(disturbance_increment(
        robot, k == 0 || !ltv ? state : reference_state(ref.sample(t + k * kPeriod)), d));
  const MpcState y0 = mpc_state(state);
  const VectorX w = reference_stack(ref, t, N);
  MpcState weights;
  weights << settings.weight_pose, settings.weight_velocity;
  const VectorX K = weights.replicate(N, 1);
  const VectorX tau_ref = settings.tension_reference == MpcTensionReference::static_pose
                              ? reference_tensions(robot, ref, t, N, d)
                              : VectorX::Zero(n);
  MatrixX Dr = MatrixX::Identity(n, n);  // first differences, τ_{−1} moved to the right side
  for (int i = m; i < n; ++i) Dr(i, i - m) = -1.0;
  VectorX shifted = VectorX::Zero(n);
  shifted.head(m) = previous;
  const MatrixX E = explicit_E(models);
  const VectorX free = recursion(models, pushes, y0, VectorX::Zero(n));
  const double ku = settings.weight_tension, wr = settings.weight_tension_rate;
  ExplicitQp qp;
  qp.H = 2.0 * (E.transpose() * K.asDiagonal() * E + ku * MatrixX::Identity(n, n) +
                wr * Dr.transpose() * Dr);
  qp.g = 2.0 * (E.transpose() * K.asDiagonal() * (free - w) - ku * tau_ref -
                wr * Dr.transpose() * shifted);
  qp.J = [=](const VectorX& U) {
    const VectorX e = recursion(models, pushes, y0, U) - w;
    return e.dot(K.asDiagonal() * e) + ku * (U - tau_ref).squaredNorm() +
           wr * (Dr * U - shifted).squaredNorm();
  };
  return qp;
}

//! One step of a fresh controller at (t, state) after reset there; returns the tension the step's
//! first rate row was measured against.
VectorX step_once(MpcController& mpc, const trajectory::Trajectory& ref, double t,
                  const PlatformState& state, const Vector6& d = Vector6::Zero()) {
  mpc.reset(t, state, ref);
  mpc.set_disturbance_wrench(d);
  const VectorX previous = mpc.previous_tensions();
  VectorX tau;
  ControlDiagnostics diag;
  mpc.step(t, state, ref, tau, diag);
  EXPECT_EQ(diag.qp_status, qp::Status::solved);
  return previous;
}

//! The controller's QP equals the explicit one, its cost() is J, and its answer meets the KKT
//! conditions of the explicit QP.
void expect_qp_is_explicit(const MpcController& mpc, const ExplicitQp& truth) {
  const qp::Problem& p = mpc.last_problem();
  const double h_scale = truth.H.cwiseAbs().maxCoeff(), g_scale = truth.g.cwiseAbs().maxCoeff();
  EXPECT_TRUE(matrices_near(p.H, truth.H, 1e-9 * h_scale));
  EXPECT_TRUE(matrices_near(p.g, truth.g, 1e-9 * g_scale));
  EXPECT_EQ(p.H, p.H.transpose());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-300.0, 300.0);
  for (int trial = 0; trial < 5; ++trial) {
    VectorX U = mpc.last_result().x;
    for (int i = 0; i < U.size(); ++i) U[i] += u(rng);
    const double J = truth.J(U);
    EXPECT_NEAR(mpc.cost(U), J, 1e-8 * std::abs(J) + 1e-9 * 0.5 * std::abs(U.dot(p.H * U)));
  }
  qp::Problem explicit_problem = p;
  explicit_problem.H = truth.H;
  explicit_problem.g = truth.g;
  const qp::KktCertificate kkt = qp::kkt_certificate(explicit_problem, mpc.last_result());
  EXPECT_LT(kkt.max_relative(), 1e-6);
}

TEST(MpcVariants, TimeVaryingCondensingEqualsTheStageRecursion) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref = turning_reference();
  const double t = 2.2;
  const PlatformState state = perturbed_state(ref, t);
  const std::vector<DiscreteModel> models = rule_models(*robot, ref, t, state, kHorizon, true);
  std::vector<const DiscreteModel*> stages;
  for (const DiscreteModel& dm : models) stages.push_back(&dm);
  TimeVaryingPrediction prediction(kCables, kHorizon);
  prediction.update(stages.data());

  const Vector6 d = (Vector6() << 300.0, -200.0, 800.0, 50.0, -80.0, 120.0).finished();
  std::vector<MpcState> pushes;
  for (int k = 0; k < kHorizon; ++k)
    pushes.push_back(disturbance_increment(
        *robot, k == 0 ? state : reference_state(ref.sample(t + k * kPeriod)), d));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(100.0, 14000.0);
  VectorX U(kCables * kHorizon);
  for (int i = 0; i < U.size(); ++i) U[i] = u(rng);
  const VectorX truth = recursion(models, pushes, mpc_state(state), U);
  VectorX free(12 * kHorizon), forced(12 * kHorizon);
  prediction.free_response(mpc_state(state), d, free);
  prediction.forced_response(U, forced);
  EXPECT_TRUE(matrices_near(free + forced, truth, 1e-11, true));
  const MatrixX E = explicit_E(models);
  EXPECT_TRUE(matrices_near(prediction.prediction_matrix_E(), E, 1e-14 * E.cwiseAbs().maxCoeff()));
  EXPECT_TRUE(matrices_near(E * U, forced, 1e-11, true));

  MpcState weights;
  weights << Vector6::Constant(6e9), Vector6::Constant(1e-2);
  const VectorX K = weights.replicate(kHorizon, 1);
  MatrixX H(kCables * kHorizon, kCables * kHorizon);
  VectorX g(kCables * kHorizon);
  VectorX residual = free;
  for (int i = 0; i < residual.size(); ++i) residual[i] -= 1e-3 * std::sin(i);
  prediction.hessian(weights, 2e-5, H);
  prediction.gradient(weights, residual, g);
  const MatrixX H_truth = 2.0 * (E.transpose() * K.asDiagonal() * E +
                                 2e-5 * MatrixX::Identity(kCables * kHorizon, kCables * kHorizon));
  const VectorX g_truth = 2.0 * E.transpose() * K.asDiagonal() * residual;
  EXPECT_TRUE(matrices_near(H, H_truth, 1e-10 * H_truth.cwiseAbs().maxCoeff()));
  EXPECT_EQ(H, H.transpose());
  EXPECT_TRUE(matrices_near(g, g_truth, 1e-10 * g_truth.cwiseAbs().maxCoeff()));
}

TEST(MpcVariants, TimeVaryingCondensingWithEqualStagesIsTheLtiCondensing) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref = turning_reference();
  const PlatformState state = perturbed_state(ref, 1.0);
  Discretizer discretizer(*robot, kPeriod);
  DiscreteModel dm = discretizer.make_model();
  discretizer.discretize(state, dm);
  const std::vector<const DiscreteModel*> stages(kHorizon, &dm);
  TimeVaryingPrediction varying(kCables, kHorizon);
  varying.update(stages.data());
  CondensedPrediction lti(kCables, kHorizon);
  lti.update(dm);
  MpcState weights;
  weights << Vector6::Constant(6e9), Vector6::Constant(1e-2);
  const int n = kCables * kHorizon;
  MatrixX H1(n, n), H2(n, n);
  VectorX g1(n), g2(n), free1(12 * kHorizon), free2(12 * kHorizon);
  varying.free_response(mpc_state(state), Vector6::Zero(), free1);
  lti.free_response(mpc_state(state), free2);
  EXPECT_TRUE(matrices_near(free1, free2, 1e-13, true));
  varying.hessian(weights, 2e-5, H1);
  lti.hessian(weights, 2e-5, H2);
  varying.gradient(weights, free2, g1);
  lti.gradient(weights, free2, g2);
  EXPECT_TRUE(matrices_near(H1, H2, 1e-12 * H2.cwiseAbs().maxCoeff()));
  EXPECT_TRUE(matrices_near(g1, g2, 1e-12 * g2.cwiseAbs().maxCoeff()));
  EXPECT_THROW(TimeVaryingPrediction(0, 5), ArgumentError);
  const std::vector<const DiscreteModel*> missing(kHorizon, nullptr);
  EXPECT_THROW(varying.update(missing.data()), ArgumentError);
  DiscreteModel unstructured = dm;  // the products rely on A = [I, *; 0, *], B = [0; *]
  unstructured.A(7, 1) = 1e-3;
  const std::vector<const DiscreteModel*> wrong(kHorizon, &unstructured);
  EXPECT_THROW(varying.update(wrong.data()), ArgumentError);
}

TEST(MpcVariants, LtvQpIsTheExplicitOneOnAMovingTurningReference) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref = turning_reference();
  MpcSettings settings;
  settings.prediction_model = MpcPredictionModel::ltv;
  for (const double t : {0.7, 2.2}) {
    SCOPED_TRACE(t);
    MpcController mpc(robot, settings, kPeriod);
    const PlatformState state = perturbed_state(ref, t);
    const VectorX previous = step_once(mpc, ref, t, state);
    expect_qp_is_explicit(mpc,
                          explicit_qp(*robot, settings, ref, t, state, Vector6::Zero(), previous));
    // The LTI prediction differs measurably there (else this test could not tell them apart).
    MpcSettings lti = settings;
    lti.prediction_model = MpcPredictionModel::lti;
    MpcController other(robot, lti, kPeriod);
    step_once(other, ref, t, state);
    EXPECT_FALSE(matrices_near(other.last_problem().H, mpc.last_problem().H,
                               1e-6 * mpc.last_problem().H.cwiseAbs().maxCoeff()));
  }
}

TEST(MpcVariants, LtvEqualsLtiOnAConstantReferenceAtRest) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref = test::static_paper_reference();
  const PlatformState state = test::state_at(ref.sample(0.0).pose, TwistVector::Zero());
  MpcSettings ltv;
  ltv.prediction_model = MpcPredictionModel::ltv;
  MpcController a(robot, MpcSettings{}, kPeriod), b(robot, ltv, kPeriod);
  step_once(a, ref, 0.5, state);
  step_once(b, ref, 0.5, state);
  const qp::Problem &pa = a.last_problem(), &pb = b.last_problem();
  EXPECT_TRUE(matrices_near(pb.H, pa.H, 1e-12 * pa.H.cwiseAbs().maxCoeff()));
  EXPECT_TRUE(matrices_near(pb.g, pa.g, 1e-12 * pa.g.cwiseAbs().maxCoeff()));
  EXPECT_TRUE(matrices_near(b.last_tensions(), a.last_tensions(), 1e-9, true));
}

TEST(MpcVariants, ADisturbanceWrenchEntersEveryStage) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref = turning_reference();
  const Vector6 d = (Vector6() << 300.0, -200.0, 800.0, 50.0, -80.0, 120.0).finished();
  const double t = 2.2;
  const PlatformState state = perturbed_state(ref, t);
  for (const MpcPredictionModel model : {MpcPredictionModel::lti, MpcPredictionModel::ltv}) {
    SCOPED_TRACE(to_string(model));
    MpcSettings settings;
    settings.prediction_model = model;
    MpcController mpc(robot, settings, kPeriod);
    EXPECT_EQ(mpc.disturbance_wrench(), Vector6::Zero());
    const VectorX previous = step_once(mpc, ref, t, state, d);
    EXPECT_EQ(mpc.disturbance_wrench(), d);
    expect_qp_is_explicit(mpc, explicit_qp(*robot, settings, ref, t, state, d, previous));
  }
  MpcController mpc(robot, MpcSettings{}, kPeriod);
  Vector6 bad = d;
  bad[2] = std::nan("");
  EXPECT_THROW(mpc.set_disturbance_wrench(bad), ArgumentError);
}

TEST(MpcVariants, StaticTensionReferenceIsTheExplicitOne) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref = turning_reference();
  const double t = 2.2;
  const PlatformState state = perturbed_state(ref, t);
  for (const Vector6& d :
       {Vector6::Zero().eval(), (Vector6() << 300.0, -200.0, 800.0, 50.0, -80.0, 120.0).finished()})
    for (const MpcPredictionModel model : {MpcPredictionModel::lti, MpcPredictionModel::ltv}) {
      SCOPED_TRACE(std::string(to_string(model)) + (d.isZero() ? "" : ", with d"));
      MpcSettings settings;
      settings.prediction_model = model;
      settings.tension_reference = MpcTensionReference::static_pose;
      MpcController mpc(robot, settings, kPeriod);
      const VectorX previous = step_once(mpc, ref, t, state, d);
      expect_qp_is_explicit(mpc, explicit_qp(*robot, settings, ref, t, state, d, previous));
    }
}

TEST(MpcVariants, TensionRateWeightIsTheExplicitDifferencePenalty) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref = turning_reference();
  const double t = 2.2;
  // Off the reference by 2 mm: the answer changes tensions, so the rate term acts.
  PlatformState state = perturbed_state(ref, t);
  state.pose_vector[2] -= 2e-3;
  state.pose = model::PlatformPose::from_vector(state.pose_vector);
  for (const double wr : {1e-9, 1e-7})
    for (const MpcPredictionModel model : {MpcPredictionModel::lti, MpcPredictionModel::ltv}) {
      SCOPED_TRACE(std::string(to_string(model)) + " w_r " + std::to_string(wr));
      MpcSettings settings;
      settings.prediction_model = model;
      settings.weight_tension_rate = wr;
      settings.tension_reference = MpcTensionReference::static_pose;
      MpcController mpc(robot, settings, kPeriod);
      const VectorX previous = step_once(mpc, ref, t, state);
      expect_qp_is_explicit(
          mpc, explicit_qp(*robot, settings, ref, t, state, Vector6::Zero(), previous));
    }
  MpcSettings bad;
  bad.weight_tension_rate = -1e-9;
  EXPECT_THROW(MpcController(robot, bad, kPeriod), ArgumentError);
  bad.weight_tension_rate = std::nan("");
  EXPECT_THROW(MpcController(robot, bad, kPeriod), ArgumentError);
}

TEST(MpcVariants, TheStageCacheComputesOnlyTheEnteringStageAndChangesNothing) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref = turning_reference();
  MpcSettings settings;
  settings.prediction_model = MpcPredictionModel::ltv;
  settings.tension_reference = MpcTensionReference::static_pose;
  MpcController mpc(robot, settings, kPeriod);
  const double t0 = 1.0;
  mpc.reset(t0, perturbed_state(ref, t0), ref);
  EXPECT_EQ(mpc.last_timing().stages_computed, kHorizon);
  VectorX tau;
  ControlDiagnostics diag;
  const auto step_at = [&](int k) {
    const double t = t0 + k * kPeriod;
    mpc.step(t, perturbed_state(ref, t), ref, tau, diag);
    return mpc.last_timing().stages_computed;
  };
  EXPECT_EQ(step_at(0), 0);  // reset() built the same step
  for (int k = 1; k <= 5; ++k) EXPECT_EQ(step_at(k), 1);
  EXPECT_EQ(step_at(15), 10);  // 10 steps on: stages 1 … 10 were the old 11 … 20
  EXPECT_EQ(step_at(15), 0);
  EXPECT_EQ(step_at(100), kHorizon);
  // What the cache gave is what a fresh controller computes there.
  const double t = t0 + 101 * kPeriod;
  EXPECT_EQ(step_at(101), 1);
  MpcController fresh(robot, settings, kPeriod);
  fresh.reset(t, perturbed_state(ref, t), ref);
  const qp::Problem &cached = mpc.last_problem(), &computed = fresh.last_problem();
  EXPECT_TRUE(matrices_near(cached.H, computed.H, 1e-12 * computed.H.cwiseAbs().maxCoeff()));
  EXPECT_TRUE(matrices_near(cached.g, computed.g, 1e-9 * computed.g.cwiseAbs().maxCoeff()));
  // The paper's MPC has no per-stage data.
  MpcController paper(robot, MpcSettings{}, kPeriod);
  paper.reset(t0, perturbed_state(ref, t0), ref);
  EXPECT_EQ(paper.last_timing().stages_computed, 0);
}

//! e_trans (m) of the paper scenario's closed loop: the largest over 1.5–2.0 s (cruise, before
//! the gust) and at the end of the hold.
struct SteadyErrors {
  double before_gust = 0.0, end = 0.0;
};

SteadyErrors paper_steady_errors(const MpcSettings& settings, double duration) {
  const auto robot = test::standin_robot();
  const trajectory::LineTrajectory ref(test::paper_trajectory());
  MpcController mpc(robot, settings, kPeriod);
  sim::SimulationConfig config = test::paper_simulation();
  config.duration = duration;
  const sim::SimulationResult run = sim::simulate(*robot, ref, mpc, config);
  EXPECT_EQ(run.status, sim::SimulationStatus::completed) << run.message;
  const std::vector<double>& e = run.record.error_translation;
  SteadyErrors out;
  if (e.size() < 2001) {
    ADD_FAILURE() << "the run stopped early";
    return out;
  }
  out.before_gust = *std::max_element(e.begin() + 1500, e.begin() + 2000);
  out.end = e.back();
  return out;
}

TEST(MpcVariants, StaticTensionReferenceRemovesThePapersSteadyError) {
  // The paper's MPC pulls every tension towards 0 N (K_U·τ), which the pose weight balances
  // with a steady pose error of tens of µm; measured from the static tensions nothing is left.
  const double full = trajectory::LineTrajectory(test::paper_trajectory()).duration();
  const double duration = test::loop_seconds(full, 2.05);
  MpcSettings settings;
  settings.tension_reference = MpcTensionReference::static_pose;
  const SteadyErrors paper = paper_steady_errors(MpcSettings{}, duration);
  const SteadyErrors referenced = paper_steady_errors(settings, duration);
  std::printf(
      "steady e_trans before the gust / at the end: paper %.3g / %.3g m, static %.3g / %.3g m\n",
      paper.before_gust, paper.end, referenced.before_gust, referenced.end);
  EXPECT_GT(paper.before_gust, 2e-5);  // what there is to remove
  EXPECT_LE(referenced.before_gust, 5e-6);
  if (!test::kShortLoops) {
    EXPECT_GT(paper.end, 2e-5);
    EXPECT_LE(referenced.end, 5e-6);
  }
}

}  // namespace
}  // namespace cdpr::control
