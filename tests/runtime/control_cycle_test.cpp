// The loop body of `cdpr run` (runtime::ControlCycle): it answers a measurement with the
// controller's own command, and turns each unsafe condition into its documented cause.
#include <gtest/gtest.h>

#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/io/scenario_file.hpp"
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

  Measurement no_pose = s.at_reference(0.5, 3);
  no_pose.flags = kHasEncoders;
  EXPECT_EQ(s.cycle.step(no_pose, c), CycleOutcome::safe_stop);
  EXPECT_NE(std::string(s.cycle.cause()).find("no pose"), std::string::npos);

  Measurement wrong = s.at_reference(0.5, 4);
  wrong.cable_count = 6;
  EXPECT_EQ(s.cycle.step(wrong, c), CycleOutcome::safe_stop);
  EXPECT_NE(std::string(s.cycle.cause()).find("protocol mismatch"), std::string::npos);
  // The last good state is still the start's.
  EXPECT_EQ(s.cycle.last_good_time(), 0.0);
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
