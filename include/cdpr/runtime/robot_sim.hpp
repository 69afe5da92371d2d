#pragma once
//! `cdpr robot-sim`: the scenario's plant (the ideal loop or the robot as built, as
//! `cdpr simulate` builds it) in real time, measured and commanded over UDP
//! (runtime/protocol.hpp) — the robot's end of `cdpr run`, so that the whole chain runs on one
//! machine over loopback.
//!
//! It waits for a controller's start request, then every control period k (t_k = k·T, paced on
//! CLOCK_MONOTONIC from the start): sends the measurement of t_k (sensing and delay of the
//! scenario's plant), waits until the period's end for the command that answers it, and
//! integrates [t_k, t_k + T) with that command held — or, when none came in time, with the last
//! one (a drive holds its set-point; counted as missed). Before the first command it holds the
//! static tensions of the start pose. After the last sample it sends one measurement flagged
//! end-of-run. The record is of the true state, like simulate's. When the process itself falls
//! more than two periods behind its schedule (it was not scheduled), the simulated robot pauses
//! with it: the schedule shifts, instead of a burst of periods on held commands to catch up.
#include <string>

#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"
#include "cdpr/runtime/udp.hpp"

namespace cdpr::runtime {

struct RobotSimSettings {
  double startup_timeout = 60.0;  //!< s to wait for a controller's start request
  bool request_realtime = true;
  int priority = 80;
};

struct RobotSimReport {
  io::RunOutput run;              //!< the true state, as `cdpr simulate` records it
  long long missed_commands = 0;  //!< periods with no command in time (the last one held)
  long long late_commands = 0;    //!< commands that came after their period
  long long stalls = 0;           //!< times it fell > 2 periods behind and paused (see above)
  bool controller_left = false;   //!< the controller said goodbye before the end
  RealtimeSetup realtime;
  std::string controller_address;
};

//! Throws cdpr::Error when no controller asks to start within the startup timeout.
RobotSimReport run_robot_sim(const io::Scenario& scenario, UdpSocket& socket,
                             const RobotSimSettings& settings, void (*log)(const char* line));

}  // namespace cdpr::runtime
