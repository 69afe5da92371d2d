#include "cdpr/sim/simulation.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "cdpr/core/error.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/plant.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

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

Vector6 disturbance_at(const std::vector<Disturbance>& disturbances, double t) {
  Vector6 wrench = Vector6::Zero();
  for (const Disturbance& d : disturbances)
    if (t >= d.start && t < d.start + d.duration) wrench += d.wrench;
  return wrench;
}

namespace {

void validate(const SimulationConfig& config) {
  if (!(config.control_period > 0.0) || !std::isfinite(config.control_period))
    throw ArgumentError(
        "simulate: control_period must be a positive finite number of seconds, got " +
        format_number(config.control_period));
  if (config.substeps < 1)
    throw ArgumentError("simulate: substeps must be at least 1, got " +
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
}

}  // namespace

SimulationResult simulate(const model::RobotModel& model, const trajectory::Trajectory& reference,
                          control::Controller& controller, const SimulationConfig& config) {
  validate(config);
  const double period = config.control_period;
  const double duration = config.duration < 0.0 ? reference.duration() : config.duration;
  const long long last_sample = std::llround(duration / period);  // K
  const auto num_samples = static_cast<std::size_t>(last_sample + 1);
  const int m = model.num_cables();

  SimulationResult result;
  Record& record = result.record;
  record.num_cables = m;
  record.resize(num_samples);  // every buffer allocated here, filled in place below

  // Start at rest at the reference's t = 0 pose.
  const trajectory::TrajectorySample start = reference.sample(0.0);
  Plant plant(model);
  plant.set_state({start.pose.head<3>(), start.rotation}, TwistVector::Zero());

  model::CableState cables = model::make_cable_state(model);
  VectorX tensions = VectorX::Zero(m);
  control::ControlDiagnostics diagnostics;
  {
    const control::PlatformState state0 = control::make_state(plant.pose(), plant.twist());
    controller.reset(0.0, state0, reference);
  }

  using Clock = std::chrono::steady_clock;
  const Clock::time_point wall_start = Clock::now();
  int next_progress_decile = 1;

  std::size_t recorded = 0;
  for (long long k = 0; k <= last_sample; ++k) {
    const double t = static_cast<double>(k) * period;
    if (!plant.state_is_finite()) {
      result.status = SimulationStatus::diverged;
      std::ostringstream os;
      os << "the plant state is not finite at t = " << format_number(t) << " s";
      result.message = os.str();
      break;
    }
    const control::PlatformState state = control::make_state(plant.pose(), plant.twist());
    const trajectory::TrajectorySample ref = reference.sample(t);

    diagnostics = control::ControlDiagnostics{};
    const Clock::time_point before = Clock::now();
    controller.step(t, state, reference, tensions, diagnostics);
    const Clock::time_point after = Clock::now();
    if (tensions.size() != m)
      throw ArgumentError("simulate: controller " + std::string(controller.name()) + " returned " +
                          std::to_string(tensions.size()) + " tensions for " + std::to_string(m) +
                          " cables");

    const auto i = static_cast<std::size_t>(k);
    record.time[i] = t;
    record.pose[i] = state.pose_vector;
    record.pose_ref[i] = ref.pose;
    record.twist[i] = state.twist;
    record.error_translation[i] = (ref.pose.head<3>() - state.pose.position_world).norm();
    record.error_rotation[i] = rotation_angle(ref.rotation * state.pose.rotation.transpose());
    record.tensions[i] = tensions;
    model::compute_cable_state(model, state.pose, cables);
    model::cable_length_rates(cables, state.twist, record.length_rates[i]);
    record.diagnostics[i] = diagnostics;
    record.control_time_us[i] = std::chrono::duration<double, std::micro>(after - before).count();
    recorded = i + 1;
    result.stop_time = t;

    // Divergence guard on the recorded sample (the record shows the offending error).
    if (!(record.error_translation[i] <= config.divergence_translation) ||
        !(record.error_rotation[i] <= config.divergence_rotation)) {
      result.status = SimulationStatus::diverged;
      std::ostringstream os;
      os << "diverged at t = " << format_number(t) << " s: translation error "
         << format_number(record.error_translation[i]) << " m (bound "
         << format_number(config.divergence_translation) << "), rotation error "
         << format_number(record.error_rotation[i]) << " rad (bound "
         << format_number(config.divergence_rotation) << ")";
      result.message = os.str();
      break;
    }
    if (k == last_sample) break;  // no plant step after the last sample
    try {
      plant.advance(t, period, config.substeps, tensions, config.disturbances);
    } catch (const ArgumentError& e) {
      // The kinematics refuse a pose where an attachment point reached its drawing point: the
      // platform has run into the frame, which is a divergence of the loop, not a caller's error.
      result.status = SimulationStatus::diverged;
      result.message = std::string("the platform left the valid workspace after t = ") +
                       format_number(t) + " s: " + e.what();
      break;
    }

    if (config.on_progress && last_sample > 0) {
      const long long decile_sample = (last_sample * next_progress_decile) / 10;
      if (k + 1 >= decile_sample && next_progress_decile <= 10) {
        SimulationProgress progress;
        progress.controller = controller.name();
        progress.fraction = 0.1 * next_progress_decile;
        progress.time = t + period;
        progress.duration = duration;
        progress.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
        config.on_progress(progress);
        ++next_progress_decile;
      }
    }
  }
  record.resize(recorded);
  return result;
}

}  // namespace cdpr::sim
