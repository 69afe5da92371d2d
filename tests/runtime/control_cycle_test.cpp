// The loop body of `cdpr run` (runtime::ControlCycle): it answers a measurement with the
// controller's own command, and turns each unsafe condition into its documented cause.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/runtime/controller_runner.hpp"
#include "support/paths.hpp"

namespace cdpr::runtime {
namespace {

struct CycleSetup {
  io::Scenario scenario = io::load_scenario(test::example_scenario());
  std::shared_ptr<const trajectory::Trajectory> reference = scenario.make_reference();
  std::unique_ptr<control::Controller> controller = io::make_controller(scenario, "smc");
  ControlCycle cycle{*controller, *reference, scenario.robot, scenario.simulation};

  Measurement at_reference(double t, std::uint32_t sequence) const {
    Measurement m;
    m.flags = kHasPose;
    m.cable_count = scenario.robot->num_cables();
    m.sequence = sequence;
    m.time = t;
    m.pose = reference->sample(t).pose;
    return m;
  }
};

TEST(ControlCycle, AnswersWithTheControllersCommandAndEchoesTheSequence) {
  CycleSetup s;
  ASSERT_TRUE(s.cycle.start(s.at_reference(0.0, 7)));
  // The same controller, reset and stepped the same way outside the cycle.
  auto twin = io::make_controller(s.scenario, "smc");
  const Measurement first = s.at_reference(0.0, 7);
  const control::PlatformState state =
      control::make_state(model::PlatformPose::from_vector(first.pose), TwistVector::Zero());
  control::PlatformState with_angles = state;
  with_angles.pose_vector = first.pose;
  twin->reset(0.0, with_angles, *s.reference);
  VectorX expected;
  control::ControlDiagnostics d;
  twin->step(0.0, with_angles, *s.reference, expected, d);
  Command c;
  ASSERT_EQ(s.cycle.step(first, c), CycleOutcome::command);
  EXPECT_EQ(c.sequence, 7u);
  EXPECT_EQ(c.time, 0.0);
  ASSERT_EQ(c.cable_count, 8);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(c.tensions[i], expected(i));
}

TEST(ControlCycle, TheLastSampleOrAnEndFlagCompletesTheRun) {
  CycleSetup s;
  ASSERT_TRUE(s.cycle.start(s.at_reference(0.0, 0)));
  Command c;
  Measurement end = s.at_reference(1.0, 1);
  end.flags |= kEndOfRun;
  EXPECT_EQ(s.cycle.step(end, c), CycleOutcome::completed);
  EXPECT_EQ(s.cycle.step(s.at_reference(s.cycle.duration(), 2), c), CycleOutcome::completed);
}

TEST(ControlCycle, UnsafeMeasurementsStopWithTheirCause) {
  CycleSetup s;
  ASSERT_TRUE(s.cycle.start(s.at_reference(0.0, 0)));
  Command c;
  Measurement far = s.at_reference(0.5, 1);
  far.pose(2) += 1.5;  // beyond the scenario's 1 m divergence bound
  EXPECT_EQ(s.cycle.step(far, c), CycleOutcome::safe_stop);
  EXPECT_NE(std::string(s.cycle.cause()).find("measurement out of bounds: translation error 1.5"),
            std::string::npos)
      << s.cycle.cause();

  Measurement nan = s.at_reference(0.5, 2);
  nan.twist(1) = std::nan("");
  EXPECT_EQ(s.cycle.step(nan, c), CycleOutcome::safe_stop);
  EXPECT_NE(std::string(s.cycle.cause()).find("not finite"), std::string::npos);

  Measurement nothing = s.at_reference(0.5, 3);
  nothing.flags = 0;
  EXPECT_EQ(s.cycle.step(nothing, c), CycleOutcome::safe_stop);
  EXPECT_NE(std::string(s.cycle.cause()).find("neither a pose nor encoders"), std::string::npos);

  Measurement unreachable = s.at_reference(0.5, 3);
  unreachable.flags = kHasEncoders;
  for (int i = 0; i < 8; ++i) unreachable.encoders[i] = 50.0 * (i % 2 == 0 ? 1 : -1);
  EXPECT_EQ(s.cycle.step(unreachable, c), CycleOutcome::safe_stop);
  EXPECT_NE(std::string(s.cycle.cause()).find("forward kinematics"), std::string::npos)
      << s.cycle.cause();

  Measurement wrong = s.at_reference(0.5, 4);
  wrong.cable_count = 6;
  EXPECT_EQ(s.cycle.step(wrong, c), CycleOutcome::safe_stop);
  EXPECT_NE(std::string(s.cycle.cause()).find("protocol mismatch"), std::string::npos);
  // The last good state is still the start's.
  EXPECT_EQ(s.cycle.last_good_time(), 0.0);
}

// A robot without a tracker sends encoders alone: the cycle finds the pose by forward
// kinematics from the homed lengths and the twist from the encoder rates, and the controller
// then commands exactly what it commands given that pose and twist.
TEST(ControlCycle, EncodersAloneGiveThePoseAndTwistByForwardKinematics) {
  CycleSetup s;
  ASSERT_TRUE(s.cycle.start(s.at_reference(0.0, 0)));
  const model::RobotModel& robot = *s.scenario.robot;
  const model::CableState home =
      model::cable_state(robot, model::PlatformPose::from_vector(s.reference->sample(0.0).pose));
  PoseVector x = s.reference->sample(0.4).pose;
  x += (PoseVector() << 2e-3, -1e-3, 1.5e-3, 2e-3, -1e-3, 3e-3).finished();  // off the reference
  const TwistVector twist = (TwistVector() << 0.02, -0.01, 0.03, 0.01, 0.02, -0.015).finished();
  const model::PlatformPose pose = model::PlatformPose::from_vector(x);
  const model::CableState now = model::cable_state(robot, pose);
  const VectorX rates = -now.wrench_matrix.transpose() * twist;
  Measurement m = s.at_reference(0.4, 1);
  m.flags = kHasEncoders;
  m.pose.setConstant(std::nan(""));  // not valid, not read
  for (int i = 0; i < 8; ++i) {
    m.encoders[i] = now.lengths(i) - home.lengths(i);
    m.encoder_rates[i] = rates(i);
  }
  control::PlatformState* state = nullptr;
  ASSERT_TRUE(s.cycle.to_state(m, state)) << s.cycle.cause();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(state->pose_vector(i), x(i), 1e-9) << "pose " << i;
    EXPECT_NEAR(state->twist(i), twist(i), 1e-9) << "twist " << i;
  }
  Command c;
  ASSERT_EQ(s.cycle.step(m, c), CycleOutcome::command) << s.cycle.cause();
  EXPECT_NEAR(s.cycle.last_good_state().pose_vector(2), x(2), 1e-9);
}

TEST(UdpAddress, ParsesNumericIpv4AndRefusesTheRest) {
  const sockaddr_in a = parse_udp_address("udp://127.0.0.1:47000", "--robot");
  EXPECT_EQ(to_string(a), "udp://127.0.0.1:47000");
  for (const char* bad : {"tcp://127.0.0.1:1", "udp://localhost:1", "udp://127.0.0.1",
                          "udp://127.0.0.1:70000", "udp://127.0.0.1:x"})
    EXPECT_THROW(parse_udp_address(bad, "--robot"), InputError) << bad;
}

}  // namespace
}  // namespace cdpr::runtime
