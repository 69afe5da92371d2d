#pragma once
//! One run of a campaign and its row of runs.csv. A row is a function of (campaign, run) alone:
//! no wall time, no worker, numbers in shortest round-trip form.
#include <cstddef>
#include <string>

#include "cdpr/io/campaign_file.hpp"
#include "cdpr/io/study.hpp"

namespace cdpr::campaign {

struct RunResult {
  std::size_t run = 0;
  std::string row;            //!< the runs.csv line, without its newline
  bool failed = false;        //!< status other than "completed"
  double wall_seconds = 0.0;  //!< of this run, for timing.csv only
  double cpu_seconds = 0.0;   //!< CPU time of the thread that ran it
  bool refused = false;  //!< status "refused" (pre-flight); read by --run K, not sent between ranks
};

//! The header of runs.csv: run, controller, sample, one column per vary path, the nine scalar
//! metrics of metrics.json, status, then max_cable_tension, min_cable_tension (empty without an
//! elastic plant), stop_time, message, then bound_steps and rate_limited_steps (Metrics).
std::string runs_csv_header(const io::Campaign& campaign);

//! Number of fields of a runs.csv line of this campaign.
std::size_t runs_csv_fields(const io::Campaign& campaign);

//! Runs `run` and formats its row. Never throws for a run's own failure: a diverged run keeps its
//! status, an error building or running it becomes status "error" with its message, and a run
//! the pre-flight check refuses (io::preflight_scenario) status "refused" with its reason. When
//! `output` is given it receives the full run (for `--run K`).
RunResult execute_run(const io::Campaign& campaign, std::size_t run,
                      io::RunOutput* output = nullptr);

}  // namespace cdpr::campaign
