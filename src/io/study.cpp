#include "cdpr/io/study.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cdpr/core/error.hpp"
#include "cdpr/io/csv.hpp"
#include "cdpr/io/controller_registry.hpp"
#include "cdpr/io/replay.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/robot_as_built.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

namespace cdpr::io {
namespace fs = std::filesystem;

RunOutput run_scenario(const Scenario& scenario, const std::string& controller_name,
                       const RunOptions& options) {
  std::unique_ptr<control::Controller> controller = make_controller(scenario, controller_name);
  const std::shared_ptr<const trajectory::Trajectory> reference_ptr = scenario.make_reference();
  const trajectory::Trajectory& reference = *reference_ptr;
  const sim::SimulationConfig& config = scenario.simulation;
  std::vector<sim::TickObserver*> observers = options.observers;
  sim::ProgressObserver progress(options.on_progress);
  if (options.on_progress) observers.push_back(&progress);
  RunOutput out;
  out.controller = controller_name;
  if (scenario.plant) {
    sim::RobotAsBuilt robot(*scenario.plant, scenario.robot, config.control_period);
    sim::Loop& loop = robot.loop();
    loop.substep_poll = options.substep_poll;
    out.result = sim::simulate(loop, reference, *controller, config, observers);
    out.plant_substeps = loop.plant->substeps_for(config.control_period, config.substeps);
  } else {
    // The ideal loop of sim::simulate(model, ...), with the poll.
    sim::RigidPlant plant(*scenario.robot);
    sim::IdealActuator actuator;
    sim::ExactSensor sensor;
    sim::Loop loop{&plant, &actuator, &sensor, 0, options.substep_poll};
    out.result = sim::simulate(loop, reference, *controller, config, observers);
    out.plant_substeps = config.substeps;
  }
  out.metrics = sim::compute_metrics(out.result.record, config.control_period,
                                     sim::command_limits(*scenario.robot, *controller));
  return out;
}

void write_run(const std::string& dir, const RunOutput& run) {
  // Both texts first: one that cannot be made (a name the JSON writer refuses) leaves no file.
  const std::string timeseries = timeseries_csv(run.result.record);
  const std::string metrics = metrics_json(run.metrics, run.result, run.controller);
  create_output_folder(dir);
  // metrics.json last: its presence with complete=true marks a finished run.
  write_file_atomic((fs::path(dir) / "timeseries.csv").string(), timeseries);
  write_file_atomic((fs::path(dir) / "metrics.json").string(), metrics);
}

std::string metrics_csv(const std::vector<RunOutput>& runs) {
  // Shortest round-trip numbers: metrics.csv says exactly what each metrics.json says.
  std::string out =
      "controller,max_translation_error,rms_translation_error,max_rotation_error,"
      "rms_rotation_error,max_tension,min_tension,max_tension_rate,max_rms_tension_rate,energy,"
      "control_time_median_us,control_time_p99_us,control_time_max_us,stop_time\n";
  for (const RunOutput& r : runs) {
    const sim::Metrics& m = r.metrics;
    append_csv_field(out, r.controller);
    for (double v : {m.max_translation_error, m.rms_translation_error, m.max_rotation_error,
                     m.rms_rotation_error, m.max_tension, m.min_tension, m.max_tension_rate,
                     m.max_rms_tension_rate, m.energy, m.control_time_us.median,
                     m.control_time_us.p99, m.control_time_us.max, r.result.stop_time}) {
      out += ',';
      out += format_number(v);
    }
    out += '\n';
  }
  return out;
}

namespace {
std::vector<double> to_list(const Eigen::Ref<const VectorX>& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}
}  // namespace

namespace {

nlohmann::ordered_json plant_json(const Scenario& s) {
  const sim::PlantSettings& p = *s.plant;
  nlohmann::ordered_json j;
  j["robot"] = s.plant_robot_path.empty() ? nlohmann::ordered_json(nullptr)
                                          : nlohmann::ordered_json(s.plant_robot_path);
  if (p.perturb)
    j["perturb"] = {{"mass_scale", p.perturb->mass_scale},
                    {"com_shift", to_list(p.perturb->com_shift)},
                    {"inertia_scale", p.perturb->inertia_scale},
                    {"anchor_noise", p.perturb->anchor_noise}};
  // The actuator scales only when set (scenario.json of earlier scenarios stays as it was).
  if (p.perturb) {
    const std::pair<const char*, double> scales[] = {
        {"cable_stiffness_scale", p.perturb->cable_stiffness_scale},
        {"winch_inertia_scale", p.perturb->winch_inertia_scale},
        {"friction_scale", p.perturb->friction_scale}};
    for (const auto& [key, value] : scales)
      if (value != 1.0) j["perturb"][key] = value;
  }
  if (p.cables) {
    j["cables"] = {{"stiffness", to_list(p.cables->stiffness)}, {"damping", p.cables->damping}};
    if (p.cables->mass_per_length.size() > 0)
      j["cables"]["mass_per_length"] = to_list(p.cables->mass_per_length);
  }
  if (p.winches)
    j["winches"] = {{"drum_radius", p.winches->drum_radius},
                    {"inertia", p.winches->inertia},
                    {"viscous_friction", p.winches->viscous_friction},
                    {"coulomb_friction", p.winches->coulomb_friction},
                    {"max_torque", p.winches->max_torque}};
  if (p.sensing)
    j["sensing"] = {{"position_noise", p.sensing->position_noise},
                    {"orientation_noise", p.sensing->orientation_noise},
                    {"velocity_cutoff", p.sensing->velocity_cutoff}};
  j["delay_steps"] = p.delay_steps;
  j["seed"] = p.seed;
  return j;
}

nlohmann::ordered_json plant_assumptions(const Scenario& s) {
  const sim::PlantSettings& p = *s.plant;
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  if (p.cables)
    a.push_back(
        "Plant: eq. (1) on elastic unilateral cables (EA/l0 springs) wound by winches "
        "driven in torque (u = r*tau_cmd, saturated); RK4 with sub-steps from the "
        "fastest cable mode.");
  if (p.cables && (p.cables->mass_per_length.array() > 0.0).any())
    a.push_back(
        "Plant: sagging cables, each a quasi-static elastic catenary (Irvine) from its unstrained "
        "length; the cables' own dynamics (transverse waves, inertia) are neglected.");
  if (!p.cables)
    a.push_back("Plant: eq. (1) with massless inextensible cables, RK4 with " +
                std::to_string(s.simulation.substeps) + " sub-steps per control period.");
  a.push_back(p.robot || p.perturb
                  ? "The true robot differs from the controllers' model (plant.robot, "
                    "plant.perturb)."
                  : "The controllers' model is the true robot.");
  a.push_back(p.sensing ? "The pose is measured with white noise; velocities are filtered "
                          "differences of the measured poses."
                        : "The state is measured exactly.");
  a.push_back("Delay between a measurement and its tension: " + std::to_string(p.delay_steps) +
              " control periods.");
  a.push_back("Errors are of the true pose: e_trans = |p_ref - p|, e_rot = angle of R_ref R^T.");
  return a;
}

}  // namespace

std::string scenario_json(const Scenario& s, double trajectory_duration) {
  nlohmann::ordered_json j;
  const model::RobotModel& robot = *s.robot;
  j["scenario"] = s.path;
  j["robot"] = s.robot_path;
  j["robot_name"] = robot.name();
  j["num_cables"] = robot.num_cables();
  j["mass"] = robot.mass();
  j["com"] = to_list(robot.com_platform());
  j["control_period"] = s.simulation.control_period;
  j["substeps"] = s.simulation.substeps;
  j["tension_min"] = robot.tension_min().minCoeff();
  j["tension_max"] = robot.tension_max().maxCoeff();
  j["max_tension_rate"] = s.mpc ? nlohmann::ordered_json(s.mpc->max_tension_rate) : nullptr;
  j["disturbances"] = nlohmann::ordered_json::array();
  for (const sim::Disturbance& d : s.simulation.disturbances)
    j["disturbances"].push_back(
        {{"start", d.start}, {"duration", d.duration}, {"wrench", to_list(d.wrench)}});
  const auto& t = s.trajectory;
  j["trajectory"] = {{"start", to_list(t.start)},
                     {"goal", to_list(t.goal)},
                     {"max_velocity", t.limits.max_velocity},
                     {"max_acceleration", t.limits.max_acceleration},
                     {"max_jerk", t.limits.max_jerk},
                     {"hold", t.hold},
                     {"duration", trajectory_duration}};
  if (!s.waypoints.empty()) {
    j["trajectory"]["waypoints"] = nlohmann::ordered_json::array();
    for (const PoseVector& w : s.waypoints) j["trajectory"]["waypoints"].push_back(to_list(w));
  }
  if (!s.trajectory_csv.empty()) j["trajectory"]["csv"] = s.trajectory_csv;
  nlohmann::ordered_json c = nlohmann::ordered_json::object();
  if (s.pid_plus) {
    c["pid_plus"] = {{"kp", to_list(s.pid_plus->kp)},
                     {"ki", to_list(s.pid_plus->ki)},
                     {"kd", to_list(s.pid_plus->kd)}};
    if (s.pid_plus_response) {  // the gains above were converted from these (docs/gains.md)
      c["pid_plus"]["natural_frequency"] = s.pid_plus_response->natural_frequency;
      c["pid_plus"]["damping_ratio"] = s.pid_plus_response->damping_ratio;
      c["pid_plus"]["integral_ratio"] = s.pid_plus_response->integral_ratio;
    }
  }
  if (s.smc)
    c["smc"] = {{"ce", to_list(s.smc->ce)},
                {"cd", to_list(s.smc->cd)},
                {"q", to_list(s.smc->q)},
                {"k", to_list(s.smc->k)},
                {"boundary_translation", s.smc->boundary_translation},
                {"boundary_rotation", s.smc->boundary_rotation}};
  if (s.mpc) {
    // profile: as_built: the settings the run used, derived for this scenario's plant.
    const bool derived = s.mpc_as_built;
    const control::MpcSettings used = derived ? as_built_mpc_settings(s) : *s.mpc;
    const control::MpcSettings* mpc = &used;
    c["mpc"] = {{"horizon", mpc->horizon},
                {"weight_pose", to_list(mpc->weight_pose)},
                {"weight_velocity", to_list(mpc->weight_velocity)},
                {"weight_tension", mpc->weight_tension},
                {"max_tension_rate", mpc->max_tension_rate},
                {"model", std::string(control::to_string(mpc->prediction_model))},
                {"tension_reference", std::string(control::to_string(mpc->tension_reference))},
                {"weight_tension_rate", mpc->weight_tension_rate}};
    if (derived) {
      c["mpc"]["profile"] = "as_built";
      c["mpc"]["delay_steps"] = mpc->observer.delay_steps;
      c["mpc"]["winch_drive"] = mpc->drive.enabled;
    }
    // The estimator options only when set (they have many fields and no paper counterpart).
    if (mpc->offset_free) c["mpc"]["offset_free"] = true;
    if (mpc->estimator == control::MpcEstimator::kalman) {
      const control::MpcObserverSettings& o = mpc->observer;
      c["mpc"]["estimator"] = "kalman";
      c["mpc"]["kalman"] = {{"position_noise", o.position_noise},
                            {"orientation_noise", o.orientation_noise},
                            {"velocity_noise", o.velocity_noise},
                            {"acceleration_noise", o.acceleration_noise},
                            {"force_rate", o.force_rate},
                            {"moment_rate", o.moment_rate},
                            {"initial_velocity_sigma", o.initial_velocity_sigma},
                            {"initial_force_sigma", o.initial_force_sigma},
                            {"initial_moment_sigma", o.initial_moment_sigma}};
    }
  }
  j["controllers"] = c;
  j["tension_distribution"] = {{"wrench_weights", to_list(s.tension.wrench_weights)}};
  // The one controller list (the Python report reads names and labels from here).
  nlohmann::ordered_json labels = nlohmann::ordered_json::object();
  for (const ControllerEntry& e : controller_registry())
    labels[std::string(e.name)] = std::string(e.label);
  j["controller_labels"] = labels;
  if (s.plant) {
    j["plant"] = plant_json(s);
    j["assumptions"] = plant_assumptions(s);
    return j.dump(2) + "\n";
  }
  j["assumptions"] = {
      "Plant: eq. (1) with massless inextensible cables, RK4 with " +
          std::to_string(s.simulation.substeps) +
          " sub-steps per control period, orientation on SO(3).",
      "Tensions are held over each control period (zero-order hold); the state is measured "
      "exactly.",
      "Disturbance wrenches act at the platform reference point, in the world frame.",
      "Errors: e_trans = |p_ref - p|, e_rot = angle of R_ref R^T.",
  };
  return j.dump(2) + "\n";
}

std::vector<std::string> study_controllers(const Scenario& scenario,
                                           const std::vector<std::string>& requested) {
  std::vector<std::string> names = requested.empty() ? scenario.controller_names() : requested;
  if (names.empty())
    throw InputError("controllers", "none", "at least one of " + controller_names_text(),
                     scenario.path);
  // Refuse unknown or unconfigured names before anything runs.
  for (const std::string& name : names) (void)make_controller(scenario, name);
  return names;
}

std::vector<RunOutput> run_study(const Scenario& scenario, const std::vector<std::string>& names,
                                 const std::string& out_dir, const StudyOptions& options) {
  create_output_folder(out_dir);
  std::error_code ec;
  // A previous study's report must not look like this one's while it runs.
  for (const char* stale : {"report.md", "metrics.csv", "replay.html"})
    fs::remove(fs::path(out_dir) / stale, ec);
  std::vector<RunOutput> runs;
  runs.reserve(names.size());
  for (const std::string& name : names) {
    if (options.on_start) options.on_start(runs.size() + 1, names.size(), name);
    RunOptions run_options;
    run_options.on_progress = options.on_progress;
    runs.push_back(run_scenario(scenario, name, run_options));
    write_run((fs::path(out_dir) / name).string(), runs.back());
    if (options.on_run_done) options.on_run_done(runs.back());
  }
  write_file_atomic((fs::path(out_dir) / "scenario.json").string(),
                    scenario_json(scenario, scenario.make_reference()->duration()));
  write_file_atomic((fs::path(out_dir) / "metrics.csv").string(), metrics_csv(runs));
  if (options.replay) {
    std::vector<ReplayRun> replay;
    replay.reserve(runs.size());
    for (const RunOutput& run : runs) replay.push_back(replay_run(run));
    write_replay((fs::path(out_dir) / "replay.html").string(), scenario, replay);
  }
  return runs;
}

std::string study_python_dir() {
  const fs::path installed = fs::path(CDPR_PYTHON_INSTALL_DIR) / "cdpr_study";
  if (fs::exists(installed)) return CDPR_PYTHON_INSTALL_DIR;
  return CDPR_PYTHON_SOURCE_DIR;
}

}  // namespace cdpr::io
