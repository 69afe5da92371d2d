#include "cdpr/sim/recorder.hpp"

namespace cdpr::sim {

Recorder::Recorder(Record& record, const model::RobotModel& true_model)
    : record_(record), model_(true_model), cables_(model::make_cable_state(true_model)) {}

void Recorder::on_tick(const Tick& tick) {
  const auto i = static_cast<std::size_t>(tick.index);
  const Plant& plant = *tick.plant;
  record_.time[i] = tick.time;
  record_.pose[i] = *tick.true_pose;
  record_.pose_ref[i] = tick.reference->pose;
  record_.twist[i] = plant.twist();
  record_.error_translation[i] = tick.error_translation;
  record_.error_rotation[i] = tick.error_rotation;
  record_.tensions[i] = *tick.command;
  model::compute_cable_state(model_, plant.pose(), cables_);
  model::cable_length_rates(cables_, plant.twist(), record_.length_rates[i]);
  record_.diagnostics[i] = *tick.diagnostics;
  record_.control_time_us[i] = tick.control_time_us;
  if (record_.has_cable_tensions) record_.cable_tensions[i] = plant.cable_tensions();
  if (record_.has_cable_sags) record_.cable_sags[i] = plant.cable_sags();
  recorded_ = i + 1;
}

}  // namespace cdpr::sim
