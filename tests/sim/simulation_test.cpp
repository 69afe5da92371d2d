// simulate() as its header documents it: sampling, zero-order hold, what the record holds, the
// disturbance window, the divergence guard and the argument checks. The controllers here are
// test doubles, so only the simulator is under test.
#include "cdpr/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/actuator.hpp"
#include "cdpr/sim/elastic_plant.hpp"
#include "cdpr/sim/sensor.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "sim/paper_setup.hpp"
#include "support/matrix_compare.hpp"

namespace cdpr::sim {
namespace {

//! Open loop: the min-norm tensions that hold the platform at its reset pose; counts its calls.
class HoldController final : public control::Controller {
 public:
  explicit HoldController(std::shared_ptr<const model::RobotModel> model)
      : model_(std::move(model)) {}
  std::string_view name() const override { return "hold"; }
  double control_period() const override { return period; }
  void reset(double t0, const control::PlatformState& state,
             const trajectory::Trajectory&) override {
    ++resets;
    reset_time = t0;
    reset_pose = state.pose_vector;
    const model::CableState cables = model::cable_state(*model_, state.pose);
    model::DynamicsTerms terms;
    model::compute_mass_and_gravity(*model_, state.pose, terms);
    tension::TensionDistributor distributor(*model_);
    hold_ = VectorX::Zero(model_->num_cables());
    distributor.solve(cables.wrench_matrix, -terms.gravity_wrench, hold_);
  }
  void step(double t, const control::PlatformState&, const trajectory::Trajectory&,
            VectorX& tensions, control::ControlDiagnostics& diagnostics) override {
    times.push_back(t);
    tensions = hold_ * scale;
    diagnostics.qp_iterations = static_cast<int>(times.size());  // to see diagnostics recorded
  }

  int resets = 0;
  double reset_time = -1.0;
  PoseVector reset_pose = PoseVector::Zero();
  std::vector<double> times;
  double scale = 1.0;
  double period = 1e-3;  //!< s, what control_period() declares
  const VectorX& hold() const { return hold_; }

 private:
  std::shared_ptr<const model::RobotModel> model_;
  VectorX hold_;
};

//! Commands the same tensions whatever happens.
class ConstantController final : public control::Controller {
 public:
  explicit ConstantController(VectorX tensions) : tensions_(std::move(tensions)) {}
  std::string_view name() const override { return "constant"; }
  double control_period() const override { return 1e-3; }
  void reset(double, const control::PlatformState&, const trajectory::Trajectory&) override {}
  void step(double, const control::PlatformState&, const trajectory::Trajectory&, VectorX& tensions,
            control::ControlDiagnostics&) override {
    tensions = tensions_;
  }

 private:
  VectorX tensions_;
};

trajectory::LineTrajectory hold_trajectory(double hold) {
  trajectory::LineTrajectoryConfig c = test::paper_trajectory();
  c.goal = c.start;
  c.hold = hold;
  return trajectory::LineTrajectory(c);
}

TEST(DisturbanceAt, SumsTheActiveWrenchesOverHalfOpenWindows) {
  Disturbance a, b;
  a.start = 1.0;
  a.duration = 0.5;
  a.wrench << 1, 2, 3, 4, 5, 6;
  b.start = 1.25;
  b.duration = 1.0;
  b.wrench << 10, 0, 0, 0, 0, -1;
  const std::vector<Disturbance> all{a, b};
  EXPECT_TRUE(test::matrices_near(disturbance_at(all, 0.999), Vector6::Zero(), 0.0));
  EXPECT_TRUE(test::matrices_near(disturbance_at(all, 1.0), a.wrench, 0.0));
  EXPECT_TRUE(test::matrices_near(disturbance_at(all, 1.3), a.wrench + b.wrench, 0.0));
  EXPECT_TRUE(test::matrices_near(disturbance_at(all, 1.5), b.wrench, 0.0));  // a has ended
  EXPECT_TRUE(test::matrices_near(disturbance_at(all, 2.25), Vector6::Zero(), 0.0));
}

TEST(Simulate, SamplesEveryPeriodFromZeroToTheRoundedDuration) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = hold_trajectory(0.5);
  HoldController controller(model);
  SimulationConfig config;
  controller.period = 2e-3;
  config.control_period = 2e-3;
  config.duration = 0.0219;  // K = round(10.95) = 11
  const SimulationResult result = simulate(*model, reference, controller, config);
  EXPECT_EQ(result.status, SimulationStatus::completed);
  ASSERT_EQ(result.record.size(), 12u);
  ASSERT_EQ(controller.times.size(), 12u);
  EXPECT_EQ(controller.resets, 1);
  EXPECT_EQ(controller.reset_time, 0.0);
  for (std::size_t k = 0; k < 12; ++k) {
    EXPECT_DOUBLE_EQ(result.record.time[k], static_cast<double>(k) * 2e-3);
    EXPECT_DOUBLE_EQ(controller.times[k], static_cast<double>(k) * 2e-3);
    EXPECT_EQ(result.record.diagnostics[k].qp_iterations, static_cast<int>(k) + 1);
    EXPECT_GE(result.record.control_time_us[k], 0.0);
  }
  EXPECT_DOUBLE_EQ(result.stop_time, 11 * 2e-3);
  // Default duration: the trajectory's (motion 0 s + hold 0.5 s) → 501 samples at 1 ms.
  HoldController again(model);
  const SimulationResult full = simulate(*model, reference, again, SimulationConfig{});
  EXPECT_EQ(full.record.size(), 501u);
}

TEST(Simulate, StartsAtRestAtTheReferenceStartAndRecordsConsistently) {
  const auto model = test::standin_robot();
  trajectory::LineTrajectoryConfig c = test::paper_trajectory();
  c.start << 2.0, -1.0, 4.0, 0.05, -0.03, 0.1;  // a tilted start, so rotations are exercised
  c.goal = c.start;
  c.hold = 0.2;
  const trajectory::LineTrajectory reference(c);
  HoldController controller(model);
  controller.scale =
      1.002;  // slightly more than the hold: the platform drifts, so rates are non-zero
  const SimulationResult result = simulate(*model, reference, controller, SimulationConfig{});
  const Record& r = result.record;
  ASSERT_EQ(r.size(), 201u);
  EXPECT_TRUE(test::matrices_near(controller.reset_pose, c.start, 1e-12));
  EXPECT_TRUE(test::matrices_near(r.pose[0], c.start, 1e-12));
  EXPECT_TRUE(test::matrices_near(r.twist[0], TwistVector::Zero(), 0.0));
  EXPECT_EQ(r.num_cables, model->num_cables());
  for (std::size_t k = 0; k < r.size(); k += 50) {
    const model::PlatformPose pose = model::PlatformPose::from_vector(r.pose[k]);
    const model::PlatformPose ref = model::PlatformPose::from_vector(r.pose_ref[k]);
    EXPECT_NEAR(r.error_translation[k], (ref.position_world - pose.position_world).norm(), 1e-12);
    EXPECT_NEAR(r.error_rotation[k], rotation_angle(ref.rotation * pose.rotation.transpose()),
                1e-9);
    // l̇ = −Wᵀẋ, and independently the finite difference of the recorded lengths' poses.
    const model::CableState cables = model::cable_state(*model, pose);
    EXPECT_TRUE(test::matrices_near(r.length_rates[k],
                                    -cables.wrench_matrix.transpose() * r.twist[k], 1e-12));
    EXPECT_TRUE(test::matrices_near(r.tensions[k], 1.002 * controller.hold(), 1e-9));
  }
  const VectorX rate_by_difference =
      (model::cable_state(*model, model::PlatformPose::from_vector(r.pose[151])).lengths -
       model::cable_state(*model, model::PlatformPose::from_vector(r.pose[149])).lengths) /
      2e-3;
  EXPECT_TRUE(test::matrices_near(r.length_rates[150], rate_by_difference, 1e-7));
  EXPECT_GT(r.length_rates[150].norm(), 1e-4);
}

TEST(Simulate, GustImpulseChangesTheMomentumByItsIntegral) {
  // Hold tensions balance gravity, so over a short gust the CoM momentum changes by ∫F dt alone
  // (the cable forces change only with the tiny displacement).
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = hold_trajectory(0.2);
  HoldController controller(model);
  SimulationConfig config;
  Disturbance gust;
  gust.start = 0.1;
  gust.duration = 0.01;
  gust.wrench << 300.0, -200.0, 500.0, 0.0, 0.0, 0.0;
  config.disturbances = {gust};
  const SimulationResult result = simulate(*model, reference, controller, config);
  const Record& r = result.record;
  auto com_momentum = [&](std::size_t k) {
    const model::PlatformPose pose = model::PlatformPose::from_vector(r.pose[k]);
    const Vector3 c = pose.rotation * model->com_platform();
    return Vector3(model->mass() * (r.twist[k].head<3>() + r.twist[k].tail<3>().cross(c)));
  };
  EXPECT_LT(com_momentum(100).norm(), 1e-6);  // nothing before the gust
  const Vector3 impulse = gust.wrench.head<3>() * gust.duration;
  EXPECT_TRUE(test::matrices_near(com_momentum(110), impulse, 1e-3 * impulse.norm()));
  EXPECT_TRUE(test::matrices_near(com_momentum(109), 0.9 * impulse, 1e-3 * impulse.norm()));
}

TEST(Simulate, StopsWithAPartialRecordWhenThePlatformFalls) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = hold_trajectory(2.0);
  ConstantController slack(model->tension_min());  // 8 × 100 N against 9.81 kN of weight
  SimulationConfig config;
  config.divergence_translation = 0.5;
  const SimulationResult result = simulate(*model, reference, slack, config);
  EXPECT_EQ(result.status, SimulationStatus::diverged);
  EXPECT_EQ(to_string(result.status), "diverged");
  EXPECT_FALSE(result.message.empty());
  // The reference point falls with |a − g| ≤ 800 N / 1000 kg from the cables plus ≲ 1.5 m/s² from
  // the platform's rotation about its offset CoM: 0.5 m after 0.285 … 0.37 s.
  EXPECT_GT(result.stop_time, std::sqrt(2.0 * 0.5 / (9.81 + 2.5)));
  EXPECT_LT(result.stop_time, std::sqrt(2.0 * 0.5 / (9.81 - 2.5)));
  EXPECT_EQ(result.record.size(),
            static_cast<std::size_t>(std::llround(result.stop_time / 1e-3)) + 1);
  EXPECT_GT(result.record.error_translation.back(), 0.5);
  EXPECT_LE(result.record.error_translation[result.record.size() - 2], 0.5);
}

TEST(Simulate, StopsWhenTheStateIsNotFinite) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = hold_trajectory(1.0);
  ConstantController broken(
      VectorX::Constant(model->num_cables(), std::numeric_limits<double>::quiet_NaN()));
  const SimulationResult result = simulate(*model, reference, broken, SimulationConfig{});
  EXPECT_EQ(result.status, SimulationStatus::diverged);
  EXPECT_NE(result.message.find("not finite"), std::string::npos);
  EXPECT_EQ(result.record.size(), 1u);  // the first sample was finite, the next was not
  EXPECT_EQ(result.stop_time, 0.0);
}

TEST(Simulate, RefusesAControllerBuiltForAnotherPeriod) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = hold_trajectory(0.1);
  HoldController controller(model);
  controller.period = 2e-3;  // the loop runs at the default 1 ms
  EXPECT_THROW(simulate(*model, reference, controller, SimulationConfig{}), ArgumentError);
  controller.period = 1e-3;
  EXPECT_NO_THROW(simulate(*model, reference, controller, SimulationConfig{}));
}

TEST(Simulate, ObserversSeeEveryTickAndProgressComesInTenths) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = hold_trajectory(0.1);
  HoldController controller(model);
  struct Counter final : TickObserver {
    long long ticks = 0;
    bool in_order = true;
    void on_tick(const Tick& tick) override {
      in_order = in_order && tick.index == ticks && tick.command != nullptr;
      ++ticks;
    }
  } counter;
  std::vector<double> fractions;
  ProgressObserver progress([&](const SimulationProgress& p) { fractions.push_back(p.fraction); });
  TickObserver* observers[] = {&counter, &progress};
  const SimulationResult result =
      simulate(*model, reference, controller, SimulationConfig{}, observers);
  EXPECT_EQ(counter.ticks, static_cast<long long>(result.record.size()));
  EXPECT_TRUE(counter.in_order);
  ASSERT_EQ(fractions.size(), 10u);
  EXPECT_NEAR(fractions.back(), 1.0, 1e-12);
}

// A poll that counts its calls and, when asked to, stops the run at its n-th call (as the Python
// binding raises KeyboardInterrupt out of a long control period).
struct CountingPoll final : SubstepPoll {
  long long calls = 0;
  long long stop_at = -1;
  struct Stop {};
  void poll() override {
    if (++calls == stop_at) throw Stop{};
  }
};

TEST(Simulate, TheSubstepPollIsAskedInsideLongControlPeriods) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = hold_trajectory(0.003);  // 4 samples, 3 periods
  HoldController controller(model);
  SimulationConfig config;
  config.substeps = 5 * kSubstepsPerPoll + 7;
  RigidPlant plant(*model);
  IdealActuator actuator;
  ExactSensor sensor;
  CountingPoll poll;
  Loop loop{&plant, &actuator, &sensor, 0, &poll};
  const SimulationResult done = simulate(loop, reference, controller, config);
  EXPECT_EQ(done.status, SimulationStatus::completed);
  // Before sub-steps 1024, 2048, ..., 5120 of each of the 3 periods; never before the first.
  EXPECT_EQ(poll.calls, 3 * 5);
  EXPECT_EQ(plant.substep_poll(), nullptr) << "the loop's poll outlived the run";
  // A poll that throws ends the run inside the first control period: the controller stepped once.
  CountingPoll stopper;
  stopper.stop_at = 2;
  loop.substep_poll = &stopper;
  HoldController stopped(model);
  EXPECT_THROW(simulate(loop, reference, stopped, config), CountingPoll::Stop);
  EXPECT_EQ(stopped.times.size(), 1u);
  EXPECT_EQ(plant.substep_poll(), nullptr);
  // The same run without a poll: bit-identical to the polled one.
  config.substeps = 10;
  loop.substep_poll = nullptr;
  HoldController plain(model);
  const SimulationResult unpolled = simulate(loop, reference, plain, config);
  loop.substep_poll = &poll;
  HoldController polled(model);
  const SimulationResult with_poll = simulate(loop, reference, polled, config);
  EXPECT_EQ(unpolled.record.pose.back(), with_poll.record.pose.back());
}

TEST(Simulate, APlantTooStiffToResolveStopsWithAStatusNotAHang) {
  // A drum of 1e-15 kg*m^2 on EA = 2e6 N cables (issue #27): its cable mode needs over a million
  // sub-steps per millisecond, hours for a run. The loop stops before integrating the first period.
  const auto model = test::standin_robot();
  WinchSettings winch;
  winch.drum_radius = 0.05;
  winch.inertia = 1e-15;
  ElasticPlant plant(*model, {VectorX::Constant(8, 2e6), 0.0}, winch);
  WinchDrive drive(winch.drum_radius, winch.max_torque);
  ExactSensor sensor;
  Loop loop{&plant, &drive, &sensor, 0};
  const trajectory::LineTrajectory reference = hold_trajectory(1.0);
  HoldController controller(model);
  const SimulationResult result = simulate(loop, reference, controller, SimulationConfig{});
  EXPECT_EQ(result.status, SimulationStatus::diverged);
  EXPECT_EQ(result.stop_time, 0.0);
  EXPECT_EQ(controller.times.size(), 1u);
  EXPECT_NE(result.message.find("integration steps per control period"), std::string::npos)
      << result.message;
  EXPECT_GT(plant.substeps_for(1e-3, 10), 10 * kMaxSubstepsPerPeriod) << result.message;
  // advance() itself refuses such a period (a caller stepping the plant by hand).
  EXPECT_THROW(plant.advance(0.0, 1e-3, 10, VectorX::Zero(8), {}), ArgumentError);
}

TEST(Simulate, RejectsAnInvalidConfig) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = hold_trajectory(1.0);
  HoldController controller(model);
  SimulationConfig config;
  config.control_period = 0.0;
  EXPECT_THROW(simulate(*model, reference, controller, config), ArgumentError);
  config = SimulationConfig{};
  config.substeps = 0;
  EXPECT_THROW(simulate(*model, reference, controller, config), ArgumentError);
  config.substeps = kMaxSubstepsPerPeriod + 1;  // hours per control period, resolving nothing
  EXPECT_THROW(simulate(*model, reference, controller, config), ArgumentError);
  EXPECT_EQ(to_string(SimulationStatus::completed), "completed");
}

}  // namespace
}  // namespace cdpr::sim
