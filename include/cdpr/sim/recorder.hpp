#pragma once
//! The observer that writes each tick into the run's Record (preallocated: no allocation per tick).
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/record.hpp"
#include "cdpr/sim/tick_observer.hpp"

namespace cdpr::sim {

class Recorder final : public TickObserver {
 public:
  //! `record` must already be resized to the run's samples (it must outlive the recorder);
  //! `true_model` is the plant's robot (the length rates are of the true cables).
  Recorder(Record& record, const model::RobotModel& true_model);
  void on_tick(const Tick& tick) override;

  std::size_t recorded() const { return recorded_; }

 private:
  Record& record_;
  const model::RobotModel& model_;
  model::CableState cables_;
  std::size_t recorded_ = 0;
};

}  // namespace cdpr::sim
