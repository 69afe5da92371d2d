#pragma once
//! The ladder study (docs/ladder.md): the scenario's controllers on ever less ideal robots, one
//! rung adding one departure from the paper's world to the one below it:
//!
//!   ideal → + delay (1 period) → + noise (white pose noise, filtered-difference velocities)
//!         → + elastic cables on winches (EA, drum, inertia, friction)
//!         → + model error (true mass ×1.1, CoM shift, inertia ×1.2, anchor errors)
//!
//! Every value of a rung is scaled to the robot by a rule of LadderRules (docs/ladder.md): on the
//! paper's 1000 kg stand-in and on CoGiRo the rules give EA 2e6 N, J 0.01 kg·m², Coulomb 0.5 N·m,
//! 10 µm noise, CoM +2 cm and anchors σ 5 mm; on a 10 kg robot with τmax = 200 N they give a
//! machine of its own size. `cdpr ladder --rungs FILE` reads them from a YAML file
//! (scenarios/ladder_rungs.yaml is the default, to copy).
#include <string>
#include <vector>

#include "cdpr/io/study.hpp"

namespace cdpr::io {

//! The rules of the rungs. Each "x = min(max, share × scale)" keeps the paper robots' values and
//! shrinks them with a smaller robot; the scales are the frame's size D (the diagonal of the
//! anchors' bounding box, m), the platform's size L (the largest distance of an attachment from
//! the reference point, m), the largest τmax (N) and the mass m (kg).
struct LadderRules {
  int delay_steps = 1;  //!< delay rung: control periods between a measurement and its tension
  // noise rung: σ_p = min(position_noise_max, position_noise_per_frame · D)
  double position_noise_max = 1e-5;        //!< m
  double position_noise_per_frame = 1e-6;  //!< m per m of frame
  double orientation_noise = 1e-5;         //!< rad
  double velocity_cutoff = 50.0;           //!< Hz, of the filtered-difference velocities
  // winches rung
  double stiffness_max = 2e6;              //!< N; EA = min(this, stiffness_per_tension_max·τmax)
  double stiffness_per_tension_max = 400;  //!< 1/strain at τmax (400: 0.25 % stretch at τmax)
  double damping_time = 1e-3;              //!< s; cable damping = EA · this (N·s)
  double drum_radius = 0.05;               //!< m
  double inertia_max = 0.01;               //!< kg·m²; J = min(this, reflected_mass_share·m·r²)
  double reflected_mass_share = 0.05;      //!< J/r² as a share of the platform's mass
  double coulomb_friction_max = 0.5;       //!< N·m; = min(this, coulomb_tension_share·τmax·r)
  double coulomb_tension_share = 0.01;     //!< Coulomb friction as a share of τmax at the drum
  double viscous_time = 0.1;               //!< s; viscous friction = Coulomb friction · this
  double max_torque = 1000.0;              //!< N·m, the motor's limit (above every τmax·r)
  // model_error rung
  double mass_scale = 1.1, inertia_scale = 1.2;
  double com_shift_max = 0.02;           //!< m, along y; = min(this, com_shift_per_platform·L)
  double com_shift_per_platform = 0.02;  //!< m per m of platform
  double anchor_noise_max = 0.005;       //!< m; σ = min(this, anchor_noise_per_frame·D)
  double anchor_noise_per_frame = 5e-4;  //!< m per m of frame
};

//! Reads LadderRules from a YAML file (`rules:` with any of the fields above under their rung:
//! delay, noise, winches, model_error); absent fields keep their defaults. Throws InputError
//! naming the file, the field and the value.
LadderRules load_ladder_rules(const std::string& path);

struct LadderRung {
  std::string name;         //!< folder and table key, e.g. "delay"
  std::string description;  //!< one line for the report
  Scenario scenario;        //!< the base scenario with this rung's `plant`
};

//! The five rungs on `base` (its own `plant`, if any, is replaced); `seed` seeds the noise and
//! the anchor errors.
std::vector<LadderRung> ladder_rungs(const Scenario& base, std::uint64_t seed = 1);
//! The same with these rules.
std::vector<LadderRung> ladder_rungs(const Scenario& base, const LadderRules& rules,
                                     std::uint64_t seed = 1);

//! The name of each scenario in the ladder (its folder and ladder.csv's `scenario`): the file's
//! stem, made unique in order — a second `s` becomes `s-2`, a third `s-3` (skipping names taken).
std::vector<std::string> ladder_scenario_names(const std::vector<Scenario>& scenarios);

struct LadderOptions {
  std::vector<std::string> controllers;  //!< empty: every controller of each scenario
  std::function<void(const std::string& scenario, const std::string& rung,
                     const std::string& controller)>
      on_start;
  std::function<void(const sim::SimulationProgress&)> on_progress;
  LadderRules rules;  //!< the rungs' rules (default: scenarios/ladder_rungs.yaml's)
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
