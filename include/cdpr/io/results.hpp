#pragma once
//! Writers of the contract's output files. Every file is written to a temporary name beside its
//! target and renamed into place, so a failed or killed run never leaves a file that looks complete.
#include <string>

#include "cdpr/sim/record.hpp"
#include "cdpr/sim/simulation.hpp"

namespace cdpr::io {

//! Writes `contents` to `path` atomically (temporary file in the same folder, then rename).
//! Throws cdpr::Error on I/O failure.
void write_file_atomic(const std::string& path, const std::string& contents);

//! Creates the output folder `dir` (and its parents) unless it exists. A path that is taken by
//! something else (an existing file, a device) throws InputError naming it and what was expected;
//! another failure (permissions, a full disk) throws cdpr::Error with the system's reason.
void create_output_folder(const std::string& dir);

//! timeseries.csv: the contract's columns, then solver diagnostics columns.
std::string timeseries_csv(const sim::Record& record);

//! metrics.json: the contract's keys, plus "status", "stop_time" and "complete".
std::string metrics_json(const sim::Metrics& metrics, const sim::SimulationResult& result,
                         const std::string& controller);

}  // namespace cdpr::io
