#include "cdpr/io/preflight_policy.hpp"

#include <cstdio>

#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "cdpr/trajectory/trajectory.hpp"

namespace cdpr::io {

namespace {

std::string newtons(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g N", value);
  return text;
}

// An elastic cable at τ ≤ 0 is slack: it pulls nothing, and the plant's stiffness about the
// start pose is gone. The controllers command the scenario robot's limits, so those decide.
void check_slack_elastic_cables(const Scenario& scenario, PreflightDecision& decision) {
  if (!scenario.plant || !scenario.plant->cables) return;
  const model::RobotModel& robot = *scenario.robot;
  int unloaded = -1;
  for (int i = 0; i < robot.num_cables(); ++i)
    if (robot.tension_min()[i] <= 0.0) {
      unloaded = i;
      break;
    }
  if (unloaded < 0) return;

  // The tensions the controllers start from: the min-norm static ones at the start pose.
  const trajectory::TrajectorySample start = scenario.make_reference()->sample(0.0);
  const model::PlatformPose pose{start.pose.head<3>(), start.rotation};
  model::CableState cables = model::make_cable_state(robot);
  model::DynamicsTerms dynamics;
  model::compute_cable_state(robot, pose, cables);
  model::compute_mass_and_gravity(robot, pose, dynamics);
  tension::TensionDistributor distributor(robot, scenario.tension);
  VectorX tensions(robot.num_cables());
  (void)distributor.solve(cables.wrench_matrix, -dynamics.gravity_wrench, tensions);
  for (int i = 0; i < robot.num_cables(); ++i) {
    const double limit = robot.tension_min()[i];
    if (limit <= 0.0 && tensions[i] <= limit + 1e-9 * robot.tension_max()[i]) {
      decision.refused = true;
      decision.refusal = "pre-flight: cables[" + std::to_string(i) +
                         "] starts slack: its static tension at the start is " +
                         newtons(tensions[i]) + " (tension.min " + newtons(limit) +
                         ") and plant.cables makes it elastic, so it carries no load; set "
                         "tension.min > 0 (e.g. cdpr import caspr --tension-min)";
      return;
    }
  }
  decision.warnings.push_back("pre-flight: cables[" + std::to_string(unloaded) + "]: tension.min " +
                              newtons(robot.tension_min()[unloaded]) +
                              " with elastic cables (plant.cables): a cable commanded to its "
                              "lower limit goes slack (did you mean tension.min > 0?)");
}

}  // namespace

PreflightDecision preflight_scenario(const Scenario& scenario) {
  PreflightDecision decision;
  // Interference: a scenario that gives `clearance` refuses cables closer than it (crossing
  // cables too); without it a finding is a warning (docs/geometry.md, "Interference").
  analysis::PreflightSettings settings;
  settings.min_cable_clearance = scenario.clearance;
  settings.refuse_interference = scenario.clearance_given;
  decision.report = analysis::preflight(*scenario.robot, *scenario.make_reference(),
                                        scenario.tension, settings);
  if (!decision.report.interference_warning.empty())
    decision.warnings.push_back("pre-flight: " + decision.report.interference_warning +
                                " (give the scenario a `clearance` to refuse this)");
  switch (decision.report.verdict) {
    case analysis::PreflightVerdict::ok:
      break;
    case analysis::PreflightVerdict::thin_margin:
      decision.warnings.push_back("pre-flight: " + decision.report.summary());
      break;
    case analysis::PreflightVerdict::refused:
      decision.refused = true;
      decision.refusal = "pre-flight: " + decision.report.summary();
      return decision;
  }
  check_slack_elastic_cables(scenario, decision);
  return decision;
}

}  // namespace cdpr::io
