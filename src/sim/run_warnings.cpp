#include "cdpr/sim/run_warnings.hpp"

#include <cstdio>
#include <utility>

namespace cdpr::sim {
namespace {

std::string percent(double fraction) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100.0 * fraction);
  return text;
}

}  // namespace

std::string saturation_warning(const SaturationCounts& counts) {
  if (counts.samples == 0 || counts.saturated_fraction() < kSaturatedShareWarning) return {};
  return "saturated in " + std::to_string(counts.saturated) + " of " +
         std::to_string(counts.samples) + " steps (" + percent(counts.saturated_fraction()) +
         "; tension distribution fell back in " + std::to_string(counts.tension_fallback) +
         ", safety net clipped " + std::to_string(counts.clipped) +
         "): the tensions sit on their limits and the gains no longer act as designed; "
         "smaller gains, or gains scaled to this robot (docs/gains.md), may help";
}

std::string step_time_warning(const TimeStatistics& control_time_us, double control_period) {
  const double period_us = control_period * 1e6;
  if (!(control_time_us.median > period_us)) return {};
  char text[160];
  std::snprintf(text, sizeof text,
                "the median controller step took %.0f us, longer than the control period of "
                "%.0f us",
                control_time_us.median, period_us);
  return std::string(text) + ": this controller could not run in real time on this machine";
}

std::vector<std::string> run_warnings(const Metrics& metrics, double control_period) {
  std::vector<std::string> out;
  for (std::string line : {saturation_warning(metrics.saturation),
                           step_time_warning(metrics.control_time_us, control_period)})
    if (!line.empty()) out.push_back(std::move(line));
  return out;
}

}  // namespace cdpr::sim
