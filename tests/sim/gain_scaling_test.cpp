// Gains that scale with the robot (control/pid_plus_tuning.hpp, docs/gains.md): the same
// normalised PID+ response on the 1000 kg stand-in and on a 91 kg platform of different inertia
// gives a stable, similar, unsaturated disturbance rejection; the paper's raw gains, tuned for
// 1000 kg, saturate the light robot (the case a first user hit).
#include <gtest/gtest.h>

#include <algorithm>

#include "cdpr/control/pid_plus_tuning.hpp"
#include "cdpr/sim/record.hpp"
#include "cdpr/sim/simulation.hpp"
#include "sim/paper_setup.hpp"

namespace cdpr::sim {
namespace {

// A 91 kg platform on the stand-in's frame, with its own (not proportionally scaled) inertia
// and tension limits for its weight.
std::shared_ptr<const model::RobotModel> light_robot() {
  model::RobotDescription d = test::standin_description(10.0, 1500.0);
  d.name = "light-91kg";
  d.mass = 91.0;
  d.inertia_com_platform = Vector3(25.0, 12.0, 30.0).asDiagonal();
  return std::make_shared<const model::RobotModel>(d);
}

struct Outcome {
  SimulationStatus status;
  Metrics metrics;
};

// The paper's trajectory with its gust scaled to the platform's mass (the same acceleration).
Outcome run_pid_plus(const std::shared_ptr<const model::RobotModel>& robot,
                     const control::PidPlusGains& gains) {
  const trajectory::LineTrajectory reference(test::paper_trajectory());
  SimulationConfig config = test::paper_simulation();
  for (Disturbance& d : config.disturbances) d.wrench *= robot->mass() / 1000.0;
  control::PidPlusController controller(robot, gains, config.control_period);
  const SimulationResult result = simulate(*robot, reference, controller, config);
  return {result.status, compute_metrics(result.record, config.control_period)};
}

TEST(GainScaling, TheSameNormalisedGainsGiveASimilarResponseOnBothRobots) {
  // ω_n = 2 rad/s, ζ = 0.7: the fastest pole is about 530 1/s on the stand-in and 750 1/s on the
  // light robot (their stiffness spreads λmax/λmin are 190 and 268), inside 2/T = 2000 1/s.
  const control::PidPlusResponse response{2.0, 0.7, 0.1};
  const model::PlatformPose start =
      model::PlatformPose::from_vector(test::paper_trajectory().start);
  const auto heavy = test::standin_robot();
  const auto light = light_robot();
  const Outcome h =
      run_pid_plus(heavy, control::pid_plus_gains_for_response(*heavy, start, response));
  const Outcome l =
      run_pid_plus(light, control::pid_plus_gains_for_response(*light, start, response));
  ASSERT_EQ(h.status, SimulationStatus::completed);
  ASSERT_EQ(l.status, SimulationStatus::completed);
  EXPECT_EQ(h.metrics.saturation.saturated, 0u);
  EXPECT_EQ(l.metrics.saturation.saturated, 0u);
  EXPECT_LT(h.metrics.max_translation_error, 2e-2);
  EXPECT_LT(l.metrics.max_translation_error, 2e-2);
  // Similar: the two error peaks within a factor 1.5 of each other.
  const double ratio = l.metrics.max_translation_error / h.metrics.max_translation_error;
  EXPECT_GT(ratio, 1.0 / 1.5) << h.metrics.max_translation_error << " vs "
                              << l.metrics.max_translation_error;
  EXPECT_LT(ratio, 1.5) << h.metrics.max_translation_error << " vs "
                        << l.metrics.max_translation_error;
}

TEST(GainScaling, ThePapersRawGainsSaturateTheLightRobot) {
  const Outcome l = run_pid_plus(light_robot(), test::paper_pid_plus_gains(8));
  EXPECT_GT(l.metrics.saturation.saturated_fraction(), 0.5);
}

}  // namespace
}  // namespace cdpr::sim
