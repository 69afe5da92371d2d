#include "cdpr/io/study.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "cdpr/control/mpc.hpp"
#include "cdpr/core/error.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"

namespace cdpr::io {
namespace fs = std::filesystem;

namespace {

//! Forwards to the MPC and hands each step's QP to a callback (for the QP dump).
class ObservedMpc final : public control::Controller {
 public:
  ObservedMpc(control::MpcController& mpc,
              const std::function<void(double, const qp::Problem&, const qp::Result&)>& callback)
      : mpc_(mpc), callback_(callback) {}
  std::string_view name() const override { return mpc_.name(); }
  void reset(double t0, const control::PlatformState& state,
             const trajectory::Trajectory& reference) override {
    mpc_.reset(t0, state, reference);
  }
  void step(double t, const control::PlatformState& state, const trajectory::Trajectory& reference,
            VectorX& tensions, control::ControlDiagnostics& diagnostics) override {
    mpc_.step(t, state, reference, tensions, diagnostics);
    callback_(t, mpc_.last_problem(), mpc_.last_result());
  }

 private:
  control::MpcController& mpc_;
  const std::function<void(double, const qp::Problem&, const qp::Result&)>& callback_;
};

}  // namespace

RunOutput run_scenario(const Scenario& scenario, const std::string& controller_name,
                       const RunOptions& options) {
  std::unique_ptr<control::Controller> controller = make_controller(scenario, controller_name);
  const std::shared_ptr<const trajectory::Trajectory> reference = scenario.make_reference();
  sim::SimulationConfig config = scenario.simulation;
  config.on_progress = options.on_progress;
  RunOutput out;
  out.controller = controller_name;
  auto* mpc = dynamic_cast<control::MpcController*>(controller.get());
  if (options.on_mpc_qp && mpc != nullptr) {
    ObservedMpc observed(*mpc, options.on_mpc_qp);
    out.result = sim::simulate(*scenario.robot, *reference, observed, config);
  } else {
    out.result = sim::simulate(*scenario.robot, *reference, *controller, config);
  }
  out.metrics = sim::compute_metrics(out.result.record, config.control_period);
  return out;
}

void write_run(const std::string& dir, const RunOutput& run) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the output folder (" + ec.message() + ")");
  // metrics.json last: its presence with complete=true marks a finished run.
  write_file_atomic((fs::path(dir) / "timeseries.csv").string(), timeseries_csv(run.result.record));
  write_file_atomic((fs::path(dir) / "metrics.json").string(),
                    metrics_json(run.metrics, run.result, run.controller));
}

std::string metrics_csv(const std::vector<RunOutput>& runs) {
  // Shortest round-trip numbers: metrics.csv says exactly what each metrics.json says.
  std::string out =
      "controller,max_translation_error,rms_translation_error,max_rotation_error,"
      "rms_rotation_error,max_tension,min_tension,max_tension_rate,max_rms_tension_rate,energy,"
      "control_time_median_us,control_time_p99_us,control_time_max_us,stop_time\n";
  for (const RunOutput& r : runs) {
    const sim::Metrics& m = r.metrics;
    out += r.controller;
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
  if (s.mpc)
    c["mpc"] = {{"horizon", s.mpc->horizon},
                {"weight_pose", to_list(s.mpc->weight_pose)},
                {"weight_velocity", to_list(s.mpc->weight_velocity)},
                {"weight_tension", s.mpc->weight_tension},
                {"max_tension_rate", s.mpc->max_tension_rate}};
  j["controllers"] = c;
  j["tension_distribution"] = {{"wrench_weights", to_list(s.tension.wrench_weights)}};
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

std::string study_python_dir() {
  const fs::path installed = fs::path(CDPR_PYTHON_INSTALL_DIR) / "cdpr_study";
  if (fs::exists(installed)) return CDPR_PYTHON_INSTALL_DIR;
  return CDPR_PYTHON_SOURCE_DIR;
}

}  // namespace cdpr::io
