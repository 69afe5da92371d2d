#pragma once
//! replay.html: one self-contained page (no network, no server) that shows a run in 3D — the frame
//! and drawing points, the platform, each cable coloured by tension, the reference and travelled
//! paths, the disturbance — with a timeline and live plots. `replay.html#t=SECONDS` opens at that
//! instant; the element `id="cdpr-state"` carries `data-t` and `data-pose` (the true pose of the
//! first run shown). The page's source is web/; three.js is inlined at build time.
#include <string>
#include <vector>

#include "cdpr/io/replay_samples.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/io/study.hpp"

namespace cdpr::io {

//! One run to show.
struct ReplayRun {
  std::string controller;
  const sim::SimulationResult* result = nullptr;  //!< the run's status and record; not owned
  //! THE TENSION SOURCE of the page: the tensions the cables are coloured by and plotted with, one
  //! vector (N, one per cable) per record sample. Null: the commanded tensions of the record
  //! (Record::tensions). A plant that models the cables themselves points this at the cable
  //! tensions it recorded.
  const std::vector<VectorX>* cable_tensions = nullptr;
};

//! The run of `cdpr simulate` / `cdpr compare` as a ReplayRun (commanded tensions).
ReplayRun replay_run(const RunOutput& run);

//! The page. Text from the input files (robot name, paths, controller names) goes into a JSON
//! block that cannot end the script element early, and the page shows it as text only. Throws
//! cdpr::ArgumentError when `runs` is empty, a run has no samples, or a tension source has another
//! length than its record.
std::string replay_html(const Scenario& scenario, const std::vector<ReplayRun>& runs,
                        const ReplaySampling& sampling = {});

//! Writes replay_html() to `path` atomically.
void write_replay(const std::string& path, const Scenario& scenario,
                  const std::vector<ReplayRun>& runs);

}  // namespace cdpr::io
