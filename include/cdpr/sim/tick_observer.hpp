#pragma once
//! What sees every tick of the loop, read-only: the recorder, progress reports, the QP dump.
//! Nothing an observer does is timed as control.
#include <functional>
#include <string_view>

#include "cdpr/control/controller.hpp"
#include "cdpr/sim/plant.hpp"
#include "cdpr/trajectory/trajectory_sample.hpp"

namespace cdpr::sim {

//! One tick k, after the controller's step and before the plant advances.
struct Tick {
  long long index = 0;        //!< k
  long long last_index = 0;   //!< K, the index of the run's last sample
  double time = 0.0;          //!< t_k, s
  double duration = 0.0;      //!< of the whole run, s
  double wall_seconds = 0.0;  //!< since the loop started
  const control::Controller* controller = nullptr;
  const Plant* plant = nullptr;                         //!< the true state
  const control::PlatformState* measurement = nullptr;  //!< what the controller was given
  const trajectory::TrajectorySample* reference = nullptr;
  const PoseVector* true_pose = nullptr;  //!< the plant's pose as [x y z r p y]
  const VectorX* command = nullptr;       //!< the tension command, N
  const control::ControlDiagnostics* diagnostics = nullptr;
  double error_translation = 0.0;  //!< of the true pose, m
  double error_rotation = 0.0;     //!< of the true pose, rad
  double control_time_us = 0.0;    //!< wall time of controller.step
};

class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void on_tick(const Tick& tick) = 0;
};

//! Where a run is, for progress reports.
struct SimulationProgress {
  std::string_view controller;
  double fraction = 0.0;      //!< of the samples done, 0.1 … 1
  double time = 0.0;          //!< simulated time reached, s
  double duration = 0.0;      //!< simulated time in all, s
  double wall_seconds = 0.0;  //!< since the loop started
};

//! Calls `report` after each tenth of the run (the library never prints; the CLI shows these).
class ProgressObserver final : public TickObserver {
 public:
  explicit ProgressObserver(std::function<void(const SimulationProgress&)> report);
  void on_tick(const Tick& tick) override;

 private:
  std::function<void(const SimulationProgress&)> report_;
  int next_decile_ = 1;
};

}  // namespace cdpr::sim
