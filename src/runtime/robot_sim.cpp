#include "cdpr/runtime/robot_sim.hpp"

#include <array>
#include <cmath>
#include <memory>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/runtime/protocol.hpp"
#include "cdpr/sim/delay_line.hpp"
#include "cdpr/sim/recorder.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/robot_as_built.hpp"

namespace cdpr::runtime {

RobotSimReport run_robot_sim(const io::Scenario& scenario, UdpSocket& socket,
                             const RobotSimSettings& settings, void (*log)(const char* line)) {
  RobotSimReport report;
  const sim::SimulationConfig& config = scenario.simulation;
  const std::shared_ptr<const trajectory::Trajectory> reference_ptr = scenario.make_reference();
  const trajectory::Trajectory& reference = *reference_ptr;
  // The loop's stages as io::run_scenario builds them.
  std::unique_ptr<sim::RobotAsBuilt> as_built;
  std::unique_ptr<sim::RigidPlant> rigid;
  sim::IdealActuator ideal_actuator;
  sim::ExactSensor exact_sensor;
  sim::Loop loop;
  if (scenario.plant) {
    as_built =
        std::make_unique<sim::RobotAsBuilt>(*scenario.plant, scenario.robot, config.control_period);
    loop = as_built->loop();
  } else {
    rigid = std::make_unique<sim::RigidPlant>(*scenario.robot);
    loop = sim::Loop{rigid.get(), &ideal_actuator, &exact_sensor, 0};
  }
  sim::Plant& plant = *loop.plant;
  const model::RobotModel& truth = plant.model();
  const int m = truth.num_cables();
  const double period = config.control_period;
  const double duration = config.duration < 0.0 ? reference.duration() : config.duration;
  const long long last_sample = std::llround(duration / period);
  const long long period_ns = std::llround(period * 1e9);

  report.run.controller = "remote";
  report.run.plant_substeps = plant.substeps_for(period, config.substeps);
  sim::SimulationResult& result = report.run.result;
  sim::Record& record = result.record;
  record.num_cables = m;
  const trajectory::TrajectorySample start = reference.sample(0.0);
  plant.set_state({start.pose.head<3>(), start.rotation}, TwistVector::Zero());
  record.has_cable_tensions = plant.cable_tensions().size() == m;
  record.resize(static_cast<std::size_t>(last_sample + 1));
  sim::Recorder recorder(record, truth);

  // Until the first command: the static tensions of the start pose (the robot holds itself).
  VectorX command = VectorX::Zero(m), input = VectorX::Zero(m);
  {
    tension::TensionDistributor distributor(truth, scenario.tension);
    const model::CableState cables = model::cable_state(truth, plant.pose());
    model::DynamicsTerms dyn;
    model::compute_mass_and_gravity(truth, plant.pose(), dyn);
    distributor.solve(cables.wrench_matrix, -dyn.gravity_wrench, command);
  }

  if (settings.request_realtime) {
    report.realtime = request_realtime(settings.priority);
    if (!report.realtime.message.empty() && log != nullptr)
      log(("cdpr: warning: robot-sim: " + report.realtime.message).c_str());
  }
  install_stop_signals();

  std::array<std::byte, kMaxPacketSize + 64> buffer{};
  Command incoming;
  sockaddr_in controller{};
  {
    const long long give_up =
        monotonic_ns() + static_cast<long long>(settings.startup_timeout * 1e9);
    bool hello = false;
    while (!hello) {
      if (stop_requested()) throw Error("robot-sim: interrupted before a controller connected");
      if (!socket.wait_readable_until(give_up) && monotonic_ns() >= give_up)
        throw Error(to_string(socket.local_address()) + ": no controller asked to start within " +
                    format_number(settings.startup_timeout) + " s");
      sockaddr_in from{};
      const std::size_t n = socket.receive(buffer, &from);
      if (n == 0 || n > buffer.size()) continue;
      if (decode(std::span<const std::byte>(buffer.data(), n), incoming) == DecodeStatus::ok &&
          (incoming.flags & kHello) != 0) {
        hello = true;
        controller = from;
      }
    }
  }
  report.controller_address = to_string(controller);
  if (log != nullptr)
    log(("cdpr: robot-sim: controller " + report.controller_address + " connected; running")
            .c_str());

  control::PlatformState measured;
  loop.sensor->reset(0.0, plant, measured);
  sim::DelayLine delay(loop.delay_steps);
  delay.reset(measured);
  Measurement out;
  out.cable_count = m;
  control::ControlDiagnostics diagnostics;  // the controller's are not sent: defaults
  sim::Tick tick;
  tick.last_index = last_sample;
  tick.duration = duration;
  tick.plant = &plant;
  tick.command = &command;
  tick.diagnostics = &diagnostics;
  PoseVector true_pose;
  tick.true_pose = &true_pose;

  long long start_ns = monotonic_ns();
  for (long long k = 0; k <= last_sample; ++k) {
    const double t = static_cast<double>(k) * period;
    if (k > 0) loop.sensor->measure(t, plant, measured);
    const control::PlatformState& state = delay.push(measured);
    out.flags = kHasPose;
    if (k == last_sample) out.flags |= kEndOfRun;
    out.sequence = static_cast<std::uint32_t>(k);
    out.time = t;
    out.pose = state.pose_vector;
    out.twist = state.twist;
    if (state.cable_length_changes.size() == m) {
      out.flags |= kHasEncoders;
      for (int i = 0; i < m; ++i) {
        out.encoders[i] = state.cable_length_changes(i);
        out.encoder_rates[i] = state.cable_length_change_rates(i);
      }
    }
    if (plant.cable_tensions().size() == m) {
      out.flags |= kHasTensions;
      for (int i = 0; i < m; ++i) out.tensions[i] = plant.cable_tensions()(i);
    }
    const std::size_t sent = encode(out, buffer);
    socket.send_to(std::span<const std::byte>(buffer.data(), sent), controller);

    // The command answering this measurement, until the period's end.
    const long long period_end = start_ns + (k + 1) * period_ns;
    bool answered = false;
    while (!answered && !report.controller_left && socket.wait_readable_until(period_end)) {
      for (;;) {
        const std::size_t n = socket.receive(buffer, nullptr);
        if (n == 0) break;
        if (n > buffer.size() ||
            decode(std::span<const std::byte>(buffer.data(), n), incoming) != DecodeStatus::ok ||
            incoming.cable_count != m)
          continue;
        if ((incoming.flags & kGoodbye) != 0) {
          report.controller_left = true;
          break;
        }
        if ((incoming.flags & kHello) != 0) continue;  // repeated start requests
        if (incoming.sequence == out.sequence || (incoming.flags & kSafeStop) != 0) {
          for (int i = 0; i < m; ++i) command(i) = incoming.tensions[i];
          answered = true;
        } else if (incoming.sequence < out.sequence) {
          ++report.late_commands;
        }
      }
    }
    if (stop_requested()) {
      result.status = sim::SimulationStatus::diverged;
      result.message = "robot-sim stopped by a signal at t = " + format_number(t) + " s";
      break;
    }
    if (report.controller_left && !answered) {
      result.status = sim::SimulationStatus::diverged;
      result.message = "the controller ended at t = " + format_number(t) + " s";
      break;
    }
    if (!answered) ++report.missed_commands;

    const model::PlatformPose& pose = plant.pose();
    true_pose = pose.to_vector();
    const trajectory::TrajectorySample ref = reference.sample(t);
    tick.index = k;
    tick.time = t;
    tick.measurement = &state;
    tick.reference = &ref;
    tick.error_translation = (ref.pose.head<3>() - pose.position_world).norm();
    tick.error_rotation = rotation_angle(ref.rotation * pose.rotation.transpose());
    tick.wall_seconds = 1e-9 * static_cast<double>(monotonic_ns() - start_ns);
    recorder.on_tick(tick);
    result.stop_time = t;
    if (!(tick.error_translation <= config.divergence_translation) ||
        !(tick.error_rotation <= config.divergence_rotation)) {
      result.status = sim::SimulationStatus::diverged;
      result.message = "diverged at t = " + format_number(t) + " s";
      break;
    }
    if (k == last_sample) break;
    loop.actuator->apply(command, input);
    try {
      plant.advance(t, period, config.substeps, input, config.disturbances);
    } catch (const ArgumentError& e) {
      result.status = sim::SimulationStatus::diverged;
      result.message = std::string("the platform left the valid workspace after t = ") +
                       format_number(t) + " s: " + e.what();
      break;
    }
    if (!plant.state_is_finite()) {
      result.status = sim::SimulationStatus::diverged;
      result.message = "the plant state is not finite after t = " + format_number(t) + " s";
      break;
    }
    // Behind its own schedule by more than two periods (this process was not scheduled): the
    // simulated robot pauses with it rather than racing through held commands to catch up.
    const long long behind = monotonic_ns() - period_end;
    if (behind > 2 * period_ns) {
      start_ns += behind;
      ++report.stalls;
    }
    sleep_until_ns(start_ns + (k + 1) * period_ns);
  }
  record.resize(recorder.recorded());
  report.run.metrics = sim::compute_metrics(record, period);
  return report;
}

}  // namespace cdpr::runtime
