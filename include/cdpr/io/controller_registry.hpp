#pragma once
//! The one list of controllers: their names (the scenario key under `controllers`, the value of
//! --controller, the output folder), their report labels, and how each is built from a scenario.
//! Everything else (CLI help, errors, scenario.json, the Python report) reads its names here.
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "cdpr/control/controller.hpp"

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

}  // namespace cdpr::io
