#pragma once
//! The limits a scenario file's loader puts on sizes that decide memory and run time, for code
//! that edits a loaded Scenario (Python's setters): the same rule and the same message, so an edit
//! cannot reach a run the file could not describe (a 1e9 s record, a 100 000-step MPC).
#include <string>

namespace cdpr::io {

//! A run records at most this many control samples (duration / control_period).
inline constexpr double kMaxRunControlSamples = 1e6;

//! Largest MPC horizon (steps) for a robot of `cables` cables: the dense QP has
//! cables × horizon variables.
long long max_mpc_horizon(int cables);
//! The expectation text of `mpc.horizon` in errors ("an integer in [2, N] (steps; ...)").
std::string mpc_horizon_expectation(int cables);

//! Throws InputError(field, steps, mpc_horizon_expectation) unless 2 ≤ steps ≤ max_mpc_horizon.
void check_mpc_horizon(long long steps, int cables, const std::string& field,
                       const std::string& file);
//! Throws InputError(field, ...) unless 0 < duration_s and duration_s / control_period_s ≤
//! kMaxRunControlSamples.
void check_run_duration(double duration_s, double control_period_s, const std::string& field,
                        const std::string& file);

}  // namespace cdpr::io
