#include "cdpr/io/controller_registry.hpp"

#include <algorithm>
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
  if (!s.mpc_as_built)
    return std::make_unique<control::MpcController>(s.robot, *s.mpc, s.simulation.control_period);
  return std::make_unique<control::MpcController>(s.robot, as_built_mpc_settings(s),
                                                  s.simulation.control_period);
}

const std::array<ControllerEntry, 3> kRegistry{{
    {"pid_plus", "PID+", [](const Scenario& s) { return s.pid_plus.has_value(); }, make_pid_plus},
    {"smc", "SMC", [](const Scenario& s) { return s.smc.has_value(); }, make_smc},
    {"mpc", "MPC", [](const Scenario& s) { return s.mpc.has_value(); }, make_mpc},
}};

}  // namespace

std::span<const ControllerEntry> controller_registry() { return kRegistry; }

control::AsBuiltKnowledge as_built_knowledge(const Scenario& s) {
  control::AsBuiltKnowledge k;
  if (!s.plant) return k;
  const sim::PlantSettings& p = *s.plant;
  k.delay_steps = p.delay_steps;
  if (p.sensing) {
    k.position_noise = p.sensing->position_noise;
    k.orientation_noise = p.sensing->orientation_noise;
  }
  if (p.cables && p.winches) {
    control::WinchDriveModel w;
    w.cable_stiffness = p.cables->stiffness;
    w.drum_radius = p.winches->drum_radius;
    w.inertia = p.winches->inertia;
    w.viscous_friction = p.winches->viscous_friction;
    w.coulomb_friction = p.winches->coulomb_friction;
    w.coulomb_velocity = p.winches->coulomb_velocity;
    k.has_winches = true;
    k.winch = w;
  }
  return k;
}

control::MpcSettings as_built_mpc_settings(const Scenario& s, control::AsBuiltDerivation* out) {
  if (!s.mpc) throw ArgumentError("as_built_mpc_settings: the scenario has no MPC");
  const PoseVector start = s.make_reference()->sample(0.0).pose;
  control::MpcSettings derived = control::as_built_mpc_settings(
      *s.robot, start, as_built_knowledge(s), s.simulation.control_period, out);
  // The keys the file gives beside the profile override it (read into s.mpc as usual).
  const control::MpcSettings& file = *s.mpc;
  const auto given = [&](const char* key) {
    return std::find(s.mpc_explicit_keys.begin(), s.mpc_explicit_keys.end(), key) !=
           s.mpc_explicit_keys.end();
  };
  if (given("horizon")) derived.horizon = file.horizon;
  if (given("weight_pose")) derived.weight_pose = file.weight_pose;
  if (given("weight_velocity")) derived.weight_velocity = file.weight_velocity;
  if (given("weight_tension")) derived.weight_tension = file.weight_tension;
  if (given("max_tension_rate")) derived.max_tension_rate = file.max_tension_rate;
  if (given("model")) derived.prediction_model = file.prediction_model;
  if (given("tension_reference")) derived.tension_reference = file.tension_reference;
  if (given("weight_tension_rate")) derived.weight_tension_rate = file.weight_tension_rate;
  if (given("offset_free")) derived.offset_free = file.offset_free;
  if (given("estimator")) derived.estimator = file.estimator;
  control::MpcObserverSettings& o = derived.observer;
  const control::MpcObserverSettings& f = file.observer;
  if (given("kalman.position_noise")) o.position_noise = f.position_noise;
  if (given("kalman.orientation_noise")) o.orientation_noise = f.orientation_noise;
  if (given("kalman.velocity_noise")) o.velocity_noise = f.velocity_noise;
  if (given("kalman.acceleration_noise")) o.acceleration_noise = f.acceleration_noise;
  if (given("kalman.force_rate")) o.force_rate = f.force_rate;
  if (given("kalman.moment_rate")) o.moment_rate = f.moment_rate;
  if (given("kalman.initial_velocity_sigma")) o.initial_velocity_sigma = f.initial_velocity_sigma;
  if (given("kalman.initial_force_sigma")) o.initial_force_sigma = f.initial_force_sigma;
  if (given("kalman.initial_moment_sigma")) o.initial_moment_sigma = f.initial_moment_sigma;
  // offset_free needs the observer's d̂: a file that turns the estimator off turns it off too.
  if (derived.estimator == control::MpcEstimator::none) derived.offset_free = false;
  return derived;
}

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
