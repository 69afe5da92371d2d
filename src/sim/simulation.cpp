#include "cdpr/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "cdpr/core/error.hpp"
#include "cdpr/sim/delay_line.hpp"
#include "cdpr/sim/recorder.hpp"
#include "cdpr/sim/rigid_plant.hpp"

namespace cdpr::sim {

std::string_view to_string(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::completed:
      return "completed";
    case SimulationStatus::diverged:
      return "diverged";
  }
  return "unknown";
}

double default_divergence_translation(const model::RobotModel& model) {
  const Matrix3X& anchors = model.anchors_world();
  if (anchors.cols() == 0) return 1.0;
  const double frame_size = (anchors.rowwise().maxCoeff() - anchors.rowwise().minCoeff()).norm();
  return std::min(1.0, 0.1 * frame_size);
}

namespace {

void validate(const SimulationConfig& config, const control::Controller& controller, int delay) {
  if (!(config.control_period > 0.0) || !std::isfinite(config.control_period))
    throw ArgumentError(
        "simulate: control_period must be a positive finite number of seconds, got " +
        format_number(config.control_period));
  if (config.substeps < 1 || config.substeps > kMaxSubstepsPerPeriod)
    throw ArgumentError("simulate: substeps must be in [1, " +
                        std::to_string(kMaxSubstepsPerPeriod) + "], got " +
                        std::to_string(config.substeps));
  if (std::isnan(config.duration) || std::isinf(config.duration))
    throw ArgumentError("simulate: duration must be finite, got " + format_number(config.duration));
  if (!(config.divergence_translation > 0.0) || !(config.divergence_rotation > 0.0))
    throw ArgumentError("simulate: divergence bounds must be positive");
  for (std::size_t i = 0; i < config.disturbances.size(); ++i) {
    const Disturbance& d = config.disturbances[i];
    if (!std::isfinite(d.start) || !(d.duration >= 0.0) || !std::isfinite(d.duration) ||
        !d.wrench.allFinite())
      throw ArgumentError("simulate: disturbances[" + std::to_string(i) +
                          "] needs a finite start, a finite duration >= 0 and a finite wrench");
  }
  if (delay < 0)
    throw ArgumentError("simulate: delay_steps must be >= 0, got " + std::to_string(delay));
  // A discrete law (PID+'s integral, the MPC's prediction) is wrong at another period.
  const double designed = controller.control_period();
  if (!(std::abs(designed - config.control_period) <= 1e-12 * config.control_period))
    throw ArgumentError("simulate: controller " + std::string(controller.name()) +
                        " was built for a control period of " + format_number(designed) +
                        " s, the loop runs at " + format_number(config.control_period) + " s");
}

}  // namespace

SimulationResult simulate(Loop& loop, const trajectory::Trajectory& reference,
                          control::Controller& controller, const SimulationConfig& config,
                          std::span<TickObserver* const> observers) {
  if (loop.plant == nullptr || loop.actuator == nullptr || loop.sensor == nullptr)
    throw ArgumentError("simulate: the loop needs a plant, an actuator and a sensor");
  validate(config, controller, loop.delay_steps);
  Plant& plant = *loop.plant;
  // The loop's poll while this run lasts, the plant's own again after (also when a poll throws).
  struct PollScope {
    Plant& plant;
    SubstepPoll* before;
    ~PollScope() { plant.set_substep_poll(before); }
  } poll_scope{plant, plant.substep_poll()};
  if (loop.substep_poll != nullptr) plant.set_substep_poll(loop.substep_poll);
  const double period = config.control_period;
  const double duration = config.duration < 0.0 ? reference.duration() : config.duration;
  const long long last_sample = std::llround(duration / period);  // K
  const auto num_samples = static_cast<std::size_t>(last_sample + 1);
  const int m = plant.model().num_cables();

  SimulationResult result;
  Record& record = result.record;
  record.num_cables = m;
  // Start at rest at the reference's t = 0 pose.
  const trajectory::TrajectorySample start = reference.sample(0.0);
  plant.set_state({start.pose.head<3>(), start.rotation}, TwistVector::Zero());
  record.has_cable_tensions = plant.cable_tensions().size() == m;
  record.has_cable_sags = plant.cable_sags().size() == m;
  record.resize(num_samples);  // every buffer allocated here, filled in place below
  Recorder recorder(record, plant.model());

  VectorX tensions = VectorX::Zero(m);
  VectorX input = VectorX::Zero(m);
  control::ControlDiagnostics diagnostics;
  control::PlatformState measured;
  loop.sensor->reset(0.0, plant, measured);
  DelayLine delay(loop.delay_steps);
  delay.reset(measured);
  controller.reset(0.0, measured, reference);

  using Clock = std::chrono::steady_clock;
  const Clock::time_point wall_start = Clock::now();

  Tick tick;
  tick.last_index = last_sample;
  tick.duration = duration;
  tick.controller = &controller;
  tick.plant = &plant;
  tick.command = &tensions;
  tick.diagnostics = &diagnostics;
  PoseVector true_pose;
  tick.true_pose = &true_pose;

  for (long long k = 0; k <= last_sample; ++k) {
    const double t = static_cast<double>(k) * period;
    if (!plant.state_is_finite()) {
      result.status = SimulationStatus::diverged;
      std::ostringstream os;
      os << "the plant state is not finite at t = " << format_number(t) << " s";
      result.message = os.str();
      break;
    }
    if (k > 0) loop.sensor->measure(t, plant, measured);
    const control::PlatformState& state = delay.push(measured);
    const trajectory::TrajectorySample ref = reference.sample(t);

    diagnostics = control::ControlDiagnostics{};
    const Clock::time_point before = Clock::now();
    controller.step(t, state, reference, tensions, diagnostics);
    const Clock::time_point after = Clock::now();
    if (tensions.size() != m)
      throw ArgumentError("simulate: controller " + std::string(controller.name()) + " returned " +
                          std::to_string(tensions.size()) + " tensions for " + std::to_string(m) +
                          " cables");

    // Errors are of the true pose, whatever the controller measured.
    const model::PlatformPose& truth = plant.pose();
    true_pose = truth.to_vector();
    tick.index = k;
    tick.time = t;
    tick.measurement = &state;
    tick.reference = &ref;
    tick.error_translation = (ref.pose.head<3>() - truth.position_world).norm();
    tick.error_rotation = rotation_angle(ref.rotation * truth.rotation.transpose());
    tick.control_time_us = std::chrono::duration<double, std::micro>(after - before).count();
    tick.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
    recorder.on_tick(tick);
    for (TickObserver* observer : observers) observer->on_tick(tick);
    result.stop_time = t;

    // Divergence guard on the recorded sample (the record shows the offending error).
    if (!(tick.error_translation <= config.divergence_translation) ||
        !(tick.error_rotation <= config.divergence_rotation)) {
      result.status = SimulationStatus::diverged;
      std::ostringstream os;
      os << "diverged at t = " << format_number(t) << " s: translation error "
         << format_number(tick.error_translation) << " m (bound "
         << format_number(config.divergence_translation) << "), rotation error "
         << format_number(tick.error_rotation) << " rad (bound "
         << format_number(config.divergence_rotation) << ")";
      result.message = os.str();
      break;
    }
    if (k == last_sample) break;  // no plant step after the last sample
    loop.actuator->apply(tensions, input);
    // A mode too fast to resolve (a stiff cable on an almost massless drum) would make this one
    // period take hours: stop, and say why.
    if (const int substeps = plant.substeps_for(period, config.substeps);
        substeps > kMaxSubstepsPerPeriod) {
      result.status = SimulationStatus::diverged;
      result.message = "the plant needs " +
                       (substeps == std::numeric_limits<int>::max() ? std::string("over 2e9")
                                                                    : std::to_string(substeps)) +
                       " integration steps per control period after t = " + format_number(t) +
                       " s to resolve its fastest mode, above the limit of " +
                       std::to_string(kMaxSubstepsPerPeriod) +
                       " (a cable too stiff for its drum's inertia; see docs/plant.md)";
      break;
    }
    try {
      plant.advance(t, period, config.substeps, input, config.disturbances);
    } catch (const ArgumentError& e) {
      // The kinematics refuse a pose where an attachment point reached its drawing point: the
      // platform has run into the frame, which is a divergence of the loop, not a caller's error.
      result.status = SimulationStatus::diverged;
      result.message = std::string("the platform left the valid workspace after t = ") +
                       format_number(t) + " s: " + e.what();
      break;
    }
  }
  record.resize(recorder.recorded());
  return result;
}

SimulationResult simulate(const model::RobotModel& model, const trajectory::Trajectory& reference,
                          control::Controller& controller, const SimulationConfig& config,
                          std::span<TickObserver* const> observers) {
  RigidPlant plant(model);
  IdealActuator actuator;
  ExactSensor sensor;
  Loop loop{&plant, &actuator, &sensor, 0};
  return simulate(loop, reference, controller, config, observers);
}

}  // namespace cdpr::sim
