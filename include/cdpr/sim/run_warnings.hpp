#pragma once
//! Warnings about a finished run that its numbers alone do not make obvious: a controller that
//! spent much of the run on the tension limits, or one too slow for its control period. The
//! library only words them; the CLI prints each as a `cdpr: warning:` line.
#include <string>
#include <vector>

#include "cdpr/sim/record.hpp"
#include "cdpr/sim/simulation.hpp"

namespace cdpr::sim {

//! A run is called saturated from this share of its steps on (tension distribution fell back or
//! the safety net clipped): beyond it the controller no longer does what its gains say.
inline constexpr double kSaturatedShareWarning = 0.10;

//! One line when at least kSaturatedShareWarning of the steps saturated, else "".
std::string saturation_warning(const SaturationCounts& counts);

//! One line when the median controller step time exceeds the control period (s), i.e. the
//! controller could not run in real time on this machine; else "".
std::string step_time_warning(const TimeStatistics& control_time_us, double control_period);

//! A run is called on its limits from this share of its steps on: steps with a command on τmax
//! (Metrics::tension_max_steps) or on the rate cap (rate_limited_steps). Lower than the
//! saturation threshold: the MPC plans onto these limits without falling back or clipping, and 1 %
//! of a run there (the shipped strong gust: 9 % on 14 kN) is already what the user must know.
//! Steps on τmin alone do not warn: a minimum-tension distribution puts slack-side cables there
//! on purpose, on every shipped robot.
inline constexpr double kOnLimitShareWarning = 0.01;

//! One line when at least kOnLimitShareWarning of the steps had a command on τmax (naming
//! bound_steps, the steps on either bound, too), else "".
std::string bound_warning(const Metrics& metrics);

//! One line when at least kOnLimitShareWarning of the steps had a command change on the rate cap
//! (rate_limited_steps), else "".
std::string rate_limit_warning(const Metrics& metrics);

//! Tracking is called lost from this share of the divergence guard on (docs/interfaces.md,
//! "divergence"): a run that completes with errors this large did not do its task.
inline constexpr double kTrackingLostShare = 0.1;

//! One line when the max translation or rotation error reached kTrackingLostShare of the guard of
//! `config` (divergence_translation, divergence_rotation) without passing it, else "" (a run past
//! the guard stopped as diverged, which its own message says).
std::string tracking_lost_warning(const Metrics& metrics, const SimulationConfig& config);

//! One line when some cable's tension at the platform exceeded its τmax (an elastic plant: the
//! commands stayed within their limits, the cables did not), else "".
std::string cable_over_max_warning(const Metrics& metrics);

//! Every warning above that applies: saturation, bounds, rate cap, tracking lost, cables over
//! τmax, step time (against config.control_period), in that order.
std::vector<std::string> run_warnings(const Metrics& metrics, const SimulationConfig& config);

//! The same with the default divergence guard and this control period (s).
std::vector<std::string> run_warnings(const Metrics& metrics, double control_period);

}  // namespace cdpr::sim
