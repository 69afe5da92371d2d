#pragma once
//! Warnings about a finished run that its numbers alone do not make obvious: a controller that
//! spent much of the run on the tension limits, or one too slow for its control period. The
//! library only words them; the CLI prints each as a `cdpr: warning:` line.
#include <string>
#include <vector>

#include "cdpr/sim/record.hpp"

namespace cdpr::sim {

//! A run is called saturated from this share of its steps on (tension distribution fell back or
//! the safety net clipped): beyond it the controller no longer does what its gains say.
inline constexpr double kSaturatedShareWarning = 0.10;

//! One line when at least kSaturatedShareWarning of the steps saturated, else "".
std::string saturation_warning(const SaturationCounts& counts);

//! One line when the median controller step time exceeds the control period (s), i.e. the
//! controller could not run in real time on this machine; else "".
std::string step_time_warning(const TimeStatistics& control_time_us, double control_period);

//! Both of the above that apply, in that order.
std::vector<std::string> run_warnings(const Metrics& metrics, double control_period);

}  // namespace cdpr::sim
