#include "cdpr/sim/tick_observer.hpp"

#include <utility>

namespace cdpr::sim {

ProgressObserver::ProgressObserver(std::function<void(const SimulationProgress&)> report)
    : report_(std::move(report)) {}

void ProgressObserver::on_tick(const Tick& tick) {
  if (!report_ || tick.last_index <= 0) return;
  if (tick.index == 0) next_decile_ = 1;
  const long long decile_sample = (tick.last_index * next_decile_) / 10;
  if (tick.index + 1 < decile_sample || next_decile_ > 10) return;
  SimulationProgress progress;
  progress.controller = tick.controller->name();
  progress.fraction = 0.1 * next_decile_;
  progress.time = tick.time;
  progress.duration = tick.duration;
  progress.wall_seconds = tick.wall_seconds;
  report_(progress);
  ++next_decile_;
}

}  // namespace cdpr::sim
