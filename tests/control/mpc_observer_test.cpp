// The MPC's state estimator and disturbance observer (control/mpc_observer.hpp): on the linear
// model itself against a known constant wrench and against its own noise model (the normalised
// estimation error), and in the nonlinear closed loop against the true external wrench (a push plus
// the extra weight of a heavier platform, computed here from the masses) and the true state.
#include "cdpr/control/mpc_observer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "cdpr/control/mpc.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/sensor.hpp"
#include "cdpr/sim/simulation.hpp"
#include "control/mpc_test_support.hpp"
#include "sim/paper_setup.hpp"
#include "support/short_loops.hpp"

namespace cdpr::control {
namespace {

constexpr double kPeriod = 1e-3;

//! The stand-in at rest at the paper's start pose, and its static min-norm tensions.
struct AtRest {
  std::shared_ptr<const model::RobotModel> robot = test::standin_robot();
  PoseVector pose = test::paper_trajectory().start;
  PlatformState state = test::state_at(pose, TwistVector::Zero());
  VectorX tensions;
  AtRest() {
    const model::CableState cables = model::cable_state(*robot, state.pose);
    model::DynamicsTerms terms;
    model::compute_mass_and_gravity(*robot, state.pose, terms);
    tension::TensionDistributor distributor(*robot);
    tensions.resize(robot->num_cables());
    distributor.solve(cables.wrench_matrix, -terms.gravity_wrench, tensions);
  }
};

PlatformState measured_pose(const MpcState& y) {
  PlatformState s = test::state_at(y.head<6>(), TwistVector::Zero());
  return s;
}

TEST(MpcObserver, RejectsBadSettings) {
  const AtRest rest;
  const auto rejects = [&](auto change) {
    MpcObserverSettings s;
    change(s);
    EXPECT_THROW(MpcObserver(*rest.robot, s, kPeriod), ArgumentError);
  };
  rejects([](MpcObserverSettings& s) { s.position_noise = 0.0; });
  rejects([](MpcObserverSettings& s) { s.orientation_noise = -1.0; });
  rejects([](MpcObserverSettings& s) { s.velocity_noise = NAN; });
  rejects([](MpcObserverSettings& s) { s.force_rate = -1.0; });
  rejects([](MpcObserverSettings& s) { s.initial_force_sigma = 0.0; });
  EXPECT_THROW(MpcObserver(*rest.robot, MpcObserverSettings{}, 0.0), ArgumentError);
  MpcObserver observer(*rest.robot, MpcObserverSettings{}, kPeriod);
  observer.reset(rest.state);
  EXPECT_THROW(observer.update(rest.state, VectorX::Zero(3)), ArgumentError);
  // An MPC that is to be offset-free needs the estimate.
  MpcSettings mpc;
  mpc.offset_free = true;
  EXPECT_THROW(MpcController(rest.robot, mpc, kPeriod), ArgumentError);
}

// The linear model itself, exact measurements: the estimate converges to the constant wrench and to
// the true state, from d̂ = 0 and a wrong initial velocity.
TEST(MpcObserver, OnTheLinearModelTheEstimateConvergesToTheConstantWrench) {
  const AtRest rest;
  Discretizer discretizer(*rest.robot, kPeriod);
  DiscreteModel model = discretizer.make_model();
  discretizer.discretize(rest.state, model);
  Vector6 wrench;
  wrench << 100.0, -40.0, -200.0, 30.0, -20.0, 10.0;  // N, N·m
  MpcState truth = mpc_state(rest.state);
  for (int pass = 0; pass < 2; ++pass) {
    MpcObserverSettings settings;
    settings.velocity_noise = pass == 0 ? 0.0 : 1e-4;  // pose only, then pose and twist
    MpcObserver observer(*rest.robot, settings, kPeriod);
    observer.reset(rest.state);
    truth = mpc_state(rest.state);
    truth(7) = 1e-3;  // the filter starts at rest, the truth moves
    for (int k = 0; k < 1000; ++k) {
      truth = model.A * truth + model.B * rest.tensions + model.v + model.Bd * wrench;
      observer.predict(model, rest.tensions);
      PlatformState z = measured_pose(truth);
      z.twist = truth.tail<6>();
      observer.correct(z);
    }
    SCOPED_TRACE(pass == 0 ? "pose measured" : "pose and twist measured");
    EXPECT_LT((observer.disturbance() - wrench).cwiseAbs().maxCoeff(), 1e-3);  // N, N·m
    EXPECT_LT((observer.state().head<6>() - truth.head<6>()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((observer.state().tail<6>() - truth.tail<6>()).cwiseAbs().maxCoeff(), 1e-8);
  }
}

// The linear model driven by the filter's own noise model (white acceleration, a random-walk
// wrench, white pose noise): for each block of the state (position, angles, both velocities,
// force, moment) the squared error over the filter's variance averages to 1 when the gain and the
// covariance are right; a wrong Riccati step, Q or R moves some block off. A PD loop on the true
// state (through W⁺) keeps the linear plant near its rest pose, where the angles' noise is the
// rotation's.
TEST(MpcObserver, OnItsOwnNoiseModelTheErrorMatchesTheCovariance) {
  const AtRest rest;
  Discretizer discretizer(*rest.robot, kPeriod);
  DiscreteModel model = discretizer.make_model();
  discretizer.discretize(rest.state, model);
  const Matrix6X& W = discretizer.cables().wrench_matrix;
  const MatrixX W_pinv = W.transpose() * (W * W.transpose()).inverse();
  const Matrix6& M = discretizer.dynamics().mass_matrix;
  MpcObserverSettings settings;
  settings.position_noise = 1e-4;
  settings.orientation_noise = 2e-4;
  settings.acceleration_noise = 0.3;
  settings.force_rate = 50.0;
  settings.moment_rate = 20.0;
  MpcObserver observer(*rest.robot, settings, kPeriod);
  observer.reset(rest.state);
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal;
  const auto draw3 = [&](double sigma) {
    return Vector3(sigma * normal(random), sigma * normal(random), sigma * normal(random));
  };
  const auto draw6 = [&](double sigma) {
    Vector6 v;
    v << draw3(sigma), draw3(sigma);
    return v;
  };
  const MpcState rest_y = mpc_state(rest.state);
  MpcState truth = rest_y;
  Vector6 wrench;  // the initial errors drawn from the initial covariance
  wrench << draw3(settings.initial_force_sigma), draw3(settings.initial_moment_sigma);
  truth.tail<6>() = draw6(settings.initial_velocity_sigma);
  truth.head<3>() += draw3(settings.position_noise);
  truth.segment<3>(3) += draw3(settings.orientation_noise);
  Eigen::Matrix<double, 18, 1> ratio_sum = Eigen::Matrix<double, 18, 1>::Zero();
  const int steps = 20000, skip = 500;
  for (int k = 0; k < steps; ++k) {
    // ω_n = 10 rad/s, ζ = 1 on every axis of the true state.
    const Vector6 wanted =
        M * (-100.0 * (truth.head<6>() - rest_y.head<6>()) - 20.0 * truth.tail<6>());
    const VectorX tau = rest.tensions + W_pinv * wanted;
    const Vector6 accel = draw6(settings.acceleration_noise);
    truth = model.A * truth + model.B * tau + model.v + model.Bd * wrench;
    truth.head<6>() += 0.5 * kPeriod * model.A.block<6, 6>(0, 6) * accel;
    truth.tail<6>() += kPeriod * accel;
    wrench += Vector6(draw6(1.0).array() *
                      (Vector6() << Vector3::Constant(settings.force_rate),
                       Vector3::Constant(settings.moment_rate))
                          .finished()
                          .array() *
                      std::sqrt(kPeriod));
    observer.predict(model, tau);
    MpcState measured = truth;
    measured.head<3>() += draw3(settings.position_noise);
    measured.segment<3>(3) += draw3(settings.orientation_noise);
    observer.correct(measured_pose(measured));
    if (k < skip) continue;
    ObserverState error;
    error << observer.state() - truth, observer.disturbance() - wrench;
    ratio_sum += error.cwiseAbs2().cwiseQuotient(observer.covariance().diagonal());
  }
  const ObserverState ratio = ratio_sum / (steps - skip);
  const char* blocks[] = {"position",         "angles", "linear velocity",
                          "angular velocity", "force",  "moment"};
  for (int b = 0; b < 6; ++b) {
    const double mean = ratio.segment<3>(3 * b).mean();
    EXPECT_GT(mean, 0.85) << blocks[b] << ": " << ratio.transpose();
    EXPECT_LT(mean, 1.2) << blocks[b] << ": " << ratio.transpose();
  }
}

//! Records, every tick, the true state, the measurement and the MPC observer's estimate.
struct EstimateRecorder final : sim::TickObserver {
  std::vector<double> time;
  std::vector<MpcState> truth, measured, estimated;
  std::vector<Vector6> disturbance;
  void on_tick(const sim::Tick& tick) override {
    const auto* mpc = dynamic_cast<const MpcController*>(tick.controller);
    if (!mpc || !mpc->observer()) return;
    MpcState y;
    y << *tick.true_pose, tick.plant->twist();
    time.push_back(tick.time);
    truth.push_back(y);
    measured.push_back(mpc_state(*tick.measurement));
    estimated.push_back(mpc->observer()->state());
    disturbance.push_back(mpc->observer()->disturbance());
  }
};

//! The stand-in with its mass scaled (the true platform; the MPC keeps the nominal one).
std::shared_ptr<const model::RobotModel> heavier_standin(double mass_scale) {
  model::RobotDescription d = test::standin_description();
  d.mass *= mass_scale;
  return std::make_shared<const model::RobotModel>(d);
}

// The nonlinear closed loop: a 5 % heavier platform and a constant push from 0.5 s, the reference
// held at the start pose. What the observer must find is the wrench the nominal model misses at
// rest: the push plus the extra weight, m_extra·g down at the CoM, i.e. the force [0, 0,
// −m_extra·g] and the moment c_world × that force about the reference point.
TEST(MpcObserver, InTheClosedLoopTheEstimateIsThePushPlusTheExtraWeight) {
  const auto model = test::standin_robot();
  const auto truth_robot = heavier_standin(1.05);
  // Under the sanitizers 1.2 s (the push has acted for 0.7 s; d̂ settles within about 0.3 s).
  const trajectory::LineTrajectory reference =
      test::static_paper_reference(test::loop_seconds(2.0, 1.2));
  sim::SimulationConfig config;
  config.control_period = kPeriod;
  sim::Disturbance push;
  push.start = 0.5;
  push.duration = 10.0;
  push.wrench << 100.0, 0.0, -200.0, 0.0, 0.0, 0.0;
  config.disturbances.push_back(push);
  MpcSettings settings;
  settings.estimator = MpcEstimator::kalman;
  settings.offset_free = true;
  MpcController mpc(model, settings, kPeriod);
  sim::RigidPlant plant(*truth_robot);
  sim::IdealActuator actuator;
  sim::ExactSensor sensor;
  sim::Loop loop{&plant, &actuator, &sensor, 0};
  EstimateRecorder recorder;
  sim::TickObserver* observers[] = {&recorder};
  const sim::SimulationResult run = sim::simulate(loop, reference, mpc, config, observers);
  ASSERT_EQ(run.status, sim::SimulationStatus::completed) << run.message;

  const double extra_mass = 0.05 * model->mass();
  const Vector3 extra_weight(0.0, 0.0, -extra_mass * model->gravity());
  const Vector3 com_world = rotation_from_rpy(test::paper_trajectory().start.tail<3>()) *
                            model->description().com_platform;
  Vector6 expected;
  expected << push.wrench.head<3>() + extra_weight, com_world.cross(extra_weight);
  const Vector6& found = recorder.disturbance.back();
  EXPECT_LT((found - expected).head<3>().cwiseAbs().maxCoeff(), 0.5) << found.transpose();
  EXPECT_LT((found - expected).tail<3>().cwiseAbs().maxCoeff(), 0.5) << found.transpose();
  // The state estimate is the true state (exact measurements).
  const MpcState error = recorder.estimated.back() - recorder.truth.back();
  EXPECT_LT(error.head<6>().cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT(error.tail<6>().cwiseAbs().maxCoeff(), 1e-5);
}

// The nonlinear closed loop with a noisy sensor (100 µm, 100 µrad white pose noise; velocities by
// the sensor's filtered difference), the MPC on the filter's estimate: the estimate is closer to
// the true state than the measurement, for the pose and far more for the twist.
TEST(MpcObserver, WithANoisySensorTheEstimateIsCloserToTheTruthThanTheMeasurement) {
  const auto model = test::standin_robot();
  const trajectory::LineTrajectory reference = test::static_paper_reference(1.0);
  sim::SimulationConfig config;
  config.control_period = kPeriod;
  MpcSettings settings;
  settings.estimator = MpcEstimator::kalman;
  settings.observer.position_noise = 1e-4;
  settings.observer.orientation_noise = 1e-4;
  settings.observer.force_rate = 200.0;
  settings.observer.moment_rate = 200.0;
  MpcController mpc(model, settings, kPeriod);
  sim::RigidPlant plant(*model);
  sim::IdealActuator actuator;
  sim::SensingSettings sensing;
  sensing.position_noise = 1e-4;
  sensing.orientation_noise = 1e-4;
  sim::NoisySensor sensor(sensing, kPeriod, std::mt19937_64(11));
  sim::Loop loop{&plant, &actuator, &sensor, 0};
  EstimateRecorder recorder;
  sim::TickObserver* observers[] = {&recorder};
  const sim::SimulationResult run = sim::simulate(loop, reference, mpc, config, observers);
  ASSERT_EQ(run.status, sim::SimulationStatus::completed) << run.message;
  // RMS over the run after the first 0.2 s (the filters' start), per block of 3 coordinates.
  const auto rms = [&](const std::vector<MpcState>& of, int block) {
    double sum = 0.0;
    int count = 0;
    for (std::size_t k = 0; k < of.size(); ++k) {
      if (recorder.time[k] < 0.2) continue;
      Vector3 e = of[k].segment<3>(3 * block) - recorder.truth[k].segment<3>(3 * block);
      if (block == 1)
        for (int a = 0; a < 3; ++a) e(a) = wrap_angle(e(a));
      sum += e.squaredNorm();
      ++count;
    }
    return std::sqrt(sum / count);
  };
  const char* blocks[] = {"position (m)", "angles (rad)", "linear velocity (m/s)",
                          "angular velocity (rad/s)"};
  double ratio[4];
  for (int b = 0; b < 4; ++b) {
    const double measured = rms(recorder.measured, b), estimated = rms(recorder.estimated, b);
    ratio[b] = estimated / measured;
    std::printf("  %-26s RMS error: measured %.3g, estimated %.3g (x%.3g)\n", blocks[b], measured,
                estimated, ratio[b]);
  }
  EXPECT_LT(ratio[0], 0.4);
  EXPECT_LT(ratio[1], 0.5);
  EXPECT_LT(ratio[2], 0.1);
  EXPECT_LT(ratio[3], 0.15);
}

}  // namespace
}  // namespace cdpr::control
