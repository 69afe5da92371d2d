#pragma once
//! The closed loop (Drake's Simulator idea: a config struct in, a status and a record out). The CLI,
//! the studies and any binding call exactly simulate().
//!
//! One control tick k (t_k = k·T):  measure the plant state → controller.step(t_k) → tensions held
//! over [t_k, t_k + T) (zero-order hold) → the plant integrates eq. (1) with RK4 in `substeps`
//! equal steps, disturbance wrenches evaluated at each sub-step's midpoint and held over it.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "cdpr/control/controller.hpp"
#include "cdpr/sim/record.hpp"

namespace cdpr::sim {

//! A wrench at the platform reference point, world frame, over [start, start + duration).
struct Disturbance {
  double start = 0.0;     //!< s
  double duration = 0.0;  //!< s
  Vector6 wrench = Vector6::Zero();  //!< [N; N·m]
};

struct SimulationConfig {
  double control_period = 1e-3;  //!< s
  int substeps = 10;             //!< RK4 steps of the plant per control period
  double duration = -1.0;        //!< s; < 0: the trajectory's duration (motion + hold)
  std::vector<Disturbance> disturbances;
  //! Divergence guard: the run stops with SimulationStatus::diverged when the translation error
  //! exceeds this (m), the rotation error exceeds divergence_rotation (rad), or the state is not
  //! finite.
  double divergence_translation = 1.0;
  double divergence_rotation = 1.0;
  //! Called after each tenth of the run (the library never prints; the CLI shows these on long
  //! runs). Empty: not called.
  std::function<void(const struct SimulationProgress&)> on_progress;
};

//! Where a run is, for progress reports.
struct SimulationProgress {
  std::string_view controller;
  double fraction = 0.0;      //!< of the samples done, 0.1 … 1
  double time = 0.0;          //!< simulated time reached, s
  double duration = 0.0;      //!< simulated time in all, s
  double wall_seconds = 0.0;  //!< since the loop started
};

enum class SimulationStatus {
  completed,  //!< ran to the end
  diverged,   //!< stopped early: error or state out of bounds (record is partial)
};

std::string_view to_string(SimulationStatus status);

struct SimulationResult {
  SimulationStatus status = SimulationStatus::completed;
  double stop_time = 0.0;  //!< s, time of the last recorded sample
  std::string message;     //!< why it stopped, when it did not complete
  Record record;
};

//! Runs the closed loop from rest at the trajectory's start pose. Throws cdpr::ArgumentError on an
//! invalid config (non-positive period, substeps < 1).
SimulationResult simulate(const model::RobotModel& model, const trajectory::Trajectory& reference,
                          control::Controller& controller, const SimulationConfig& config);

//! Disturbance wrench at time t (sum of the active ones).
Vector6 disturbance_at(const std::vector<Disturbance>& disturbances, double t);

}  // namespace cdpr::sim
