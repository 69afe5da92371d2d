#include "cdpr/runtime/controller_runner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"

namespace cdpr::runtime {

ControlCycle::ControlCycle(control::Controller& controller, const trajectory::Trajectory& reference,
                           std::shared_ptr<const model::RobotModel> robot,
                           const sim::SimulationConfig& config)
    : controller_(controller),
      reference_(reference),
      robot_(std::move(robot)),
      config_(config),
      m_(robot_->num_cables()),
      duration_(config.duration < 0.0 ? reference.duration() : config.duration),
      tensions_(VectorX::Zero(robot_->num_cables())),
      forward_kinematics_(*robot_),
      estimate_cables_(model::make_cable_state(*robot_)),
      measured_lengths_(VectorX::Zero(robot_->num_cables())),
      estimate_(model::PlatformPose::from_vector(reference.sample(0.0).pose)) {
  state_with_encoders_.cable_length_changes = VectorX::Zero(m_);
  state_with_encoders_.cable_length_change_rates = VectorX::Zero(m_);
  last_good_ = state_;
  // Homing: the encoders read 0 at the start pose (what robot-sim and EncoderSensor do).
  home_lengths_ = model::cable_state(*robot_, estimate_).lengths + robot_->length_offsets();
}

bool ControlCycle::estimate_from_encoders(const Measurement& measurement,
                                          control::PlatformState& s) {
  for (int i = 0; i < m_; ++i) measured_lengths_(i) = home_lengths_(i) + measurement.encoders[i];
  const model::ForwardKinematicsResult& fk = forward_kinematics_.solve(measured_lengths_, estimate_);
  if (!fk.converged) {
    cause_ = fk.status == model::ForwardKinematicsStatus::ill_conditioned
                 ? "measurement out of bounds: the encoder lengths do not determine the pose"
                 : "measurement out of bounds: forward kinematics found no pose for the encoder "
                   "lengths";
    return false;
  }
  estimate_ = fk.pose;
  s.pose = fk.pose;
  s.pose_vector = fk.pose_vector;
  // l̇ = −Wᵀ·ẋ: the twist that best explains the encoder rates (W has full row rank where FK
  // is well conditioned).
  model::compute_cable_state(*robot_, fk.pose, estimate_cables_);
  const auto& W = estimate_cables_.wrench_matrix;
  const Eigen::Map<const VectorX> rates(measurement.encoder_rates, m_);
  const Matrix6 normal = W * W.transpose();
  const Vector6 right = -(W * rates);
  s.twist = normal.ldlt().solve(right);
  return true;
}

void ControlCycle::keep_good(const control::PlatformState& state) {
  // Only what the safe stop uses, so that encoder vectors of another size cause no allocation.
  last_good_.pose = state.pose;
  last_good_.pose_vector = state.pose_vector;
  last_good_.twist = state.twist;
}

CycleOutcome ControlCycle::fail(const char* format, double a, double b) {
  std::snprintf(cause_buffer_, sizeof cause_buffer_, format, a, b);
  cause_ = cause_buffer_;
  return CycleOutcome::safe_stop;
}

bool ControlCycle::to_state(const Measurement& measurement, control::PlatformState*& state) {
  const bool has_pose = (measurement.flags & kHasPose) != 0;
  const bool encoders = (measurement.flags & kHasEncoders) != 0;
  if (!has_pose && !encoders) {
    cause_ = "measurement out of bounds: it has neither a pose nor encoders";
    return false;
  }
  if ((has_pose && (!measurement.pose.allFinite() || !measurement.twist.allFinite())) ||
      !std::isfinite(measurement.time)) {
    cause_ = "measurement out of bounds: a number is not finite";
    return false;
  }
  control::PlatformState& s = encoders ? state_with_encoders_ : state_;
  if (has_pose) {
    s.pose_vector = measurement.pose;
    s.pose = model::PlatformPose::from_vector(measurement.pose);
    s.twist = measurement.twist;
  }
  if (encoders) {
    for (int i = 0; i < m_; ++i) {
      if (!std::isfinite(measurement.encoders[i]) || !std::isfinite(measurement.encoder_rates[i])) {
        cause_ = "measurement out of bounds: an encoder value is not finite";
        return false;
      }
      s.cable_length_changes(i) = measurement.encoders[i];
      s.cable_length_change_rates(i) = measurement.encoder_rates[i];
    }
    if (!has_pose && !estimate_from_encoders(measurement, s)) return false;
  }
  state = &s;
  return true;
}

bool ControlCycle::start(const Measurement& first) {
  if (first.cable_count != m_) {
    fail("protocol mismatch: the robot sends %g cables, the scenario's robot has %g",
         first.cable_count, m_);
    return false;
  }
  control::PlatformState* s = nullptr;
  if (!to_state(first, s)) return false;
  controller_.reset(first.time, *s, reference_);
  keep_good(*s);
  last_good_time_ = first.time;
  return true;
}

CycleOutcome ControlCycle::step(const Measurement& measurement, Command& command) {
  if (measurement.cable_count != m_)
    return fail("protocol mismatch: the robot sends %g cables, the scenario's robot has %g",
                measurement.cable_count, m_);
  control::PlatformState* s = nullptr;
  if (!to_state(measurement, s)) return CycleOutcome::safe_stop;
  const double t = measurement.time;
  const trajectory::TrajectorySample ref = reference_.sample(t);
  const double e_trans = (ref.pose.head<3>() - s->pose.position_world).norm();
  const double e_rot = rotation_angle(ref.rotation * s->pose.rotation.transpose());
  if (!(e_trans <= config_.divergence_translation))
    return fail("measurement out of bounds: translation error %g m beyond the bound %g m", e_trans,
                config_.divergence_translation);
  if (!(e_rot <= config_.divergence_rotation))
    return fail("measurement out of bounds: rotation error %g rad beyond the bound %g rad", e_rot,
                config_.divergence_rotation);
  max_error_ = std::max(max_error_, e_trans);

  diagnostics_ = control::ControlDiagnostics{};
  controller_.step(t, *s, reference_, tensions_, diagnostics_);
  if (diagnostics_.qp_status == qp::Status::infeasible ||
      diagnostics_.qp_status == qp::Status::numerical_failure ||
      diagnostics_.tension_case == tension::TensionCase::failed)
    return fail("solver failure at t = %g s", t);
  const VectorX& lo = robot_->tension_min();
  const VectorX& hi = robot_->tension_max();
  for (int i = 0; i < m_; ++i) {
    const double tolerance = 1e-9 * hi(i);
    if (!(tensions_(i) >= lo(i) - tolerance && tensions_(i) <= hi(i) + tolerance))
      return fail("tension command beyond limits at t = %g s (cable %g)", t, i + 1);
  }
  keep_good(*s);
  last_good_time_ = t;
  command.flags = 0;
  command.cable_count = m_;
  command.sequence = measurement.sequence;
  command.time = t;
  for (int i = 0; i < m_; ++i) command.tensions[i] = tensions_(i);
  const bool end =
      (measurement.flags & kEndOfRun) != 0 || t >= duration_ - 0.5 * config_.control_period;
  return end ? CycleOutcome::completed : CycleOutcome::command;
}

namespace {

//! The receive side of the loop: the newest usable measurement of what is waiting, with the
//! lost and late counts. Allocates nothing.
struct Inbox {
  std::array<std::byte, kMaxPacketSize + 64> buffer{};
  Measurement incoming, newest;
  bool have_sequence = false;
  std::uint32_t last_sequence = 0;
  long long lost = 0, late = 0;
  const char* protocol_error = nullptr;

  //! True when a new measurement is in `newest`.
  bool drain(UdpSocket& socket) {
    bool fresh = false;
    for (;;) {
      const std::size_t n = socket.receive(buffer, nullptr);
      if (n == 0) break;
      const DecodeStatus status =
          n > buffer.size() ? DecodeStatus::not_ours
                            : decode(std::span<const std::byte>(buffer.data(), n), incoming);
      if (status == DecodeStatus::bad_version) {
        protocol_error = "protocol mismatch: the robot speaks another protocol version";
        continue;
      }
      if (status == DecodeStatus::bad_size) {
        protocol_error = "protocol mismatch: a measurement's size does not match its cable count";
        continue;
      }
      if (status != DecodeStatus::ok) continue;
      if (have_sequence && incoming.sequence <= last_sequence) {
        ++late;  // older than one already taken: it came too late for its period
        continue;
      }
      if (fresh) ++late;  // superseded by this newer one in the same wake-up
      if (have_sequence) lost += incoming.sequence - last_sequence - 1;
      have_sequence = true;
      last_sequence = incoming.sequence;
      newest = incoming;
      fresh = true;
    }
    return fresh;
  }
};

const char* signal_cause(int signal) {
  return signal == SIGINT ? "signal SIGINT" : signal == SIGTERM ? "signal SIGTERM" : "signal";
}

}  // namespace

RealtimeReport run_controller(ControlCycle& cycle, UdpSocket& socket, const sockaddr_in& robot,
                              const RunnerSettings& settings,
                              const std::shared_ptr<const model::RobotModel>& robot_model,
                              const tension::TensionSettings& tension,
                              void (*log)(const char* line)) {
  RealtimeReport report;
  report.max_missed_periods = settings.max_missed_periods;
  report.control_period = cycle.control_period();
  const long long period_ns = std::llround(cycle.control_period() * 1e9);
  if (settings.request_realtime) {
    report.realtime = request_realtime(settings.priority);
    if (!report.realtime.message.empty() && log != nullptr)
      log(("cdpr: warning: " + report.realtime.message).c_str());
  }
  install_stop_signals();
  const int m = cycle.num_cables();
  std::array<std::byte, kMaxPacketSize> out{};
  Command command;
  command.cable_count = m;
  Inbox inbox;

  // Every buffer of the loop, sized here.
  const std::size_t capacity =
      static_cast<std::size_t>(std::llround(cycle.duration() / cycle.control_period())) + 1000;
  std::vector<double> compute_us, jitter_us;
  compute_us.reserve(capacity);
  jitter_us.reserve(capacity);

  // The stop is built before the loop, so that stopping costs no allocation or set-up time.
  SafeStop stop(robot_model, settings.safe_stop, tension);
  VectorX tensions = VectorX::Zero(m);

  // The handshake: start requests until the robot's first measurement.
  {
    Command hello;
    hello.flags = kHello;
    hello.cable_count = m;
    const std::size_t n = encode(hello, out);
    const long long give_up =
        monotonic_ns() + static_cast<long long>(settings.startup_timeout * 1e9);
    const long long interval = static_cast<long long>(settings.hello_interval * 1e9);
    long long next_hello = monotonic_ns();
    bool first = false;
    while (!first) {
      if (stop_requested()) throw Error("interrupted before the robot sent a measurement");
      const long long now = monotonic_ns();
      if (now >= give_up)
        throw Error(to_string(robot) + ": no measurement within " +
                    format_number(settings.startup_timeout) + " s of the first start request");
      if (now >= next_hello) {
        socket.send_to(std::span<const std::byte>(out.data(), n), robot);
        next_hello = now + interval;
      }
      socket.wait_readable_until(std::min(next_hello, give_up));
      first = inbox.drain(socket);
    }
  }

  const char* cause = nullptr;
  const bool started = cycle.start(inbox.newest);
  if (!started) cause = cycle.cause();
  long long arrival = monotonic_ns();
  // When this measurement should have arrived: one robot period (the time stamps' difference)
  // after the previous arrival. Measured against the previous arrival, not a fixed origin, so a
  // shift of the robot's schedule (it stalled and resumed) costs one late period, not all after it.
  long long previous_arrival = arrival;
  long long previous_stamp = std::llround(inbox.newest.time * 1e9);
  bool completed = false;
  while (cause == nullptr) {
    // The period: the measurement just received → the command, at once.
    const Measurement& measurement = inbox.newest;
    const long long stamp_ns = std::llround(measurement.time * 1e9);
    const long long expected = previous_arrival + (stamp_ns - previous_stamp);
    previous_arrival = arrival;
    previous_stamp = stamp_ns;
    const CycleOutcome outcome = cycle.step(measurement, command);
    if (outcome == CycleOutcome::safe_stop) {
      cause = cycle.cause();
      break;
    }
    const std::size_t n = encode(command, out);
    socket.send_to(std::span<const std::byte>(out.data(), n), robot);
    const long long sent = monotonic_ns();
    ++report.periods;
    if (sent > expected + period_ns) ++report.deadline_misses;
    if (compute_us.size() < compute_us.capacity()) {
      compute_us.push_back(1e-3 * static_cast<double>(sent - arrival));
      jitter_us.push_back(1e-3 * static_cast<double>(std::llabs(arrival - expected)));
    }
    if (outcome == CycleOutcome::completed) {
      completed = true;
      break;
    }
    // Wait for the next measurement: k periods of silence stop the run.
    const long long silence_deadline = arrival + settings.max_missed_periods * period_ns;
    bool fresh = false;
    while (!fresh) {
      if (stop_requested()) {
        cause = signal_cause(stop_signal());
        break;
      }
      if (!socket.wait_readable_until(silence_deadline)) {
        if (stop_requested()) continue;
        static char silence[96];
        std::snprintf(silence, sizeof silence, "no measurement for %d periods",
                      settings.max_missed_periods);
        cause = silence;
        break;
      }
      arrival = monotonic_ns();
      fresh = inbox.drain(socket);
      if (inbox.protocol_error != nullptr) {
        cause = inbox.protocol_error;
        break;
      }
    }
  }
  report.lost_packets = inbox.lost;
  report.late_packets = inbox.late;
  report.max_translation_error = cycle.max_translation_error();
  report.compute_us = sim::time_statistics(compute_us);
  report.jitter_us = sim::time_statistics(jitter_us);

  Command last;
  last.cable_count = m;
  last.sequence = inbox.last_sequence;
  if (completed) {
    report.stop_reason = "completed";
  } else {
    report.safe_stopped = true;
    report.stop_reason = std::string("safe stop: ") + cause;
  }
  // The safe stop: hold, then ramp to rest, paced by this process's own clock (the robot may be
  // gone), using the measurements that still come. Before any command (the first measurement was
  // unusable) there is nothing to stop: the robot still holds itself.
  if (!completed && started) {
    double t = cycle.last_good_time();
    stop.begin(t, cycle.last_good_state().pose, cycle.last_good_state().twist, tensions);
    report.safe_stop_time = t;
    report.safe_stop_ramp = stop.ramp_duration();
    long long next = monotonic_ns();
    for (;;) {
      last.flags = kSafeStop;
      last.time = t;
      for (int i = 0; i < m; ++i) last.tensions[i] = tensions(i);
      const std::size_t n = encode(last, out);
      socket.send_to(std::span<const std::byte>(out.data(), n), robot);
      ++report.safe_stop_commands;
      if (stop.finished(t)) break;
      next += period_ns;
      socket.wait_readable_until(next);
      sleep_until_ns(next);
      control::PlatformState* measured = nullptr;
      if (inbox.drain(socket) && !cycle.to_state(inbox.newest, measured)) measured = nullptr;
      t += cycle.control_period();
      last.sequence = inbox.last_sequence;
      stop.command(t, measured, tensions);
    }
    report.safe_stop_feasible = stop.feasible();
  }
  last.flags = kGoodbye;
  const std::size_t n = encode(last, out);
  socket.send_to(std::span<const std::byte>(out.data(), n), robot);
  return report;
}

std::string realtime_json(const RealtimeReport& r, const std::string& controller,
                          const std::string& robot_url) {
  const auto stats = [](const sim::TimeStatistics& s) {
    return nlohmann::ordered_json{{"median", s.median}, {"p99", s.p99}, {"max", s.max}};
  };
  nlohmann::ordered_json j;
  j["periods"] = r.periods;
  j["deadline_misses"] = r.deadline_misses;
  j["lost_packets"] = r.lost_packets;
  j["late_packets"] = r.late_packets;
  j["compute_us"] = stats(r.compute_us);
  j["jitter_us"] = stats(r.jitter_us);
  j["stop_reason"] = r.stop_reason;
  j["controller"] = controller;
  j["robot"] = robot_url;
  j["control_period"] = r.control_period;
  j["max_missed_periods"] = r.max_missed_periods;
  j["sched_fifo"] = r.realtime.fifo;
  j["memory_locked"] = r.realtime.memory_locked;
  j["max_translation_error"] = r.max_translation_error;
  if (r.safe_stopped)
    j["safe_stop"] = {{"time", r.safe_stop_time},
                      {"ramp_duration", r.safe_stop_ramp},
                      {"feasible", r.safe_stop_feasible},
                      {"commands", r.safe_stop_commands}};
  return j.dump(2) + "\n";
}

}  // namespace cdpr::runtime
