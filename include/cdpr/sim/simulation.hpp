#pragma once
//! The closed loop (Drake's Simulator idea: a config struct in, a status and a record out). The
//! CLI, the studies and any binding call exactly simulate().
//!
//! One control tick k (t_k = k·T), each stage swappable (docs/architecture.md):
//!
//!   true state ─► Sensor ─► DelayLine ─► controller.step(t_k) ─► tension command
//!        ▲                                                              │
//!        └── Plant.advance over [t_k, t_k + T) ◄── Actuator ◄───────────┘
//!   TickObservers (recorder, progress, QP dump) see each tick between the step and the advance.
//!
//! The plant holds the true robot, the controller its own model. The ideal loop (RigidPlant,
//! IdealActuator, ExactSensor, no delay) is the paper's: the exact state at once, the tensions
//! held over the period (zero-order hold), eq. (1) integrated by RK4 in `substeps` steps with
//! the disturbance wrenches evaluated at each sub-step's midpoint and held over it.
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "cdpr/control/controller.hpp"
#include "cdpr/sim/actuator.hpp"
#include "cdpr/sim/disturbance.hpp"
#include "cdpr/sim/plant.hpp"
#include "cdpr/sim/record.hpp"
#include "cdpr/sim/sensor.hpp"
#include "cdpr/sim/tick_observer.hpp"

namespace cdpr::sim {

struct SimulationConfig {
  double control_period = 1e-3;  //!< s
  int substeps = 10;             //!< RK4 steps per control period (at least; ≤ 100000)
  double duration = -1.0;        //!< s; < 0: the trajectory's duration (motion + hold)
  std::vector<Disturbance> disturbances;
  //! Divergence guard: the run stops with SimulationStatus::diverged when the translation error
  //! exceeds this (m), the rotation error exceeds divergence_rotation (rad), or the state is not
  //! finite.
  double divergence_translation = 1.0;
  double divergence_rotation = 1.0;
};

//! The divergence guard scaled to a robot (m): a tenth of its frame's size (the diagonal of the
//! bounding box of its anchors), at most 1 m (the guard of the paper's robots, whose frames
//! are 10 m and more). A scenario without `divergence.translation` gets this.
double default_divergence_translation(const model::RobotModel& model);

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

//! The stages of one loop (the caller owns them; they must outlive simulate()).
struct Loop {
  Plant* plant = nullptr;        //!< required
  Actuator* actuator = nullptr;  //!< required
  Sensor* sensor = nullptr;      //!< required
  int delay_steps = 0;           //!< control periods between a measurement and its tension
  //! Asked by the plant inside long control periods (Plant::set_substep_poll); may be nullptr.
  SubstepPoll* substep_poll = nullptr;
};

//! Runs the closed loop from rest at the trajectory's start pose; the record holds the true
//! state. Throws cdpr::ArgumentError on an invalid config (non-positive period, substeps outside
//! [1, kMaxSubstepsPerPeriod], negative delay) or a controller designed for another control
//! period. A period whose plant needs more than kMaxSubstepsPerPeriod integration steps stops the
//! run (SimulationStatus::diverged, the message says why) before it is integrated.
SimulationResult simulate(Loop& loop, const trajectory::Trajectory& reference,
                          control::Controller& controller, const SimulationConfig& config,
                          std::span<TickObserver* const> observers = {});

//! The ideal loop on `model` (a RigidPlant, exact measurement at once).
SimulationResult simulate(const model::RobotModel& model, const trajectory::Trajectory& reference,
                          control::Controller& controller, const SimulationConfig& config,
                          std::span<TickObserver* const> observers = {});

}  // namespace cdpr::sim
