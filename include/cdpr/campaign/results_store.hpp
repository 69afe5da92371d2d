#pragma once
//! The durable results of a campaign: DIR/runs.csv and DIR/timing.csv. Each finished run is one
//! complete line appended with a single write() and flushed to disk (fdatasync) before the next:
//! first its timing.csv line, then its runs.csv row, so a campaign killed at any moment leaves
//! every finished run in both files and at most one torn last line in each. Opening with `resume`
//! drops a torn or malformed tail (that run is redone) and reports which runs are done; without
//! `resume` both files start empty.
//!
//! The store holds DIR's lock (FolderLock) for its lifetime and keeps DIR/campaign_manifest.txt:
//! `resume` accepts only a folder whose manifest is this campaign's. finish() rewrites runs.csv
//! in run order (atomically); until then rows are in completion order.
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cdpr/campaign/campaign_folder.hpp"
#include "cdpr/campaign/run_row.hpp"

namespace cdpr::campaign {

class ResultsStore {
 public:
  //! Throws cdpr::Error on I/O failure, InputError("--out", ...) when another process writes DIR
  //! and InputError("--resume", ...) when DIR is not this campaign's (its manifest differs, or it
  //! has rows and no manifest). `warn` hears what does not stop the campaign (no lock support).
  ResultsStore(const std::string& dir, const io::Campaign& campaign, bool resume,
               const std::function<void(const std::string&)>& warn = {});
  ~ResultsStore();
  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  //! done()[k]: run k has its row already.
  const std::vector<bool>& done() const { return done_; }
  std::size_t done_count() const { return done_count_; }

  //! Appends the run's row (and its timing line, `worker` naming who ran it). Thread-safe. A run
  //! already stored is ignored, so nothing is ever duplicated.
  void append(const RunResult& result, const std::string& worker);

  //! The end of a session that stored everything it had to: runs.csv rewritten with its rows in
  //! run order (a temporary file renamed over it; nothing done when already in order). No
  //! append() after it.
  void finish();

  std::string runs_path() const;

 private:
  std::unique_ptr<FolderLock> lock_;
  std::string dir_;
  int runs_fd_ = -1, timing_fd_ = -1;
  std::vector<bool> done_;
  std::size_t done_count_ = 0;
  std::mutex mutex_;
};

//! The complete, well-formed data lines of a runs.csv text with `fields` fields whose run is
//! below `run_count`, and the byte length of the prefix they (and the header) occupy. A line
//! without its newline, with another field count or an unreadable run number ends the prefix.
struct ValidPrefix {
  std::size_t bytes = 0;
  std::vector<std::size_t> runs;
};
ValidPrefix valid_runs_prefix(const std::string& text, const std::string& header,
                              std::size_t fields, std::size_t run_count);

//! Number of comma-separated fields of a CSV line (quotes respected).
std::size_t csv_field_count(const std::string& line);

}  // namespace cdpr::campaign
