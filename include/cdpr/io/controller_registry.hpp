#pragma once
//! The one list of controllers: their names (the scenario key under `controllers`, the value of
//! --controller, the output folder), their report labels, and how each is built from a scenario.
//! Everything else (CLI help, errors, scenario.json, the Python report) reads its names here.
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "cdpr/control/controller.hpp"
#include "cdpr/control/mpc_as_built.hpp"

namespace cdpr::io {

struct Scenario;

struct ControllerEntry {
  std::string_view name;   //!< e.g. "pid_plus"
  std::string_view label;  //!< e.g. "PID+"
  bool (*configured)(const Scenario& scenario);
  //! Builds it with the scenario's (the controllers') robot model and control period.
  std::unique_ptr<control::Controller> (*make)(const Scenario& scenario);
};

//! In the paper's order: pid_plus, smc, mpc.
std::span<const ControllerEntry> controller_registry();

//! "pid_plus, smc, mpc": for help texts and error messages.
std::string controller_names_text();

//! What the scenario's controllers know of its plant: nominal winches and cables, the sensor's σ,
//! `delay_steps` (docs/gains.md, "The as-built MPC").
control::AsBuiltKnowledge as_built_knowledge(const Scenario& scenario);
//! The MPC's settings under `profile: as_built`: control::as_built_mpc_settings() for the
//! scenario's robot, start pose and plant, then the keys the file gives beside the profile.
//! Throws cdpr::ArgumentError when the scenario has no MPC.
control::MpcSettings as_built_mpc_settings(const Scenario& scenario,
                                           control::AsBuiltDerivation* derivation = nullptr);

}  // namespace cdpr::io
