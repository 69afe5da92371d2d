#pragma once
//! The one pre-flight policy of every entry point that runs a scenario: `cdpr simulate`,
//! `compare`, `ladder`, `prediction`, `campaign` and Python's cdpr.simulate all ask
//! preflight_scenario() and act on its answer the same way:
//!   - refused: nothing runs (CLI: one line, exit 2; Python: cdpr.InputError with the same line;
//!     campaign: the run's row has status `refused` and the line as its message), unless the user
//!     overrides it (CLI `--force`, Python `preflight=False`);
//!   - warnings: printed (CLI) / warnings.warn (Python), and the run goes ahead.
//! The checks: analysis::preflight along the reference (static wrench feasibility, cable lengths,
//! the Euler singularity, a thin tension margin) and, for an elastic plant (`plant.cables`), a
//! cable that can go slack: with tension.min ≤ 0 an elastic cable at its lower limit carries no
//! load, so a start where the static tensions put a cable there is refused (the plant starts
//! slack) and τmin ≤ 0 elsewhere is a warning.
#include <string>
#include <vector>

#include "cdpr/analysis/preflight.hpp"
#include "cdpr/io/scenario_file.hpp"

namespace cdpr::io {

struct PreflightDecision {
  analysis::PreflightReport report;  //!< the reference's checks
  bool refused = false;              //!< the task cannot be done as given
  //! One line, "pre-flight: …", without the file name (refused only): the caller prefixes it.
  std::string refusal;
  //! Lines "pre-flight: …" without the file name: a thin margin, a cable that may go slack.
  std::vector<std::string> warnings;
};

//! Runs every pre-flight check of `scenario` (its robot, reference, tension settings and plant).
PreflightDecision preflight_scenario(const Scenario& scenario);

}  // namespace cdpr::io
