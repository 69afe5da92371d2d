#include "cdpr/io/ladder.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "cdpr/core/error.hpp"
#include "cdpr/io/csv.hpp"
#include "cdpr/io/results.hpp"
#include "yaml_util.hpp"

namespace cdpr::io {
namespace fs = std::filesystem;

namespace {

std::string stem(const std::string& path) { return fs::path(path).stem().string(); }

std::string short_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// D: the diagonal of the anchors' bounding box; L: the largest attachment distance.
double frame_size(const model::RobotModel& robot) {
  const Matrix3X& a = robot.anchors_world();
  return (a.rowwise().maxCoeff() - a.rowwise().minCoeff()).norm();
}
double platform_size(const model::RobotModel& robot) {
  return robot.attachments_platform().colwise().norm().maxCoeff();
}

}  // namespace

std::vector<LadderRung> ladder_rungs(const Scenario& base, std::uint64_t seed) {
  return ladder_rungs(base, LadderRules{}, seed);
}

std::vector<LadderRung> ladder_rungs(const Scenario& base, const LadderRules& rules,
                                     std::uint64_t seed) {
  const model::RobotModel& robot = *base.robot;
  const double frame = frame_size(robot), platform = platform_size(robot);
  const double tension_max = robot.tension_max().maxCoeff();
  std::vector<LadderRung> rungs;
  sim::PlantSettings plant;
  plant.seed = seed;
  auto add = [&](const std::string& name, const std::string& description) {
    LadderRung r{name, description, base};
    r.scenario.plant = plant;
    r.scenario.plant_robot_path.clear();
    rungs.push_back(std::move(r));
  };
  add("ideal", "the paper's world: rigid cables, exact state at once, model = robot");
  plant.delay_steps = rules.delay_steps;
  add("delay", "+ " + std::to_string(rules.delay_steps) +
                   " control period(s) between a measurement and its tension");
  const double position_noise =
      std::min(rules.position_noise_max, rules.position_noise_per_frame * frame);
  plant.sensing =
      sim::SensingSettings{position_noise, rules.orientation_noise, rules.velocity_cutoff};
  add("noise", "+ " + short_number(position_noise * 1e6) + " um / " +
                   short_number(rules.orientation_noise * 1e6) +
                   " urad white noise on the pose, velocities by filtered differences");
  const double stiffness =
      std::min(rules.stiffness_max, rules.stiffness_per_tension_max * tension_max);
  plant.cables = sim::CableSettings{VectorX::Constant(robot.num_cables(), stiffness),
                                    stiffness * rules.damping_time};
  sim::WinchSettings w;
  w.drum_radius = rules.drum_radius;
  w.inertia = std::min(rules.inertia_max,
                       rules.reflected_mass_share * robot.mass() * w.drum_radius * w.drum_radius);
  w.coulomb_friction = std::min(rules.coulomb_friction_max,
                                rules.coulomb_tension_share * tension_max * w.drum_radius);
  w.viscous_friction = w.coulomb_friction * rules.viscous_time;
  w.max_torque = rules.max_torque;
  plant.winches = w;
  add("winches", "+ elastic cables (EA " + short_number(stiffness) + " N) wound by winches (r " +
                     short_number(w.drum_radius * 100) + " cm, J " + short_number(w.inertia) +
                     " kg m^2, Coulomb " + short_number(w.coulomb_friction) + " N m)");
  const double com_shift = std::min(rules.com_shift_max, rules.com_shift_per_platform * platform);
  const double anchor_noise =
      std::min(rules.anchor_noise_max, rules.anchor_noise_per_frame * frame);
  plant.perturb = sim::RobotPerturbation{rules.mass_scale, Vector3(0.0, com_shift, 0.0),
                                         rules.inertia_scale, anchor_noise};
  add("model_error", "+ true mass x" + short_number(rules.mass_scale) + ", CoM +" +
                         short_number(com_shift * 100) + " cm, inertia x" +
                         short_number(rules.inertia_scale) + ", anchors sigma " +
                         short_number(anchor_noise * 1e3) + " mm");
  return rungs;
}

LadderRules load_ladder_rules(const std::string& path) {
  using namespace detail;
  const std::string text = read_text_file(path, "ladder rungs file (YAML)");
  return guard_yaml(path, [&] {
    const YAML::Node root = parse_document(text, path);
    check_keys(root, {"rules"}, "", path);
    LadderRules r;
    const YAML::Node rules = require(root, "rules", "", path, "a map of the rungs' rules");
    check_keys(rules, {"delay", "noise", "winches", "model_error"}, "rules", path);
    const auto number = [&](const YAML::Node& group, const std::string& group_path,
                            std::string_view key, double& value, bool strict, const char* unit) {
      if (const YAML::Node n = optional(group, key); n.IsDefined())
        value = read_number_at_least(n, child_path(group_path, key), path, 0.0, strict, unit);
    };
    if (const YAML::Node g = optional(rules, "delay"); g.IsDefined()) {
      check_keys(g, {"delay_steps"}, "rules.delay", path);
      if (const YAML::Node n = optional(g, "delay_steps"); n.IsDefined()) {
        const long long steps = read_integer(n, "rules.delay.delay_steps", path);
        if (steps < 0 || steps > 1000)
          throw InputError("rules.delay.delay_steps", std::to_string(steps),
                           "an integer in [0, 1000] (control periods)", path, line_of(n));
        r.delay_steps = static_cast<int>(steps);
      }
    }
    if (const YAML::Node g = optional(rules, "noise"); g.IsDefined()) {
      const std::string gp = "rules.noise";
      check_keys(g,
                 {"position_noise_max", "position_noise_per_frame", "orientation_noise",
                  "velocity_cutoff"},
                 gp, path);
      number(g, gp, "position_noise_max", r.position_noise_max, false, "m");
      number(g, gp, "position_noise_per_frame", r.position_noise_per_frame, false, "m per m");
      number(g, gp, "orientation_noise", r.orientation_noise, false, "rad");
      number(g, gp, "velocity_cutoff", r.velocity_cutoff, true, "Hz");
    }
    if (const YAML::Node g = optional(rules, "winches"); g.IsDefined()) {
      const std::string gp = "rules.winches";
      check_keys(g,
                 {"stiffness_max", "stiffness_per_tension_max", "damping_time", "drum_radius",
                  "inertia_max", "reflected_mass_share", "coulomb_friction_max",
                  "coulomb_tension_share", "viscous_time", "max_torque"},
                 gp, path);
      number(g, gp, "stiffness_max", r.stiffness_max, true, "N");
      number(g, gp, "stiffness_per_tension_max", r.stiffness_per_tension_max, true, "1/strain");
      number(g, gp, "damping_time", r.damping_time, false, "s");
      number(g, gp, "drum_radius", r.drum_radius, true, "m");
      number(g, gp, "inertia_max", r.inertia_max, true, "kg m^2");
      number(g, gp, "reflected_mass_share", r.reflected_mass_share, true, "dimensionless");
      number(g, gp, "coulomb_friction_max", r.coulomb_friction_max, false, "N m");
      number(g, gp, "coulomb_tension_share", r.coulomb_tension_share, false, "dimensionless");
      number(g, gp, "viscous_time", r.viscous_time, false, "s");
      number(g, gp, "max_torque", r.max_torque, true, "N m");
    }
    if (const YAML::Node g = optional(rules, "model_error"); g.IsDefined()) {
      const std::string gp = "rules.model_error";
      check_keys(g,
                 {"mass_scale", "inertia_scale", "com_shift_max", "com_shift_per_platform",
                  "anchor_noise_max", "anchor_noise_per_frame"},
                 gp, path);
      number(g, gp, "mass_scale", r.mass_scale, true, "x the model's mass");
      number(g, gp, "inertia_scale", r.inertia_scale, true, "x the model's inertia");
      number(g, gp, "com_shift_max", r.com_shift_max, false, "m");
      number(g, gp, "com_shift_per_platform", r.com_shift_per_platform, false, "m per m");
      number(g, gp, "anchor_noise_max", r.anchor_noise_max, false, "m");
      number(g, gp, "anchor_noise_per_frame", r.anchor_noise_per_frame, false, "m per m");
    }
    return r;
  });
}

std::vector<std::string> ladder_scenario_names(const std::vector<Scenario>& scenarios) {
  std::vector<std::string> names;
  const auto taken = [&](const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  for (const Scenario& s : scenarios) {
    const std::string base = stem(s.path);
    std::string name = base;
    for (int k = 2; taken(name); ++k) name = base + "-" + std::to_string(k);
    names.push_back(name);
  }
  return names;
}

std::string ladder_csv(const std::vector<LadderRow>& rows) {
  std::string out =
      "scenario,rung,controller,status,stop_time,max_translation_error,rms_translation_error,"
      "max_rotation_error,rms_rotation_error,max_tension_rate,max_rms_tension_rate,"
      "max_cable_tension,min_cable_tension,control_time_median_us,control_time_p99_us,"
      "qp_iterations_mean,qp_iterations_max,bound_steps,rate_limited_steps,slack_cable_steps,"
      "cable_over_max_steps\n";
  for (const LadderRow& r : rows) {
    const sim::Metrics& m = r.run.metrics;
    double iterations = 0.0;
    int most = 0;
    for (const control::ControlDiagnostics& d : r.run.result.record.diagnostics) {
      iterations += d.qp_iterations;
      most = std::max(most, d.qp_iterations);
    }
    const std::size_t n = r.run.result.record.size();
    append_csv_field(out, r.scenario);
    out += ',';
    append_csv_field(out, r.rung);
    out += ',';
    append_csv_field(out, r.controller);
    out += ',';
    out += sim::to_string(r.run.result.status);
    for (double v : {r.run.result.stop_time, m.max_translation_error, m.rms_translation_error,
                     m.max_rotation_error, m.rms_rotation_error, m.max_tension_rate,
                     m.max_rms_tension_rate, m.has_cable_tensions ? m.max_cable_tension : 0.0,
                     m.has_cable_tensions ? m.min_cable_tension : 0.0, m.control_time_us.median,
                     m.control_time_us.p99, n > 0 ? iterations / static_cast<double>(n) : 0.0,
                     static_cast<double>(most)}) {
      out += ',';
      out += format_number(v);
    }
    // Steps on the limits, and with a cable slack (tension <= 0) or beyond tau_max (the plant's
    // cables: 0 without an elastic plant).
    for (std::size_t v :
         {m.bound_steps, m.rate_limited_steps, m.slack_cable_steps, m.cable_over_max_steps})
      out += ',' + std::to_string(v);
    out += '\n';
  }
  return out;
}

std::vector<LadderRow> run_ladder(const std::vector<Scenario>& scenarios,
                                  const std::string& out_dir, const LadderOptions& options) {
  std::vector<LadderRow> rows;
  const std::vector<std::string> scenario_names = ladder_scenario_names(scenarios);
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const Scenario& base = scenarios[s];
    const std::string& scenario_name = scenario_names[s];
    const std::vector<std::string> names = study_controllers(base, options.controllers);
    for (const LadderRung& rung : ladder_rungs(base, options.rules)) {
      const std::string dir = (fs::path(out_dir) / scenario_name / rung.name).string();
      StudyOptions study;
      study.on_progress = options.on_progress;
      if (options.on_start)
        study.on_start = [&](std::size_t, std::size_t, const std::string& controller) {
          options.on_start(scenario_name, rung.name, controller);
        };
      for (RunOutput& run : run_study(rung.scenario, names, dir, study)) {
        // The per-sample record is on disk now; the table needs only the metrics and diagnostics.
        run.result.record.pose.clear();
        run.result.record.pose_ref.clear();
        run.result.record.tensions.clear();
        run.result.record.length_rates.clear();
        run.result.record.cable_tensions.clear();
        rows.push_back({scenario_name, rung.name, run.controller, std::move(run)});
      }
    }
  }
  write_file_atomic((fs::path(out_dir) / "ladder.csv").string(), ladder_csv(rows));
  return rows;
}

}  // namespace cdpr::io
