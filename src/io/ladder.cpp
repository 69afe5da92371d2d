#include "cdpr/io/ladder.hpp"

#include <filesystem>

#include "cdpr/core/error.hpp"
#include "cdpr/io/results.hpp"

namespace cdpr::io {
namespace fs = std::filesystem;

namespace {

sim::WinchSettings ladder_winch() {
  // A drum of Ø 10 cm on a motor + gearbox reflected to 0.01 kg·m² (docs/ladder.md cites the
  // public models these come from); 1000 N·m is 20 kN of cable tension, above every τmax here.
  sim::WinchSettings w;
  w.drum_radius = 0.05;
  w.inertia = 0.01;
  w.viscous_friction = 0.05;
  w.coulomb_friction = 0.5;
  w.max_torque = 1000.0;
  return w;
}

std::string stem(const std::string& path) { return fs::path(path).stem().string(); }

}  // namespace

std::vector<LadderRung> ladder_rungs(const Scenario& base, std::uint64_t seed) {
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
  plant.delay_steps = 1;
  add("delay", "+ one control period between a measurement and its tension");
  plant.sensing = sim::SensingSettings{1e-5, 1e-5, 50.0};
  add("noise", "+ 10 um / 10 urad white noise on the pose, velocities by filtered differences");
  plant.cables = sim::CableSettings{VectorX::Constant(base.robot->num_cables(), 2e6), 2e3};
  plant.winches = ladder_winch();
  add("winches", "+ elastic cables (EA 2e6 N) wound by winches (r 5 cm, J 0.01 kg m^2, friction)");
  plant.perturb = sim::RobotPerturbation{1.1, Vector3(0.0, 0.02, 0.0), 1.2, 0.005};
  add("model_error", "+ true mass x1.1, CoM +2 cm, inertia x1.2, anchors sigma 5 mm");
  return rungs;
}

std::string ladder_csv(const std::vector<LadderRow>& rows) {
  std::string out =
      "scenario,rung,controller,status,stop_time,max_translation_error,rms_translation_error,"
      "max_rotation_error,rms_rotation_error,max_tension_rate,max_rms_tension_rate,"
      "max_cable_tension,min_cable_tension,control_time_median_us,control_time_p99_us,"
      "qp_iterations_mean,qp_iterations_max\n";
  for (const LadderRow& r : rows) {
    const sim::Metrics& m = r.run.metrics;
    double iterations = 0.0;
    int most = 0;
    for (const control::ControlDiagnostics& d : r.run.result.record.diagnostics) {
      iterations += d.qp_iterations;
      most = std::max(most, d.qp_iterations);
    }
    const std::size_t n = r.run.result.record.size();
    out += r.scenario + ',' + r.rung + ',' + r.controller + ',' +
           std::string(sim::to_string(r.run.result.status));
    for (double v : {r.run.result.stop_time, m.max_translation_error, m.rms_translation_error,
                     m.max_rotation_error, m.rms_rotation_error, m.max_tension_rate,
                     m.max_rms_tension_rate, m.has_cable_tensions ? m.max_cable_tension : 0.0,
                     m.has_cable_tensions ? m.min_cable_tension : 0.0, m.control_time_us.median,
                     m.control_time_us.p99, n > 0 ? iterations / static_cast<double>(n) : 0.0,
                     static_cast<double>(most)}) {
      out += ',';
      out += format_number(v);
    }
    out += '\n';
  }
  return out;
}

std::vector<LadderRow> run_ladder(const std::vector<Scenario>& scenarios,
                                  const std::string& out_dir, const LadderOptions& options) {
  std::vector<LadderRow> rows;
  for (const Scenario& base : scenarios) {
    const std::vector<std::string> names = study_controllers(base, options.controllers);
    for (const LadderRung& rung : ladder_rungs(base)) {
      const std::string dir = (fs::path(out_dir) / stem(base.path) / rung.name).string();
      StudyOptions study;
      study.on_progress = options.on_progress;
      if (options.on_start)
        study.on_start = [&](std::size_t, std::size_t, const std::string& controller) {
          options.on_start(stem(base.path), rung.name, controller);
        };
      for (RunOutput& run : run_study(rung.scenario, names, dir, study)) {
        // The per-sample record is on disk now; the table needs only the metrics and diagnostics.
        run.result.record.pose.clear();
        run.result.record.pose_ref.clear();
        run.result.record.tensions.clear();
        run.result.record.length_rates.clear();
        run.result.record.cable_tensions.clear();
        rows.push_back({stem(base.path), rung.name, run.controller, std::move(run)});
      }
    }
  }
  write_file_atomic((fs::path(out_dir) / "ladder.csv").string(), ladder_csv(rows));
  return rows;
}

}  // namespace cdpr::io
