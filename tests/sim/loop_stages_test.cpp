// The loop's small stages, each against an exact truth: the delay line returns the measurement of
// d ticks ago exactly, the sensor's noise has the stated statistics and its velocity estimate is
// exact on uniform motion, the winch drive saturates, the seed splits reproducibly, and the
// perturbed robot is the base robot changed as stated.
#include <gtest/gtest.h>

#include <cmath>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/actuator.hpp"
#include "cdpr/sim/delay_line.hpp"
#include "cdpr/sim/elastic_plant.hpp"
#include "cdpr/sim/random_source.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/robot_as_built.hpp"
#include "cdpr/sim/sensor.hpp"
#include "sim/paper_setup.hpp"

namespace cdpr::sim {
namespace {

control::PlatformState state_at(double x) {
  control::PlatformState s;
  s.pose.position_world = Vector3(x, 0.0, 0.0);
  s.pose_vector = s.pose.to_vector();
  return s;
}

TEST(DelayLine, ReturnsTheMeasurementOfDTicksAgoExactly) {
  for (int d : {0, 1, 3}) {
    DelayLine line(d);
    line.reset(state_at(-1.0));
    for (int k = 0; k < 10; ++k) {
      const control::PlatformState& out = line.push(state_at(k));
      const double expected = k - d >= 0 ? static_cast<double>(k - d) : -1.0;
      EXPECT_EQ(out.pose.position_world.x(), expected) << "d = " << d << ", k = " << k;
    }
  }
  EXPECT_THROW(DelayLine(-1), ArgumentError);
}

// A plant that moves as told: uniform translation and rotation.
class ScriptedPlant final : public Plant {
 public:
  explicit ScriptedPlant(const model::RobotModel& model) : model_(model) {}
  const model::RobotModel& model() const override { return model_; }
  void set_state(const model::PlatformPose& pose, const TwistVector& twist) override {
    pose_ = pose;
    twist_ = twist;
  }
  const model::PlatformPose& pose() const override { return pose_; }
  const TwistVector& twist() const override { return twist_; }
  void advance(double, double period, int, const VectorX&,
               const std::vector<Disturbance>&) override {
    pose_.position_world += period * twist_.head<3>();
    pose_.rotation = rotation_from_vector(period * twist_.tail<3>()) * pose_.rotation;
  }
  bool state_is_finite() const override { return true; }

 private:
  const model::RobotModel& model_;
  model::PlatformPose pose_;
  TwistVector twist_ = TwistVector::Zero();
};

TEST(NoisySensor, NoiseHasTheStatedMeanAndDeviation) {
  const auto model = test::standin_robot();
  RigidPlant plant(*model);
  const model::PlatformPose truth{Vector3(2.0, -1.0, 4.0),
                                  rotation_from_rpy(Vector3(0.1, 0.2, 0.3))};
  plant.set_state(truth, TwistVector::Zero());
  SensingSettings settings;
  settings.position_noise = 1e-4;
  settings.orientation_noise = 2e-4;
  NoisySensor sensor(settings, 1e-3, stage_generator(7, RandomStage::sensing));
  control::PlatformState out;
  sensor.reset(0.0, plant, out);
  const int n = 20000;
  Vector3 sum_p = Vector3::Zero(), sum_p2 = Vector3::Zero(), sum_r = Vector3::Zero(),
          sum_r2 = Vector3::Zero();
  for (int k = 0; k < n; ++k) {
    sensor.measure(k * 1e-3, plant, out);
    const Vector3 dp = out.pose.position_world - truth.position_world;
    const Vector3 dr = rotation_vector(out.pose.rotation * truth.rotation.transpose());
    sum_p += dp;
    sum_p2 += dp.cwiseProduct(dp);
    sum_r += dr;
    sum_r2 += dr.cwiseProduct(dr);
  }
  for (int j = 0; j < 3; ++j) {
    // Mean within 4 standard errors, deviation within 3 % (4 standard errors of σ̂ for n = 2e4).
    EXPECT_NEAR(sum_p[j] / n, 0.0, 4.0 * 1e-4 / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(sum_p2[j] / n), 1e-4, 0.03 * 1e-4);
    EXPECT_NEAR(sum_r[j] / n, 0.0, 4.0 * 2e-4 / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(sum_r2[j] / n), 2e-4, 0.03 * 2e-4);
  }
}

TEST(NoisySensor, VelocityEstimateConvergesGeometricallyOnUniformMotion) {
  const auto model = test::standin_robot();
  ScriptedPlant plant(*model);
  TwistVector twist;
  twist << 0.2, -0.1, 0.05, 0.3, -0.2, 0.1;
  plant.set_state({Vector3(2.0, -1.0, 4.0), Matrix3::Identity()}, twist);
  NoisySensor sensor(SensingSettings{}, 1e-3, stage_generator(1, RandomStage::sensing));
  control::PlatformState out;
  sensor.reset(0.0, plant, out);
  EXPECT_TRUE(out.twist.isZero());  // starts from rest
  const double alpha = sensor.filter_gain();
  for (int k = 1; k <= 60; ++k) {
    plant.advance(0.0, 1e-3, 1, VectorX(), {});
    sensor.measure(k * 1e-3, plant, out);
    // v̂_k = (1 − (1 − α)^k)·v for an exact backward difference of uniform motion.
    const double share = 1.0 - std::pow(1.0 - alpha, k);
    EXPECT_LT((out.twist - share * twist).norm(), 1e-9 * twist.norm()) << "k = " << k;
  }
  EXPECT_NEAR(alpha, 1.0 - std::exp(-2.0 * M_PI * 50.0 * 1e-3), 1e-15);
}

TEST(NoisySensor, SameSeedSameDrawsOtherSeedOtherDraws) {
  const auto model = test::standin_robot();
  RigidPlant plant(*model);
  plant.set_state({Vector3(2.0, -1.0, 4.0), Matrix3::Identity()}, TwistVector::Zero());
  SensingSettings settings;
  settings.position_noise = 1e-5;
  auto draws = [&](std::uint64_t seed) {
    NoisySensor sensor(settings, 1e-3, stage_generator(seed, RandomStage::sensing));
    control::PlatformState out;
    sensor.reset(0.0, plant, out);
    sensor.measure(1e-3, plant, out);
    return out.pose.position_world;
  };
  EXPECT_EQ(draws(3), draws(3));
  EXPECT_NE(draws(3), draws(4));
  // The stages' streams differ for one seed.
  EXPECT_NE(stage_generator(3, RandomStage::sensing)(),
            stage_generator(3, RandomStage::perturbation)());
}

TEST(ExactSensor, IsTheTrueState) {
  const auto model = test::standin_robot();
  RigidPlant plant(*model);
  TwistVector twist;
  twist << 0.1, 0.2, 0.3, 0.01, 0.02, 0.03;
  const model::PlatformPose pose{Vector3(2.0, -1.0, 4.0), rotation_from_rpy(Vector3(0.1, 0, 0))};
  plant.set_state(pose, twist);
  ExactSensor sensor;
  control::PlatformState out;
  sensor.reset(0.0, plant, out);
  EXPECT_EQ(out.pose.position_world, pose.position_world);
  EXPECT_EQ(out.pose.rotation, pose.rotation);
  EXPECT_EQ(out.twist, twist);
  EXPECT_EQ(out.pose_vector, pose.to_vector());
  EXPECT_EQ(out.cable_length_changes.size(), 0);  // a rigid plant has no encoders
}

TEST(WinchDrive, TorqueIsRadiusTimesCommandUntilItSaturates) {
  WinchDrive drive(0.05, 100.0);
  VectorX command(3), torque;
  command << 1000.0, 3000.0, -5000.0;
  drive.apply(command, torque);
  EXPECT_DOUBLE_EQ(torque[0], 50.0);
  EXPECT_DOUBLE_EQ(torque[1], 100.0);
  EXPECT_DOUBLE_EQ(torque[2], -100.0);
  EXPECT_THROW(WinchDrive(0.0, 1.0), ArgumentError);
}

TEST(PerturbedRobot, IsTheBaseChangedAsStatedWithAnchorNoiseFromTheSeed) {
  const auto base = test::standin_robot();
  RobotPerturbation p;
  p.mass_scale = 1.1;
  p.inertia_scale = 1.2;
  p.com_shift = Vector3(0.0, 0.02, 0.0);
  p.anchor_noise = 0.005;
  const model::RobotModel a = perturbed_robot(*base, p, 11);
  const model::RobotModel b = perturbed_robot(*base, p, 11);
  const model::RobotModel c = perturbed_robot(*base, p, 12);
  EXPECT_DOUBLE_EQ(a.mass(), 1100.0);
  EXPECT_TRUE(a.inertia_com_platform().isApprox(1.2 * base->inertia_com_platform()));
  EXPECT_TRUE(a.com_platform().isApprox(base->com_platform() + p.com_shift));
  EXPECT_EQ(a.anchors_world(), b.anchors_world());
  EXPECT_NE(a.anchors_world(), c.anchors_world());
  const Matrix3X offsets = a.anchors_world() - base->anchors_world();
  const double rms = std::sqrt(offsets.squaredNorm() / 24.0);
  EXPECT_GT(rms, 0.4 * 0.005);  // 24 draws of σ = 5 mm: the RMS is within a factor 2.5 of σ
  EXPECT_LT(rms, 2.5 * 0.005);
  EXPECT_EQ(a.attachments_platform(), base->attachments_platform());
}

}  // namespace
}  // namespace cdpr::sim

namespace cdpr::sim {
namespace {

// plant.perturb's actuator scales change the truth, not what the controllers know: with twice the
// EA the same holding tensions come from a smaller stretch, T = 2·EA·(l − l0)/l0;
// twice the drum inertia and friction halve, then restore, a drum's response to a torque step.
TEST(RobotAsBuilt, ActuatorScalesChangeTheTrueCablesAndDrums) {
  const auto robot = test::standin_robot();
  PlantSettings nominal;
  nominal.cables = CableSettings{VectorX::Constant(robot->num_cables(), 2e6), 0.0};
  nominal.winches = WinchSettings{};
  PlantSettings scaled = nominal;
  scaled.perturb = RobotPerturbation{};
  scaled.perturb->cable_stiffness_scale = 2.0;
  scaled.perturb->winch_inertia_scale = 2.0;
  RobotAsBuilt a(nominal, robot, 1e-3), b(scaled, robot, 1e-3);
  const model::PlatformPose pose = model::PlatformPose::from_vector(test::paper_trajectory().start);
  for (RobotAsBuilt* r : {&a, &b}) r->loop().plant->set_state(pose, TwistVector::Zero());
  const auto& ea = dynamic_cast<const ElasticPlant&>(*a.loop().plant);
  const auto& eb = dynamic_cast<const ElasticPlant&>(*b.loop().plant);
  const VectorX lengths = model::cable_state(*robot, pose).lengths;
  const VectorX stretch_a = lengths - ea.unstretched_lengths();
  const VectorX stretch_b = lengths - eb.unstretched_lengths();
  for (Eigen::Index i = 0; i < lengths.size(); ++i) {
    const double l0a = lengths[i] - stretch_a[i], l0b = lengths[i] - stretch_b[i];
    const double tension_a = 2e6 * stretch_a[i] / l0a, tension_b = 4e6 * stretch_b[i] / l0b;
    EXPECT_NEAR(tension_b, tension_a, 1e-6 * tension_a) << "cable " << i;
    EXPECT_LT(stretch_b[i], 0.51 * stretch_a[i]) << "cable " << i;
  }
  // One short period with an extra winding torque of 1 N·m on every drum: the drums of twice the
  // inertia turn (to first order) half as far.
  VectorX torque = ea.cable_tensions() * WinchSettings{}.drum_radius;
  torque.array() += 1.0;
  const VectorX torque_b = eb.cable_tensions() * WinchSettings{}.drum_radius + VectorX::Ones(8);
  a.loop().plant->advance(0.0, 1e-5, 1, torque, {});
  b.loop().plant->advance(0.0, 1e-5, 1, torque_b, {});
  const VectorX moved_a = ea.unstretched_lengths() - (lengths - stretch_a);
  const VectorX moved_b = eb.unstretched_lengths() - (lengths - stretch_b);
  EXPECT_NEAR(moved_b[0] / moved_a[0], 0.5, 0.05);
}

}  // namespace
}  // namespace cdpr::sim
