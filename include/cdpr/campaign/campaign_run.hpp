#pragma once
//! `cdpr campaign` as a library call: which runs this process does (all, a shard, what --resume
//! left), who runs them (threads, MPI ranks) and where their rows go (ResultsStore).
#include <cstddef>
#include <functional>
#include <string>

#include "cdpr/campaign/run_row.hpp"
#include "cdpr/io/campaign_file.hpp"

namespace cdpr::campaign {

struct CampaignProgress {
  std::size_t done = 0;    //!< runs stored, this session and before (resume)
  std::size_t failed = 0;  //!< of this session's runs, status other than completed
  std::size_t total = 0;   //!< runs of this process's part (shard)
  double elapsed_seconds = 0.0;
  double eta_seconds = 0.0;  //!< at this session's rate; < 0 before the first run
};

struct CampaignOptions {
  std::string out_dir;
  int jobs = 0;  //!< threads per process; 0: every core (1 per rank under MPI)
  bool resume = false;
  std::size_t shard_index = 1, shard_count = 1;  //!< --shard I/K: runs r with r % K == I − 1
  std::function<void(const CampaignProgress&)> on_progress;  //!< after each stored run
  std::function<void(const std::string&)> on_warning;  //!< what does not stop it (no folder lock)
};

struct CampaignOutcome {
  bool writer = true;  //!< this process wrote DIR (false: an MPI worker rank, or a refusal)
  //! Under MPI: 0, or the exit code of rank 0's refusal before any run (2 bad input, 1 I/O), so
  //! that every rank (and mpirun) exits with it; rank 0 has printed the refusal (mpi_driver.hpp).
  int worker_exit_code = 0;
  int ranks = 1;
  std::size_t runs = 0, failed = 0, skipped = 0;  //!< this session; skipped: done before
};

//! Runs the campaign's part. Under `mpirun`/`srun` (detected from the environment, and only when
//! cdpr was built with MPI) rank 0 hands out run indices to every rank and writes DIR. DIR is
//! locked while it runs and runs.csv is in run order when it returns (ResultsStore).
CampaignOutcome run_campaign(const io::Campaign& campaign, const CampaignOptions& options);

//! The run with its full outputs in DIR: timeseries.csv, metrics.json, scenario.yaml (its
//! variant) and row.csv (the header and its runs.csv row). Returns its result.
RunResult run_single(const io::Campaign& campaign, std::size_t run, const std::string& out_dir);

//! True when this process was started by an MPI launcher and cdpr has MPI.
bool under_mpi();

}  // namespace cdpr::campaign
