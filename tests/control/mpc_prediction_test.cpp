// The MPC prediction model (eqs. 10–16) against step-by-step simulation, dense algebra, finite
// differences and the nonlinear dynamics.
#include "cdpr/control/mpc_prediction.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "control/mpc_test_support.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::control {
namespace {

using test::matrices_near;

//! A random state around the paper's workspace (seeded).
PlatformState random_state(std::mt19937& rng, double speed) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PoseVector pose;
  pose << 2.0 + 0.3 * u(rng), -0.5 + 0.5 * u(rng), 4.3 + 0.3 * u(rng), 0.2 * u(rng), 0.2 * u(rng),
      0.3 * u(rng);
  TwistVector twist;
  for (int i = 0; i < 6; ++i) twist[i] = speed * u(rng);
  return test::state_at(pose, twist);
}

VectorX random_inputs(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(100.0, 14000.0);
  VectorX x(n);
  for (int i = 0; i < n; ++i) x[i] = u(rng);
  return x;
}

TEST(MpcPrediction, DiscreteModelMatchesTheDynamicsTerms) {
  const auto robot = test::standin_robot();
  std::mt19937 rng(7);
  const double dt = 1e-3;
  Discretizer discretizer(*robot, dt);
  DiscreteModel dm = discretizer.make_model();
  for (int trial = 0; trial < 20; ++trial) {
    const PlatformState s = random_state(rng, 0.5);
    discretizer.discretize(s, dm);
    model::DynamicsTerms terms;
    model::compute_dynamics(*robot, s.pose, s.twist, terms);
    const model::CableState cables = model::cable_state(*robot, s.pose);
    // M·B_v/Δt = W, M·(I − A_vv)/Δt = C, M·v_v/Δt = g, and T(rpy)·G_rot = I.
    EXPECT_TRUE(matrices_near(terms.mass_matrix * dm.B.bottomRows<6>() / dt, cables.wrench_matrix,
                              1e-9, true));
    EXPECT_TRUE(matrices_near(
        terms.mass_matrix * (Matrix6::Identity() - dm.A.bottomRightCorner<6, 6>()) / dt,
        terms.coriolis_matrix, 1e-9, true));
    EXPECT_TRUE(
        matrices_near(terms.mass_matrix * dm.v.tail<6>() / dt, terms.gravity_wrench, 1e-9, true));
    const Matrix3 T = angular_velocity_from_rpy_rates(s.pose_vector.tail<3>());
    EXPECT_TRUE(matrices_near(T * dm.A.block<3, 3>(3, 9) / dt, Matrix3::Identity(), 1e-12));
    EXPECT_TRUE(matrices_near(dm.A.block<3, 3>(0, 6), dt * Matrix3::Identity(), 1e-15));
    EXPECT_TRUE(dm.B.topRows<6>().isZero(0.0));
    EXPECT_TRUE(dm.v.head<6>().isZero(0.0));
    EXPECT_FALSE(dm.euler_singular);
  }
}

TEST(MpcPrediction, EulerRateMapIsTheDerivativeOfTheAngles) {
  // Independent truth: rotate by exp(ω·h) and difference the Euler angles (central difference).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto robot = test::standin_robot();
  Discretizer discretizer(*robot, 1.0);  // Δt = 1 so that the block is G itself
  DiscreteModel dm = discretizer.make_model();
  for (int trial = 0; trial < 20; ++trial) {
    PoseVector pose;
    pose << 2.0, -0.5, 4.3, 0.8 * u(rng), 0.8 * u(rng), 2.0 * u(rng);
    const Vector3 omega(u(rng), u(rng), u(rng));
    TwistVector twist;
    twist << Vector3::Zero(), omega;
    discretizer.discretize(test::state_at(pose, twist), dm);
    const Matrix3 R = rotation_from_rpy(pose.tail<3>());
    const double h = 1e-6;
    const Vector3 plus = rpy_from_rotation(rotation_from_vector(h * omega) * R);
    const Vector3 minus = rpy_from_rotation(rotation_from_vector(-h * omega) * R);
    const Vector3 numeric = (plus - minus) / (2.0 * h);
    EXPECT_TRUE(matrices_near(dm.A.block<3, 3>(3, 9) * omega, numeric, 1e-7));
  }
}

TEST(MpcPrediction, IdentityPropagationIsThePapersMatrix) {
  const auto robot = test::standin_robot();
  Discretizer discretizer(*robot, 1e-3, EulerPropagation::identity);
  DiscreteModel dm = discretizer.make_model();
  std::mt19937 rng(3);
  discretizer.discretize(random_state(rng, 0.3), dm);
  EXPECT_TRUE(matrices_near(dm.A.topRightCorner<6, 6>(), 1e-3 * Matrix6::Identity(), 1e-18));
}

TEST(MpcPrediction, CondensedMatricesEqualStepByStepSimulation) {
  const auto robot = test::standin_robot();
  std::mt19937 rng(42);
  for (const int horizon : {1, 2, 7, 20}) {
    Discretizer discretizer(*robot, 1e-3);
    DiscreteModel dm = discretizer.make_model();
    CondensedPrediction prediction(robot->num_cables(), horizon);
    for (int trial = 0; trial < 5; ++trial) {
      const PlatformState s = random_state(rng, 0.5);
      discretizer.discretize(s, dm);
      prediction.update(dm);
      const MpcState y0 = mpc_state(s);
      const VectorX U = random_inputs(rng, prediction.num_variables());

      // Truth: y_{k+1} = A·y_k + B·τ_k + v, stacked.
      VectorX simulated(prediction.num_outputs());
      MpcState y = y0;
      for (int k = 0; k < horizon; ++k) {
        y = dm.A * y + dm.B * U.segment(k * 8, 8) + dm.v;
        simulated.segment<12>(12 * k) = y;
      }
      const MatrixX D = prediction.prediction_matrix_D();
      const MatrixX E = prediction.prediction_matrix_E();
      const VectorX F = prediction.prediction_vector_F();
      const VectorX condensed = D * y0 + E * U + F;
      EXPECT_TRUE(matrices_near(condensed, simulated, 1e-11, true)) << "N = " << horizon;

      VectorX free(prediction.num_outputs()), forced(prediction.num_outputs());
      prediction.free_response(y0, free);
      prediction.forced_response(U, forced);
      EXPECT_TRUE(matrices_near(VectorX(free + forced), simulated, 1e-11, true));
      EXPECT_TRUE(matrices_near(free, VectorX(D * y0 + F), 1e-11, true));
      // E is block lower triangular: τ_k cannot act before y_{k+1}, and not on the pose of y_{k+1}.
      for (int i = 0; i < horizon; ++i)
        for (int j = i + 1; j < horizon; ++j)
          EXPECT_TRUE(E.block(12 * i, 8 * j, 12, 8).isZero(0.0));
      EXPECT_TRUE(E.block(0, 0, 6, 8).isZero(0.0));
    }
  }
}

TEST(MpcPrediction, StructuredHessianAndGradientEqualDenseProducts) {
  const auto robot = test::standin_robot();
  std::mt19937 rng(5);
  for (const int horizon : {1, 3, 20}) {
    Discretizer discretizer(*robot, 1e-3);
    DiscreteModel dm = discretizer.make_model();
    CondensedPrediction prediction(robot->num_cables(), horizon);
    const PlatformState s = random_state(rng, 0.4);
    discretizer.discretize(s, dm);
    prediction.update(dm);
    MpcState weights;
    weights << Vector6::Constant(6e9), Vector6::Constant(1e-2);
    weights[3] = 1e7;  // not all equal, so a mix-up of blocks shows
    weights[10] = 3.0;
    const double input_weight = 2e-5;
    const int n = prediction.num_variables(), p = prediction.num_outputs();
    MatrixX H(n, n);
    VectorX g(n);
    VectorX residual(p);
    for (int i = 0; i < p; ++i)
      residual[i] = std::uniform_real_distribution<double>(-1e-2, 1e-2)(rng);
    prediction.hessian(weights, input_weight, H);
    prediction.gradient(weights, residual, g);

    const MatrixX E = prediction.prediction_matrix_E();
    const VectorX K = weights.replicate(horizon, 1);
    const MatrixX H_dense =
        2.0 * (E.transpose() * K.asDiagonal() * E + input_weight * MatrixX::Identity(n, n));
    const VectorX g_dense = 2.0 * E.transpose() * (K.asDiagonal() * residual);
    const double h_scale = H_dense.cwiseAbs().maxCoeff(), g_scale = g_dense.cwiseAbs().maxCoeff();
    EXPECT_TRUE(matrices_near(MatrixX(H / h_scale), MatrixX(H_dense / h_scale), 1e-12));
    EXPECT_TRUE(matrices_near(VectorX(g / g_scale), VectorX(g_dense / g_scale), 1e-12));
    EXPECT_TRUE(matrices_near(H, MatrixX(H.transpose()), 0.0));
  }
}

TEST(MpcPrediction, QuadraticFormEqualsCostOfEquation15) {
  const auto robot = test::standin_robot();
  std::mt19937 rng(9);
  const int horizon = 20;
  Discretizer discretizer(*robot, 1e-3);
  DiscreteModel dm = discretizer.make_model();
  CondensedPrediction prediction(robot->num_cables(), horizon);
  const PlatformState s = random_state(rng, 0.2);
  discretizer.discretize(s, dm);
  prediction.update(dm);
  MpcState weights;
  weights << Vector6::Constant(6e9), Vector6::Constant(1e-2);
  const double input_weight = 2e-5;
  const int n = prediction.num_variables(), p = prediction.num_outputs();
  const MpcState y0 = mpc_state(s);
  VectorX w(p);  // some reference near the state
  for (int i = 0; i < horizon; ++i) w.segment<12>(12 * i) = y0 + MpcState::Constant(1e-3 * (i + 1));
  VectorX free(p);
  prediction.free_response(y0, free);
  const VectorX r = free - w;
  MatrixX H(n, n);
  VectorX g(n);
  prediction.hessian(weights, input_weight, H);
  prediction.gradient(weights, r, g);
  const VectorX K = weights.replicate(horizon, 1);
  const double constant = r.dot(K.asDiagonal() * r);
  for (int trial = 0; trial < 5; ++trial) {
    const VectorX U = random_inputs(rng, n);
    VectorX Y = free;
    VectorX forced(p);
    prediction.forced_response(U, forced);
    Y += forced;
    const VectorX e = w - Y;
    const double J = e.dot(K.asDiagonal() * e) + input_weight * U.squaredNorm();  // eq. (15)
    const double quadratic = 0.5 * U.dot(H * U) + g.dot(U) + constant;
    EXPECT_NEAR(quadratic, J, 1e-9 * std::abs(J)) << "trial " << trial;
  }
}

TEST(MpcPrediction, LinearModelAgreesWithNonlinearDynamicsAtLowSpeed) {
  // The same state and the same held τ: one step of y⁺ = A·y + B·τ + v and N steps of the
  // condensed model against RK4 of eq. (1) (100 sub-steps per period). The error grows with the
  // twist (W and the Euler map change along the motion, Coriolis is quadratic in ω).
  const auto robot = test::standin_robot();
  const double dt = 1e-3;
  const int horizon = 20;
  Discretizer discretizer(*robot, dt);
  DiscreteModel dm = discretizer.make_model();
  CondensedPrediction prediction(robot->num_cables(), horizon);
  PoseVector pose;
  pose << 2.0, -0.5, 4.25, 0.05, -0.03, 0.1;
  TwistVector direction;
  direction << 0.6, 0.8, 0.0, 0.3, -0.2, 0.5;  // m/s and rad/s per unit speed
  // Static tensions at the pose: only the twist drives the mismatch.
  const PlatformState rest = test::state_at(pose, TwistVector::Zero());
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(*robot, rest.pose, terms);
  tension::TensionDistributor distributor(*robot);
  VectorX tau(8);
  distributor.solve(model::cable_state(*robot, rest.pose).wrench_matrix, -terms.gravity_wrench,
                    tau);

  double previous_one = -1.0, previous_horizon = -1.0;
  std::printf(
      "  speed   one-step |dp| (m)  |dphi| (rad)  |dv| (m/s)   N-step |dp| (m)  |dphi| (rad)\n");
  for (const double speed : {0.0, 0.01, 0.1, 0.3, 1.0}) {
    const PlatformState s = test::state_at(pose, speed * direction);
    discretizer.discretize(s, dm);
    prediction.update(dm);
    VectorX U(8 * horizon);
    for (int k = 0; k < horizon; ++k) U.segment(8 * k, 8) = tau;
    VectorX free(12 * horizon), forced(12 * horizon);
    prediction.free_response(mpc_state(s), free);
    prediction.forced_response(U, forced);
    const VectorX Y = free + forced;

    test::RigidState truth{s.pose.position_world, s.pose.rotation, s.twist};
    double one_dp = 0, one_dphi = 0, one_dv = 0, n_dp = 0, n_dphi = 0;
    for (int k = 0; k < horizon; ++k) {
      for (int sub = 0; sub < 100; ++sub)
        test::rk4_step(*robot, truth, tau, Vector6::Zero(), dt / 100);
      const MpcState y = Y.segment<12>(12 * k);
      const double dp = (y.head<3>() - truth.position).norm();
      const double dphi =
          rotation_angle(rotation_from_rpy(y.segment<3>(3)) * truth.rotation.transpose());
      if (k == 0) {
        one_dp = dp;
        one_dphi = dphi;
        one_dv = (y.tail<6>() - truth.twist).norm();
      }
      n_dp = dp;
      n_dphi = dphi;
    }
    std::printf("  %5.2f   %14.3e  %12.3e  %10.3e   %14.3e  %12.3e\n", speed, one_dp, one_dphi,
                one_dv, n_dp, n_dphi);
    // At rest with static tensions both models stay put (up to the static solve's accuracy).
    if (speed == 0.0) {
      EXPECT_LT(n_dp, 1e-9);
      EXPECT_LT(n_dphi, 1e-9);
    }
    // Low speed (≤ 0.3 m/s, the paper's bound): the N-step position error stays below 0.1 mm.
    if (speed <= 0.3) {
      EXPECT_LT(n_dp, 1e-4) << "speed " << speed;
    }
    const double one = one_dp + one_dphi, horizon_error = n_dp + n_dphi;
    EXPECT_GT(one, previous_one);
    EXPECT_GT(horizon_error, previous_horizon);
    previous_one = one;
    previous_horizon = horizon_error;
  }
}

}  // namespace
}  // namespace cdpr::control
