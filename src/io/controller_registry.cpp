#include "cdpr/io/controller_registry.hpp"

#include <array>

#include "cdpr/core/error.hpp"
#include "cdpr/io/scenario_file.hpp"

namespace cdpr::io {

namespace {

std::unique_ptr<control::Controller> make_pid_plus(const Scenario& s) {
  return std::make_unique<control::PidPlusController>(s.robot, *s.pid_plus,
                                                      s.simulation.control_period, s.tension);
}
std::unique_ptr<control::Controller> make_smc(const Scenario& s) {
  return std::make_unique<control::SlidingModeController>(s.robot, *s.smc,
                                                          s.simulation.control_period, s.tension);
}
std::unique_ptr<control::Controller> make_mpc(const Scenario& s) {
  return std::make_unique<control::MpcController>(s.robot, *s.mpc, s.simulation.control_period);
}

const std::array<ControllerEntry, 3> kRegistry{{
    {"pid_plus", "PID+", [](const Scenario& s) { return s.pid_plus.has_value(); }, make_pid_plus},
    {"smc", "SMC", [](const Scenario& s) { return s.smc.has_value(); }, make_smc},
    {"mpc", "MPC", [](const Scenario& s) { return s.mpc.has_value(); }, make_mpc},
}};

}  // namespace

std::span<const ControllerEntry> controller_registry() { return kRegistry; }

std::string controller_names_text() {
  std::string text;
  for (const ControllerEntry& e : kRegistry) {
    if (!text.empty()) text += ", ";
    text += e.name;
  }
  return text;
}

std::vector<std::string> Scenario::controller_names() const {
  std::vector<std::string> names;
  for (const ControllerEntry& e : kRegistry)
    if (e.configured(*this)) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<control::Controller> make_controller(const Scenario& scenario,
                                                     const std::string& name) {
  for (const ControllerEntry& e : kRegistry) {
    if (e.name != name) continue;
    if (!e.configured(scenario))
      throw InputError("controllers." + name, "nothing", "a configuration for this controller",
                       scenario.path);
    return e.make(scenario);
  }
  throw InputError("--controller", name, "one of " + controller_names_text());
}

}  // namespace cdpr::io
