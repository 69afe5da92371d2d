// The plant against independent truths: conservation laws of a free rigid body, the free-fall
// parabola, static equilibrium under the distributor's tensions, the order of the integrator.
#include "cdpr/sim/rigid_plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <random>

#include "cdpr/core/rotation.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "sim/paper_setup.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::sim {
namespace {

// A platform with a CoM offset and a non-diagonal inertia, cables slack-able (τmin = 0).
model::RobotModel free_body(double gravity) {
  model::RobotDescription d = test::standin_description();
  d.gravity = gravity;
  d.mass = 250.0;
  d.com_platform = Vector3(0.12, -0.31, 0.07);
  d.inertia_com_platform << 60.0, 8.0, -5.0,  //
      8.0, 45.0, 3.0,                         //
      -5.0, 3.0, 80.0;
  for (auto& c : d.cables) c.tension_min = 0.0;
  return model::RobotModel(d);
}

struct BodyInvariants {
  double kinetic_energy;     // J
  Vector3 linear_momentum;   // kg·m/s
  Vector3 angular_momentum;  // kg·m²/s, about the CoM, world frame
  Vector3 com;               // m, world
};

BodyInvariants invariants(const model::RobotModel& model, const RigidPlant& plant) {
  const Matrix3& R = plant.pose().rotation;
  const Vector3 c = R * model.com_platform();
  const Vector3 omega = plant.twist().tail<3>();
  const Vector3 v_com = plant.twist().head<3>() + omega.cross(c);
  const Matrix3 inertia_world = R * model.inertia_com_platform() * R.transpose();
  BodyInvariants out;
  out.kinetic_energy =
      0.5 * model.mass() * v_com.squaredNorm() + 0.5 * omega.dot(inertia_world * omega);
  out.linear_momentum = model.mass() * v_com;
  out.angular_momentum = inertia_world * omega;
  out.com = plant.pose().position_world + c;
  return out;
}

model::PlatformPose tilted_pose() {
  return {Vector3(2.0, -0.5, 4.0), rotation_from_rpy(Vector3(0.2, -0.15, 0.4))};
}

TwistVector tumbling_twist() {
  TwistVector v;
  v << 0.05, -0.02, 0.03, 0.9, -0.6, 1.3;  // m/s, rad/s: a fast asymmetric tumble
  return v;
}

TEST(Plant, DexpInverseMatchesFiniteDifferenceOfExp) {
  // θ̇ = dexp⁻¹_θ(ω) must make d/dt exp(θ(t))·exp(θ)ᵀ = ω̂.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector3 theta(u(rng), u(rng), u(rng));
    const Vector3 omega(u(rng), u(rng), u(rng));
    const Vector3 theta_rate = dexp_inverse(theta, omega);
    const double eps = 1e-6;
    const Matrix3 dR = (rotation_from_vector(theta + eps * theta_rate) -
                        rotation_from_vector(theta - eps * theta_rate)) /
                       (2.0 * eps);
    const Matrix3 omega_hat = dR * rotation_from_vector(theta).transpose();
    EXPECT_TRUE(test::matrices_near(omega_hat, skew(omega), 1e-8)) << "theta " << theta.transpose();
  }
  // The small-angle series and the closed form agree where they meet.
  const Vector3 omega(0.3, -0.7, 0.2);
  const Vector3 below(0.0, 9.99e-4, 0.0), above(0.0, 1.001e-3, 0.0);
  EXPECT_TRUE(test::matrices_near(dexp_inverse(below, omega), dexp_inverse(above, omega), 1e-6));
}

TEST(Plant, FreeBodyConservesEnergyAndMomenta) {
  const model::RobotModel model = free_body(0.0);
  RigidPlant plant(model);
  plant.set_state(tilted_pose(), tumbling_twist());
  const VectorX zero_tensions = VectorX::Zero(model.num_cables());
  const BodyInvariants start = invariants(model, plant);
  const std::vector<Disturbance> none;
  // 10 s at the simulator's default resolution (1 ms period, 10 sub-steps).
  for (int k = 0; k < 10000; ++k) plant.advance(k * 1e-3, 1e-3, 10, zero_tensions, none);
  const BodyInvariants end = invariants(model, plant);

  EXPECT_NEAR(end.kinetic_energy, start.kinetic_energy, 1e-10 * start.kinetic_energy);
  EXPECT_TRUE(test::matrices_near(end.linear_momentum, start.linear_momentum, 1e-10, true));
  EXPECT_TRUE(test::matrices_near(end.angular_momentum, start.angular_momentum, 1e-10, true));
  // The CoM moves on a straight line at constant speed.
  const Vector3 expected_com = start.com + 10.0 * start.linear_momentum / model.mass();
  EXPECT_TRUE(test::matrices_near(end.com, expected_com, 1e-9));
  // The rotation stayed a rotation.
  const Matrix3& R = plant.pose().rotation;
  EXPECT_TRUE(test::matrices_near(R * R.transpose(), Matrix3::Identity(), 1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // And it really tumbled (the test is not trivially satisfied by a body at rest).
  EXPECT_GT(rotation_angle(R * tilted_pose().rotation.transpose()), 0.5);
}

TEST(Plant, FreeFallFollowsTheParabolaOfTheCom) {
  const model::RobotModel model = free_body(9.81);
  RigidPlant plant(model);
  plant.set_state(tilted_pose(), tumbling_twist());
  const BodyInvariants start = invariants(model, plant);
  const Vector3 v0 = start.linear_momentum / model.mass();
  const VectorX zero_tensions = VectorX::Zero(model.num_cables());
  const std::vector<Disturbance> none;
  for (int k = 0; k < 2000; ++k) plant.advance(k * 1e-3, 1e-3, 10, zero_tensions, none);
  const double t = 2.0;
  const Vector3 expected = start.com + v0 * t - 0.5 * 9.81 * t * t * Vector3::UnitZ();
  const BodyInvariants end = invariants(model, plant);
  EXPECT_TRUE(test::matrices_near(end.com, expected, 1e-9));
  // Gravity exerts no moment about the CoM: the angular momentum there is still conserved.
  EXPECT_TRUE(test::matrices_near(end.angular_momentum, start.angular_momentum, 1e-10, true));
}

TEST(Plant, StaticTensionsHoldThePlatformStill) {
  const auto model = test::standin_robot();
  const model::PlatformPose pose = model::PlatformPose::from_vector(test::paper_trajectory().start);
  const model::CableState cables = model::cable_state(*model, pose);
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(*model, pose, terms);
  tension::TensionDistributor distributor(*model);
  VectorX tensions(model->num_cables());
  const tension::TensionResult result =
      distributor.solve(cables.wrench_matrix, -terms.gravity_wrench, tensions);
  ASSERT_EQ(result.kind, tension::TensionCase::exact);

  RigidPlant plant(*model);
  plant.set_state(pose, TwistVector::Zero());
  const std::vector<Disturbance> none;
  for (int k = 0; k < 1000; ++k) plant.advance(k * 1e-3, 1e-3, 10, tensions, none);
  EXPECT_LT((plant.pose().position_world - pose.position_world).norm(), 1e-9);
  EXPECT_LT(rotation_angle(plant.pose().rotation * pose.rotation.transpose()), 1e-9);

  // Control: the same run with the tensions 1 % off does move (the check above can fail).
  RigidPlant pushed(*model);
  pushed.set_state(pose, TwistVector::Zero());
  const VectorX off = 1.01 * tensions;
  for (int k = 0; k < 1000; ++k) pushed.advance(k * 1e-3, 1e-3, 10, off, none);
  EXPECT_GT((pushed.pose().position_world - pose.position_world).norm(), 1e-3);
}

// State distance for the convergence study: position, rotation angle and twist.
double distance(const RigidPlant& a, const RigidPlant& b) {
  return (a.pose().position_world - b.pose().position_world).norm() +
         rotation_angle(a.pose().rotation * b.pose().rotation.transpose()) +
         (a.twist() - b.twist()).norm();
}

TEST(Plant, IntegratorIsFourthOrder) {
  // A tumbling platform under gravity, constant cable tensions and a constant disturbance: every
  // term of eq. (1) is active, and no step size resolves the motion exactly.
  const auto model = test::standin_robot();
  const model::PlatformPose pose = tilted_pose();
  VectorX tensions(model->num_cables());
  tensions << 3000, 5200, 4100, 2500, 900, 1700, 1300, 2200;
  Vector6 disturbance;
  disturbance << 40.0, -25.0, 60.0, 12.0, -8.0, 5.0;

  auto run = [&](int steps) {
    RigidPlant plant(*model);
    plant.set_state(pose, tumbling_twist());
    const double h = 1.0 / steps;  // integrate over 1 s
    for (int i = 0; i < steps; ++i) plant.step(h, tensions, disturbance);
    return plant;
  };
  const RigidPlant reference = run(6400);
  const double e1 = distance(run(50), reference);
  const double e2 = distance(run(100), reference);
  const double e3 = distance(run(200), reference);
  EXPECT_GT(e1, 1e-9);  // the coarse steps have a measurable error
  EXPECT_NEAR(e1 / e2, 16.0, 2.0) << e1 << " " << e2;
  EXPECT_NEAR(e2 / e3, 16.0, 2.0) << e2 << " " << e3;
}

TEST(Plant, AdvanceHoldsTheDisturbanceOverEachSubStepAtItsMidpoint) {
  // A gust that covers only the second half of the period: with 2 sub-steps the first sub-step
  // (midpoint 0.25 T) sees nothing and the second (midpoint 0.75 T) sees all of it, which is the
  // same as two explicit steps.
  const auto model = test::standin_robot();
  const model::PlatformPose pose = model::PlatformPose::from_vector(test::paper_trajectory().start);
  const VectorX tensions = VectorX::Constant(model->num_cables(), 2000.0);
  Disturbance gust;
  gust.start = 0.5e-3;
  gust.duration = 1.0;
  gust.wrench << 100.0, 0.0, 300.0, 0.0, 20.0, 0.0;

  RigidPlant by_advance(*model), by_steps(*model);
  by_advance.set_state(pose, TwistVector::Zero());
  by_steps.set_state(pose, TwistVector::Zero());
  by_advance.advance(0.0, 1e-3, 2, tensions, {gust});
  by_steps.step(0.5e-3, tensions, Vector6::Zero());
  by_steps.step(0.5e-3, tensions, gust.wrench);
  EXPECT_TRUE(test::matrices_near(by_advance.twist(), by_steps.twist(), 0.0));
  EXPECT_TRUE(
      test::matrices_near(by_advance.pose().position_world, by_steps.pose().position_world, 0.0));
}

}  // namespace
}  // namespace cdpr::sim
