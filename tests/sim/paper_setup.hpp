#pragma once
//! The paper's disturbance study (scenarios/paper_disturbance.yaml on
//! robots/hephaestus_standin.yaml), built in code from the numbers of those files so the control
//! and sim tests do not depend on the file loaders. Keep in step with the two YAML files. The robot
//! and the trajectory are support/standin.hpp's.
#include <memory>

#include "cdpr/control/pid_plus.hpp"
#include "cdpr/control/sliding_mode.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/robot_model.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/simulation.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "support/standin.hpp"

namespace cdpr::test {

//! The paper trajectory's start pose held for `hold` s: a static reference.
inline trajectory::LineTrajectory static_paper_reference(double hold = 3.0) {
  trajectory::LineTrajectoryConfig c = paper_trajectory();
  c.goal = c.start;
  c.hold = hold;
  return trajectory::LineTrajectory(c);
}

inline sim::SimulationConfig paper_simulation() {
  sim::SimulationConfig c;
  c.control_period = 1e-3;
  sim::Disturbance gust;
  gust.start = 2.0;
  gust.duration = 0.1;
  gust.wrench << 55.0, 55.0, 550.0, 0.0, 0.0, 0.0;
  c.disturbances.push_back(gust);
  return c;
}

inline control::PidPlusGains paper_pid_plus_gains(int num_cables) {
  return {VectorX::Constant(num_cables, 71400.0), VectorX::Constant(num_cables, 71400.0),
          VectorX::Constant(num_cables, 71400.0)};
}

inline control::SlidingModeGains paper_smc_gains() {
  control::SlidingModeGains g;
  g.ce.setConstant(2.0e-3);
  g.cd.setConstant(36.0);
  g.q.setConstant(40.0);
  g.k.setConstant(0.2);
  g.boundary_translation = 6.0e-4;
  g.boundary_rotation = 0.5;
  return g;
}

//! Closed loop from an arbitrary initial state (simulate() always starts at rest on the reference):
//! the same tick as simulate(), errors e_trans (m) and e_rot (rad) per sample.
struct LoopErrors {
  std::vector<double> translation, rotation;
  std::vector<VectorX> tensions;
};

inline LoopErrors run_loop_from(const model::RobotModel& model, control::Controller& controller,
                                const trajectory::Trajectory& reference,
                                const model::PlatformPose& pose0, const TwistVector& twist0,
                                double duration, double period = 1e-3) {
  sim::RigidPlant plant(model);
  plant.set_state(pose0, twist0);
  controller.reset(0.0, control::make_state(pose0, twist0), reference);
  VectorX tensions = VectorX::Zero(model.num_cables());
  control::ControlDiagnostics diagnostics;
  LoopErrors out;
  const long long samples = std::llround(duration / period);
  for (long long k = 0; k <= samples; ++k) {
    const double t = static_cast<double>(k) * period;
    const control::PlatformState state = control::make_state(plant.pose(), plant.twist());
    controller.step(t, state, reference, tensions, diagnostics);
    const trajectory::TrajectorySample ref = reference.sample(t);
    out.translation.push_back((ref.pose.head<3>() - state.pose.position_world).norm());
    out.rotation.push_back(rotation_angle(ref.rotation * state.pose.rotation.transpose()));
    out.tensions.push_back(tensions);
    plant.advance(t, period, 10, tensions, {});
  }
  return out;
}

}  // namespace cdpr::test
