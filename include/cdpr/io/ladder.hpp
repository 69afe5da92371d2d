#pragma once
//! The ladder study (docs/ladder.md): the scenario's controllers on ever less ideal robots, one
//! rung adding one departure from the paper's world to the one below it:
//!
//!   ideal → + delay (1 period) → + noise (10 µm, 10 µrad, filtered-difference velocities)
//!         → + elastic cables on winches (EA 2e6 N, r 5 cm, J 0.01 kg·m², friction)
//!         → + model error (true mass ×1.1, CoM +2 cm, inertia ×1.2, anchors σ 5 mm)
#include <string>
#include <vector>

#include "cdpr/io/study.hpp"

namespace cdpr::io {

struct LadderRung {
  std::string name;         //!< folder and table key, e.g. "delay"
  std::string description;  //!< one line for the report
  Scenario scenario;        //!< the base scenario with this rung's `plant`
};

//! The five rungs on `base` (its own `plant`, if any, is replaced); `seed` seeds the noise and
//! the anchor errors.
std::vector<LadderRung> ladder_rungs(const Scenario& base, std::uint64_t seed = 1);

struct LadderOptions {
  std::vector<std::string> controllers;  //!< empty: every controller of each scenario
  std::function<void(const std::string& scenario, const std::string& rung,
                     const std::string& controller)>
      on_start;
  std::function<void(const sim::SimulationProgress&)> on_progress;
};

struct LadderRow {
  std::string scenario, rung, controller;
  RunOutput run;
};

//! Runs every rung of every scenario into DIR/<scenario>/<rung>/ (a `compare` study each) and
//! writes DIR/ladder.csv (a row per scenario, rung and controller). Returns the rows.
std::vector<LadderRow> run_ladder(const std::vector<Scenario>& scenarios,
                                  const std::string& out_dir, const LadderOptions& options = {});

//! ladder.csv's text.
std::string ladder_csv(const std::vector<LadderRow>& rows);

}  // namespace cdpr::io
