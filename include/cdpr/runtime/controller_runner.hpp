#pragma once
//! `cdpr run`: one controller at its control period against a robot over UDP
//! (runtime/protocol.hpp), with the safe stop of runtime/safe_stop.hpp and the per-period
//! statistics of DIR/realtime.json (docs/deployment.md).
//!
//! The robot is the clock: each measurement wakes the loop, which steps the controller at the
//! measurement's time stamp and answers at once. ControlCycle is that loop body — decode checks,
//! the controller's step, the safety checks — and allocates nothing after start().
#include <memory>
#include <string>
#include <vector>

#include "cdpr/control/controller.hpp"
#include "cdpr/model/forward_kinematics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/runtime/protocol.hpp"
#include "cdpr/runtime/safe_stop.hpp"
#include "cdpr/runtime/udp.hpp"
#include "cdpr/sim/record.hpp"
#include "cdpr/sim/simulation.hpp"

namespace cdpr::runtime {

struct RunnerSettings {
  //! k: this many control periods without a measurement trigger the safe stop (CLI
  //! --max-missed-periods).
  int max_missed_periods = 10;
  double startup_timeout = 30.0;  //!< s to wait for the robot's first measurement
  double hello_interval = 0.05;   //!< s between start requests while waiting
  bool request_realtime = true;   //!< try SCHED_FIFO and mlockall
  int priority = 80;              //!< SCHED_FIFO priority
  SafeStopSettings safe_stop;
};

//! What one measurement led to.
enum class CycleOutcome {
  command,    //!< a command to send; the loop goes on
  completed,  //!< a command to send; the run has reached its end
  safe_stop,  //!< no command of the controller: stop safely (cause in ControlCycle::cause())
};

class ControlCycle {
 public:
  //! `robot`: the controllers' robot; `config`: the scenario's period, duration and divergence
  //! bounds (a measurement farther than those from the reference is out of bounds).
  ControlCycle(control::Controller& controller, const trajectory::Trajectory& reference,
               std::shared_ptr<const model::RobotModel> robot, const sim::SimulationConfig& config);

  //! Resets the controller with the first measurement. May allocate; returns false (cause set)
  //! when that measurement is not usable.
  bool start(const Measurement& first);
  //! The loop body: one measurement → the command answering it. Allocates nothing.
  CycleOutcome step(const Measurement& measurement, Command& command);

  //! Why the loop must stop (valid after step() returned safe_stop); static storage or this
  //! object's buffer, no allocation.
  const char* cause() const { return cause_; }
  const control::PlatformState& last_good_state() const { return last_good_; }
  double last_good_time() const { return last_good_time_; }
  double duration() const { return duration_; }                     //!< s, the run's length
  double control_period() const { return config_.control_period; }  //!< s
  double max_translation_error() const { return max_error_; }       //!< of the measured pose, m
  int num_cables() const { return m_; }

  //! Fills `state` from a measurement's pose, twist and encoders; false (cause set) when a
  //! number is not finite, or when it has neither a pose nor encoders. A measurement with
  //! encoders and no pose (a robot without a tracker) gets its pose by forward kinematics from
  //! the home lengths (the controllers' model at the reference's start pose, where the encoders
  //! were homed) plus the encoders, warm-started from the last estimate, and its twist from the
  //! encoder rates through l̇ = −Wᵀ·ẋ (least squares); a pose FK does not find is out of bounds.
  bool to_state(const Measurement& measurement, control::PlatformState*& state);

 private:
  CycleOutcome fail(const char* format, double a = 0.0, double b = 0.0);
  //! The pose and twist of an encoders-only measurement into `s`; false (cause set) when FK
  //! does not find a well-determined pose.
  bool estimate_from_encoders(const Measurement& measurement, control::PlatformState& s);
  void keep_good(const control::PlatformState& state);

  control::Controller& controller_;
  const trajectory::Trajectory& reference_;
  std::shared_ptr<const model::RobotModel> robot_;
  sim::SimulationConfig config_;
  int m_;
  double duration_;
  control::PlatformState state_, state_with_encoders_, last_good_;
  double last_good_time_ = 0.0;
  VectorX tensions_;
  control::ControlDiagnostics diagnostics_;
  double max_error_ = 0.0;
  const char* cause_ = "";
  char cause_buffer_[256] = {0};
  // Encoders without a pose (see to_state); sized in the constructor, nothing allocated after.
  model::ForwardKinematics forward_kinematics_;
  model::CableState estimate_cables_;
  VectorX home_lengths_, measured_lengths_;
  model::PlatformPose estimate_;
};

struct RealtimeReport {
  long long periods = 0;  //!< measurements answered by the controller
  long long deadline_misses = 0;
  long long lost_packets = 0;
  long long late_packets = 0;
  sim::TimeStatistics compute_us, jitter_us;
  std::string stop_reason;  //!< "completed" or "safe stop: CAUSE"
  bool safe_stopped = false;
  RealtimeSetup realtime;
  int max_missed_periods = 0;
  double control_period = 0.0;
  double max_translation_error = 0.0;  //!< of the measured pose, m
  // The safe stop, when there was one.
  double safe_stop_time = 0.0;  //!< the last good measurement's time stamp, s
  double safe_stop_ramp = 0.0;  //!< T_s, s
  bool safe_stop_feasible = true;
  long long safe_stop_commands = 0;
};

//! The whole run: the start handshake (start requests until the first measurement), the loop,
//! the safe stop when needed. Throws cdpr::Error when no measurement comes within the startup
//! timeout (nothing ran: no safe stop). `log` gets the lines for stderr.
RealtimeReport run_controller(ControlCycle& cycle, UdpSocket& socket, const sockaddr_in& robot,
                              const RunnerSettings& settings,
                              const std::shared_ptr<const model::RobotModel>& robot_model,
                              const tension::TensionSettings& tension,
                              void (*log)(const char* line));

//! realtime.json of a report.
std::string realtime_json(const RealtimeReport& report, const std::string& controller,
                          const std::string& robot_url);

}  // namespace cdpr::runtime
