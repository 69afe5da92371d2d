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

namespace {

double share(std::size_t steps, std::size_t samples) {
  return samples == 0 ? 0.0 : static_cast<double>(steps) / static_cast<double>(samples);
}

std::string steps_text(std::size_t steps, std::size_t samples) {
  return std::to_string(steps) + " of " + std::to_string(samples) + " steps (" +
         percent(share(steps, samples)) + ")";
}

std::string meters_text(double value) {
  char text[48];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

}  // namespace

std::string bound_warning(const Metrics& metrics) {
  const std::size_t samples = metrics.saturation.samples;
  if (samples == 0 || share(metrics.tension_max_steps, samples) < kOnLimitShareWarning) return {};
  return "a tension command sat on tau_max in " + steps_text(metrics.tension_max_steps, samples) +
         "; on tau_min or tau_max in " + std::to_string(metrics.bound_steps) +
         " (bound_steps in metrics.json): there the controller had no tension left to pull with";
}

std::string rate_limit_warning(const Metrics& metrics) {
  const std::size_t samples = metrics.saturation.samples;
  if (!metrics.has_rate_cap || samples == 0 ||
      share(metrics.rate_limited_steps, samples) < kOnLimitShareWarning)
    return {};
  return "a tension command changed at the rate cap (max_tension_rate) in " +
         steps_text(metrics.rate_limited_steps, samples) +
         ": the controller could not change its tensions as fast as it wanted";
}

std::string tracking_lost_warning(const Metrics& metrics, const SimulationConfig& config) {
  const double trans_limit = kTrackingLostShare * config.divergence_translation;
  const double rot_limit = kTrackingLostShare * config.divergence_rotation;
  if (!(metrics.max_translation_error >= trans_limit) && !(metrics.max_rotation_error >= rot_limit))
    return {};
  // Beyond the guard the run stopped as diverged, and says so itself.
  if (metrics.max_translation_error > config.divergence_translation ||
      metrics.max_rotation_error > config.divergence_rotation)
    return {};
  return "tracking lost: max translation error " + meters_text(metrics.max_translation_error) +
         " m, max rotation error " + meters_text(metrics.max_rotation_error) + " rad, at least " +
         percent(kTrackingLostShare) + " of the divergence guard (" +
         meters_text(config.divergence_translation) + " m, " +
         meters_text(config.divergence_rotation) +
         " rad; scenario key divergence): the run did not do its task, whatever its status";
}

std::string cable_over_max_warning(const Metrics& metrics) {
  if (!metrics.has_cable_tensions || metrics.cable_over_max_steps == 0) return {};
  return "the cables pulled beyond tau_max in " +
         steps_text(metrics.cable_over_max_steps, metrics.saturation.samples) +
         " (max cable tension " + meters_text(metrics.max_cable_tension) +
         " N, while the commands stayed within their limits): the real cables carried more "
         "than the commands say";
}

std::vector<std::string> run_warnings(const Metrics& metrics, const SimulationConfig& config) {
  std::vector<std::string> out;
  for (std::string line :
       {saturation_warning(metrics.saturation), bound_warning(metrics), rate_limit_warning(metrics),
        tracking_lost_warning(metrics, config), cable_over_max_warning(metrics),
        step_time_warning(metrics.control_time_us, config.control_period)})
    if (!line.empty()) out.push_back(std::move(line));
  return out;
}

std::vector<std::string> run_warnings(const Metrics& metrics, double control_period) {
  SimulationConfig config;
  config.control_period = control_period;
  return run_warnings(metrics, config);
}

}  // namespace cdpr::sim
