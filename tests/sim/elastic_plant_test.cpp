// The elastic plant against independent truths: the spring law and its unilaterality computed
// from the kinematics, the weight held at rest, a free drum against its closed-form response,
// the energy balance with friction and damping off, fourth-order convergence, the rigid limit.
#include "cdpr/sim/elastic_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "sim/paper_setup.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::sim {
namespace {

CableSettings cables(double ea, double damping = 0.0) {
  return {VectorX::Constant(8, ea), damping};
}

WinchSettings winch(double inertia = 0.01) {
  WinchSettings w;
  w.drum_radius = 0.05;
  w.inertia = inertia;
  return w;
}

model::PlatformPose start_pose() { return {Vector3(2.0, -1.0, 4.0), Matrix3::Identity()}; }

TEST(ElasticPlant, SpringLawFromTheKinematicsAndNeverPushing) {
  const auto model = test::standin_robot();
  ElasticPlant plant(*model, cables(2e6), winch());
  // Rest lengths set for 3 kN in every cable: EA·(l − l0)/l0 of the true lengths gives it back.
  plant.set_state_with_tensions(start_pose(), TwistVector::Zero(), VectorX::Constant(8, 3000.0));
  const VectorX l0 = plant.unstretched_lengths();
  const model::CableState at_start = model::cable_state(*model, start_pose());
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(2e6 * (at_start.lengths[i] - l0[i]) / l0[i], 3000.0, 1e-6);
    EXPECT_NEAR(plant.cable_tensions()[i], 3000.0, 1e-6);
  }
  // Thrown upwards at 2 m/s, drums held at their holding torques: the lower cables shorten below
  // their rest length and carry nothing, the others follow the spring law of the new lengths.
  ElasticPlant thrown(*model, cables(2e6), winch());
  thrown.set_state(start_pose(), TwistVector::Zero());
  const VectorX torques = 0.05 * thrown.cable_tensions();
  TwistVector upward = TwistVector::Zero();
  upward[2] = 2.0;
  thrown.set_state_with_tensions(start_pose(), upward, thrown.cable_tensions());
  thrown.advance(0.0, 0.02, 10, torques, {});
  const VectorX l = model::cable_state(*model, thrown.pose()).lengths;
  const VectorX rest = thrown.unstretched_lengths();
  int slack = 0;
  for (int i = 0; i < 8; ++i) {
    EXPECT_GE(thrown.cable_tensions()[i], 0.0) << "cable " << i;
    if (l[i] <= rest[i]) {
      ++slack;
      EXPECT_EQ(thrown.cable_tensions()[i], 0.0) << "cable " << i;
    } else {
      EXPECT_NEAR(thrown.cable_tensions()[i], 2e6 * (l[i] - rest[i]) / rest[i], 1e-6)
          << "cable " << i;
    }
  }
  EXPECT_GE(slack, 1);  // the test did reach the unilateral case
}

TEST(ElasticPlant, AtRestTheCableTensionsHoldTheWeight) {
  const auto model = test::standin_robot();
  ElasticPlant plant(*model, cables(1e6), winch());
  plant.set_state(start_pose(), TwistVector::Zero());
  const model::CableState c = model::cable_state(*model, start_pose());
  const Vector6 wrench = c.wrench_matrix * plant.cable_tensions();
  const double weight = model->mass() * model->gravity();
  EXPECT_NEAR(wrench[2], weight, 1e-9 * weight);
  // Held by the winches at their equilibrium torques, it stays there.
  VectorX torques(8);
  for (int i = 0; i < 8; ++i) {
    const double t = plant.cable_tensions()[i];
    torques[i] = 0.05 * t * (1.0 + t / (2.0 * 1e6));
  }
  for (int k = 0; k < 100; ++k) plant.advance(k * 1e-3, 1e-3, 1, torques, {});
  EXPECT_LT((plant.pose().position_world - start_pose().position_world).norm(), 1e-9);
  EXPECT_NEAR((c.wrench_matrix * plant.cable_tensions())[2], weight, 1e-6 * weight);
}

TEST(ElasticPlant, FreeDrumFollowsTheFirstOrderResponse) {
  // No gravity and no tension: a drum paying out under a constant torque against viscous friction,
  // J·θ̈ = u − b·θ̇, has θ̇(t) = (u/b)·(1 − exp(−b·t/J)); its cable goes slack and stays so.
  model::RobotDescription d = test::standin_description();
  d.gravity = 0.0;
  for (auto& c : d.cables) c.tension_min = 0.0;
  const model::RobotModel model(d);
  WinchSettings w = winch(0.02);
  w.viscous_friction = 0.1;
  ElasticPlant plant(model, cables(1e6), w);
  plant.set_state_with_tensions(start_pose(), TwistVector::Zero(), VectorX::Zero(8));
  const double u = -0.3;  // N·m, pays out
  const VectorX torques = VectorX::Constant(8, u);
  for (int k = 0; k < 200; ++k) plant.advance(k * 1e-3, 1e-3, 4, torques, {});
  const double t = 0.2;
  const double expected_rate =
      (u / w.viscous_friction) * (1.0 - std::exp(-w.viscous_friction * t / w.inertia));
  const double expected_angle =
      (u / w.viscous_friction) *
      (t - w.inertia / w.viscous_friction * (1.0 - std::exp(-w.viscous_friction * t / w.inertia)));
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(plant.drum_rates()[i], expected_rate, 1e-9);
    EXPECT_NEAR(plant.drum_angles()[i], expected_angle, 1e-9);
    EXPECT_EQ(plant.cable_tensions()[i], 0.0);
    EXPECT_NEAR(plant.encoder_length_changes()[i], -0.05 * expected_angle, 1e-10);
  }
  EXPECT_LT(plant.pose().position_world.norm() - start_pose().position_world.norm(), 1e-12);
}

// Mechanical energy minus the work of constant motor torques: conserved without friction,
// damping or disturbance.
double energy(const model::RobotModel& model, const ElasticPlant& plant, const VectorX& torques) {
  model::DynamicsTerms terms;
  model::compute_dynamics(model, plant.pose(), plant.twist(), terms);
  const TwistVector& v = plant.twist();
  double e = 0.5 * v.dot(terms.mass_matrix * v) +
             model.mass() * model.gravity() * (plant.pose().position_world + terms.com_world)[2];
  const VectorX l = model::cable_state(model, plant.pose()).lengths;
  const VectorX l0 = plant.unstretched_lengths();
  const WinchSettings& w = plant.winch_settings();
  for (int i = 0; i < model.num_cables(); ++i) {
    const double ea = plant.cable_settings().stiffness[i];
    if (l[i] > l0[i]) e += ea * (l[i] - l0[i]) * (l[i] - l0[i]) / (2.0 * l0[i]);
    e += 0.5 * w.inertia * plant.drum_rates()[i] * plant.drum_rates()[i];
    e -= torques[i] * plant.drum_angles()[i];
  }
  return e;
}

TEST(ElasticPlant, EnergyBalanceWithoutFrictionAndDamping) {
  const auto model = test::standin_robot();
  ElasticPlant plant(*model, cables(5e5), winch());
  TwistVector push;
  push << 0.05, -0.03, 0.02, 0.01, -0.02, 0.015;
  plant.set_state(start_pose(), TwistVector::Zero());
  const VectorX holding = plant.cable_tensions();
  plant.set_state_with_tensions(start_pose(), push, holding);
  const VectorX torques = 0.05 * 0.97 * holding;  // a little less than holding: it sinks and swings
  const double e0 = energy(*model, plant, torques);
  double swing = 0.0;
  for (int k = 0; k < 500; ++k) {
    plant.advance(k * 1e-3, 1e-3, 1, torques, {});
    swing = std::max(swing, std::abs(0.5 * plant.twist().head<3>().squaredNorm() * model->mass()));
  }
  const double e1 = energy(*model, plant, torques);
  EXPECT_GT(swing, 1.0);  // J: the test has energy moving between the forms
  // RK4 is not symplectic: what is left is its truncation error, far below the energy moved.
  EXPECT_NEAR(e1, e0, 1e-4 * swing) << "drift " << e1 - e0 << " J";
  // A stiff cable on a light drum asks for sub-steps (ω·h ≤ 0.5).
  ElasticPlant stiff(*model, cables(2e8), winch(1e-4));
  stiff.set_state(start_pose(), TwistVector::Zero());
  EXPECT_GE(stiff.substeps_for(1e-3, 1), 10);
  EXPECT_LE(stiff.max_step() * std::sqrt(2e8 / 11.0 * 0.05 * 0.05 / 1e-4), 0.5);
}

TEST(ElasticPlant, IntegratorIsFourthOrder) {
  const auto model = test::standin_robot();
  auto run = [&](int steps) {
    ElasticPlant plant(*model, cables(5e5, 2e3), winch());
    plant.set_state(start_pose(), TwistVector::Zero());
    TwistVector push;
    push << 0.05, 0.0, 0.02, 0.0, 0.02, 0.0;
    plant.set_state_with_tensions(start_pose(), push, plant.cable_tensions());
    const VectorX torques = 0.05 * 1.02 * plant.cable_tensions();
    const double h = 0.02 / steps;
    for (int j = 0; j < steps; ++j) plant.step(h, torques, Vector6::Zero());
    return std::make_pair(plant.pose().position_world, VectorX(plant.drum_rates()));
  };
  // Steps where ω·h ≈ 0.15…0.3 (ω ≈ 150 rad/s): well inside RK4's asymptotic range.
  const auto reference = run(640);
  const auto coarse = run(10);
  const auto fine = run(20);
  const double e_coarse =
      (coarse.first - reference.first).norm() + (coarse.second - reference.second).norm() * 0.05;
  const double e_fine =
      (fine.first - reference.first).norm() + (fine.second - reference.second).norm() * 0.05;
  const double order = std::log2(e_coarse / e_fine);
  EXPECT_GT(order, 3.6) << e_coarse << " " << e_fine;
  EXPECT_LT(order, 4.6) << e_coarse << " " << e_fine;
}

TEST(ElasticPlant, RigidLimitAsTheStiffnessGrows) {
  // Light drums and ever stiffer cables: the platform moves as the rigid plant under τ = u/r
  // (the rigid limit is EA → ∞ and J → 0).
  const auto model = test::standin_robot();
  RigidPlant rigid(*model);
  rigid.set_state(start_pose(), TwistVector::Zero());
  ElasticPlant probe(*model, cables(1e6), winch(1e-6));
  probe.set_state(start_pose(), TwistVector::Zero());
  VectorX tensions = probe.cable_tensions();
  tensions[0] += 300.0;  // a pull on one cable: the platform starts moving
  tensions[3] += 200.0;
  for (int k = 0; k < 100; ++k) rigid.advance(k * 1e-3, 1e-3, 10, tensions, {});
  double previous = 1e30;
  for (double ea : {1e6, 1e7, 1e8}) {
    ElasticPlant plant(*model, cables(ea, 0.0), winch(1e-6));
    plant.set_state(start_pose(), TwistVector::Zero());
    VectorX torques = 0.05 * tensions;
    for (int i = 0; i < 8; ++i) torques[i] *= 1.0 + tensions[i] / (2.0 * ea);
    for (int k = 0; k < 100; ++k) plant.advance(k * 1e-3, 1e-3, 1, torques, {});
    const double gap = (plant.pose().position_world - rigid.pose().position_world).norm();
    // The gap shrinks with EA down to the drum inertia's share (∝ J: measured 3e-6 m at
    // J = 1e-4 kg·m², 3e-8 m at 1e-6), the other half of the rigid limit.
    EXPECT_LT(gap, ea == 1e7 ? 0.5 * previous : previous) << "EA = " << ea;
    previous = gap;
  }
  EXPECT_LT(previous, 1e-7);  // m, against a motion of
  EXPECT_GT((rigid.pose().position_world - start_pose().position_world).norm(), 1e-4);
}

TEST(ElasticPlant, RejectsBadSettings) {
  const auto model = test::standin_robot();
  EXPECT_THROW(ElasticPlant(*model, {VectorX::Constant(7, 1e6), 0.0}, winch()), ArgumentError);
  EXPECT_THROW(ElasticPlant(*model, cables(-1.0), winch()), ArgumentError);
  EXPECT_THROW(ElasticPlant(*model, cables(1e6), winch(0.0)), ArgumentError);
}

}  // namespace
}  // namespace cdpr::sim
