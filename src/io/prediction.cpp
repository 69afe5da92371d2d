#include "cdpr/io/prediction.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numeric>
#include <vector>

#include "cdpr/core/error.hpp"
#include "cdpr/io/results.hpp"
#include "number_text.hpp"

namespace cdpr::io {
namespace fs = std::filesystem;

namespace {

std::string plant_text(const Scenario& s) {
  if (!s.plant) return "the ideal loop: rigid cables, the exact state at once";
  std::string text = "the robot as built (`plant`:";
  const sim::PlantSettings& p = *s.plant;
  if (p.robot || p.perturb) text += " a true robot that differs from the model,";
  if (p.cables) text += " elastic cables on winches,";
  if (p.sensing) text += " measurement noise,";
  if (p.delay_steps > 0) text += " a delay of " + std::to_string(p.delay_steps) + " steps,";
  text.back() = ')';
  return text;
}

}  // namespace

PredictionRun run_prediction(const Scenario& scenario, const PredictionOptions& options) {
  if (options.every < 1)
    throw InputError("--every", std::to_string(options.every), "an integer >= 1 (control steps)");
  if (!scenario.mpc)
    throw InputError("controllers.mpc", "missing",
                     "an MPC block (cdpr prediction measures the MPC's models)", scenario.path);
  sim::PredictionErrorSettings settings;
  settings.horizon = scenario.mpc->horizon;
  settings.time_step = scenario.simulation.control_period;
  settings.substeps = scenario.simulation.substeps;
  const std::shared_ptr<const trajectory::Trajectory> reference = scenario.make_reference();
  // The MPC's own model: what is measured is its prediction's error, also when the plant is
  // another robot (plant.robot, plant.perturb).
  sim::PredictionErrorObserver observer(*scenario.robot, *reference, settings, options.every);
  Scenario run_scenario_copy = scenario;
  run_scenario_copy.reference = reference;  // the observer samples the loop's own reference
  RunOptions run_options;
  run_options.on_progress = options.on_progress;
  run_options.observers.push_back(&observer);
  PredictionRun out;
  out.scenario = scenario.path;
  out.plant = plant_text(scenario);
  out.run = run_scenario(run_scenario_copy, "mpc", run_options);
  out.errors = observer.record();
  return out;
}

std::string prediction_csv(const sim::PredictionErrorRecord& errors) {
  std::string out = "t,model,stage,e_trans,e_rot\n";
  out.reserve(out.size() +
              errors.samples.size() * 2 * static_cast<std::size_t>(errors.horizon) * 56);
  for (const sim::PredictionSample& s : errors.samples) {
    for (const auto& [name, e] : {std::pair{"lti", &s.lti}, std::pair{"ltv", &s.ltv}}) {
      for (Eigen::Index k = 0; k < e->translation.size(); ++k) {
        detail::append_shortest(out, s.t);
        out += ',';
        out += name;
        out += ',';
        out += std::to_string(k + 1);
        out += ',';
        detail::append_shortest(out, e->translation[k]);
        out += ',';
        detail::append_shortest(out, e->rotation[k]);
        out += '\n';
      }
    }
  }
  return out;
}

std::string prediction_samples_csv(const sim::PredictionErrorRecord& errors) {
  std::string out = "t,x,y,z,roll,pitch,yaw,speed_ref,speed,angular_speed_ref,angular_speed\n";
  for (const sim::PredictionSample& s : errors.samples) {
    detail::append_shortest(out, s.t);
    for (int i = 0; i < 6; ++i) {
      out += ',';
      detail::append_shortest(out, s.pose[i]);
    }
    for (double v : {s.reference_speed, s.platform_speed, s.reference_angular_speed,
                     s.platform_angular_speed}) {
      out += ',';
      detail::append_shortest(out, v);
    }
    out += '\n';
  }
  return out;
}

namespace {

using Model = sim::PredictionModel;

const sim::StageErrors& errors_of(const sim::PredictionSample& s, Model model) {
  return model == Model::lti ? s.lti : s.ltv;
}

struct Stat {
  double mean = 0.0, max = 0.0;
  std::size_t count = 0;
};

//! Mean and max over the samples of stage `stage` (1-based), translation or rotation.
Stat stage_stat(const std::vector<sim::PredictionSample>& samples, Model model, int stage,
                bool rotation, const std::vector<std::size_t>* subset = nullptr) {
  Stat st;
  double sum = 0.0;
  const auto visit = [&](const sim::PredictionSample& s) {
    const sim::StageErrors& e = errors_of(s, model);
    const double v = rotation ? e.rotation[stage - 1] : e.translation[stage - 1];
    sum += v;
    st.max = std::max(st.max, v);
    ++st.count;
  };
  if (subset != nullptr)
    for (std::size_t i : *subset) visit(samples[i]);
  else
    for (const sim::PredictionSample& s : samples) visit(s);
  st.mean = st.count > 0 ? sum / static_cast<double>(st.count) : 0.0;
  return st;
}

std::string printf_string(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

//! 3 significant digits in a unit that keeps the number readable.
std::string length_text(double metres) {
  const double a = std::abs(metres);
  if (a == 0.0) return "0 m";
  if (a < 1e-3) return printf_string("%.3g µm", 1e6 * metres);
  if (a < 1.0) return printf_string("%.3g mm", 1e3 * metres);
  return printf_string("%.3g m", metres);
}

std::string angle_text(double radians) {
  const double a = std::abs(radians);
  if (a == 0.0) return "0 rad";
  if (a < 1e-3) return printf_string("%.3g µrad", 1e6 * radians);
  if (a < 1.0) return printf_string("%.3g mrad", 1e3 * radians);
  return printf_string("%.3g rad", radians);
}

std::string ratio_text(double a, double b) {
  if (b <= 0.0) return a > 0.0 ? "∞" : "—";
  return printf_string("%.3g×", a / b);
}

//! Sample indices split into `bins` groups of equal count by `key` (ascending).
std::vector<std::vector<std::size_t>> quantile_bins(
    const std::vector<sim::PredictionSample>& samples, double (*key)(const sim::PredictionSample&),
    int bins) {
  std::vector<std::size_t> order(samples.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key(samples[a]) < key(samples[b]); });
  std::vector<std::vector<std::size_t>> out(static_cast<std::size_t>(bins));
  for (std::size_t i = 0; i < order.size(); ++i)
    out[i * static_cast<std::size_t>(bins) / order.size()].push_back(order[i]);
  return out;
}

double speed_of(const sim::PredictionSample& s) { return s.platform_speed; }
double angular_speed_of(const sim::PredictionSample& s) { return s.platform_angular_speed; }

void errors_by_stage_table(std::string& out, const sim::PredictionErrorRecord& e) {
  const int n = e.horizon;
  std::vector<int> stages = {1, std::max(1, n / 2), n};
  stages.erase(std::unique(stages.begin(), stages.end()), stages.end());
  out += "| model | stage | ahead | mean e_trans | max e_trans | mean e_rot | max e_rot |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|\n";
  for (Model model : {Model::lti, Model::ltv})
    for (int k : stages) {
      const Stat tr = stage_stat(e.samples, model, k, false);
      const Stat rot = stage_stat(e.samples, model, k, true);
      out += "| " + std::string(sim::to_string(model)) + " | " + std::to_string(k) + " | " +
             printf_string("%.4g s", k * e.time_step) + " | " + length_text(tr.mean) + " | " +
             length_text(tr.max) + " | " + angle_text(rot.mean) + " | " + angle_text(rot.max) +
             " |\n";
    }
}

void by_speed_table(std::string& out, const sim::PredictionErrorRecord& e, bool angular) {
  const int n = e.horizon;
  const auto bins = quantile_bins(e.samples, angular ? angular_speed_of : speed_of, 4);
  out += angular ? "| platform angular speed | samples | mean e_rot LTI | mean e_rot LTV | LTI/LTV "
                   "| mean e_trans LTI | mean e_trans LTV |\n"
                 : "| platform speed | samples | mean e_trans LTI | mean e_trans LTV | LTI/LTV "
                   "| mean e_rot LTI | mean e_rot LTV |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const std::vector<std::size_t>& bin : bins) {
    if (bin.empty()) continue;
    const double lo = angular ? e.samples[bin.front()].platform_angular_speed
                              : e.samples[bin.front()].platform_speed;
    const double hi = angular ? e.samples[bin.back()].platform_angular_speed
                              : e.samples[bin.back()].platform_speed;
    const Stat lti_main = stage_stat(e.samples, Model::lti, n, angular, &bin);
    const Stat ltv_main = stage_stat(e.samples, Model::ltv, n, angular, &bin);
    const Stat lti_other = stage_stat(e.samples, Model::lti, n, !angular, &bin);
    const Stat ltv_other = stage_stat(e.samples, Model::ltv, n, !angular, &bin);
    const auto main_text = angular ? angle_text : length_text;
    const auto other_text = angular ? length_text : angle_text;
    out += "| " + printf_string(angular ? "%.3g" : "%.3g", lo) + " – " + printf_string("%.3g", hi) +
           (angular ? " rad/s" : " m/s") + " | " + std::to_string(bin.size()) + " | " +
           main_text(lti_main.mean) + " | " + main_text(ltv_main.mean) + " | " +
           ratio_text(lti_main.mean, ltv_main.mean) + " | " + other_text(lti_other.mean) + " | " +
           other_text(ltv_other.mean) + " |\n";
  }
}

std::string pose_text(const PoseVector& p) {
  return printf_string("(%.3f", p[0]) + printf_string(", %.3f", p[1]) +
         printf_string(", %.3f) m", p[2]) + printf_string(", rpy (%.3f", p[3]) +
         printf_string(", %.3f", p[4]) + printf_string(", %.3f) rad", p[5]);
}

void breakdown_section(std::string& out, const PredictionRun& r) {
  const sim::PredictionErrorRecord& e = r.errors;
  const int n = e.horizon;
  const Stat lti_tr = stage_stat(e.samples, Model::lti, n, false);
  const Stat ltv_tr = stage_stat(e.samples, Model::ltv, n, false);
  const Stat lti_rot = stage_stat(e.samples, Model::lti, n, true);
  const Stat ltv_rot = stage_stat(e.samples, Model::ltv, n, true);
  out += "- At the last stage (" + printf_string("%.4g s", n * e.time_step) +
         " ahead) the LTI model's mean error is " + length_text(lti_tr.mean) + " / " +
         angle_text(lti_rot.mean) + ", the LTV model's " + length_text(ltv_tr.mean) + " / " +
         angle_text(ltv_rot.mean) + ": LTI/LTV = " + ratio_text(lti_tr.mean, ltv_tr.mean) +
         " in translation, " + ratio_text(lti_rot.mean, ltv_rot.mean) + " in rotation.\n";
  // First stage from which LTI's mean translation error is at least twice LTV's.
  int from_stage = 0;
  for (int k = 1; k <= n && from_stage == 0; ++k) {
    const Stat a = stage_stat(e.samples, Model::lti, k, false);
    const Stat b = stage_stat(e.samples, Model::ltv, k, false);
    if (a.mean >= 2.0 * b.mean && a.mean > 0.0) from_stage = k;
  }
  out += from_stage > 0
             ? "- The LTI model's mean translation error is at least twice the LTV model's from "
               "stage " +
                   std::to_string(from_stage) + " (" +
                   printf_string("%.4g s", from_stage * e.time_step) + " ahead) on.\n"
             : "- The LTI model's mean translation error stays below twice the LTV model's over "
               "the whole horizon.\n";
  std::size_t lti_worse = 0;
  for (const sim::PredictionSample& s : e.samples)
    if (s.lti.translation[n - 1] > s.ltv.translation[n - 1]) ++lti_worse;
  out += "- LTI's last-stage translation error exceeds LTV's in " + std::to_string(lti_worse) +
         " of " + std::to_string(e.samples.size()) + " samples.\n";
  if (!e.samples.empty()) {
    const auto worst =
        std::max_element(e.samples.begin(), e.samples.end(), [&](const auto& a, const auto& b) {
          return a.lti.translation[n - 1] < b.lti.translation[n - 1];
        });
    out += "- Worst LTI sample: t = " + printf_string("%.4g s", worst->t) + " at " +
           pose_text(worst->pose) + ", speed " + printf_string("%.3g m/s", worst->platform_speed) +
           ", angular speed " + printf_string("%.3g rad/s", worst->platform_angular_speed) +
           ": LTI " + length_text(worst->lti.translation[n - 1]) + " / " +
           angle_text(worst->lti.rotation[n - 1]) + ", LTV " +
           length_text(worst->ltv.translation[n - 1]) + " / " +
           angle_text(worst->ltv.rotation[n - 1]) + ".\n";
  }
  const sim::Metrics& m = r.run.metrics;
  out += "- For scale: the MPC's closed-loop tracking error on this run is at most " +
         length_text(m.max_translation_error) + " / " + angle_text(m.max_rotation_error) +
         " (RMS " + length_text(m.rms_translation_error) +
         "); the LTI model's largest "
         "last-stage error is " +
         ratio_text(lti_tr.max, m.max_translation_error) + " the largest tracking error.\n\n";
  out += "By the platform's speed (quartiles of the samples), last stage:\n\n";
  by_speed_table(out, e, false);
  out += "\nBy the platform's angular speed (quartiles), last stage:\n\n";
  by_speed_table(out, e, true);
}

void run_section(std::string& out, const PredictionRun& r) {
  const sim::PredictionErrorRecord& e = r.errors;
  const sim::SimulationResult& res = r.run.result;
  out += "Scenario `" + r.scenario + "` (" + r.plant + ")";
  out += ": the MPC's run " +
         (res.status == sim::SimulationStatus::completed
              ? std::string("completed (") + printf_string("%.4g s", res.stop_time) + ")"
              : "stopped early at t = " + printf_string("%.4g s", res.stop_time) + " (" +
                    res.message + "); the samples end there") +
         ". " + std::to_string(e.samples.size()) + " samples, one every " +
         std::to_string(e.every) + " control steps (" +
         printf_string("%.4g s", e.every * e.time_step) + ")";
  out += e.skipped > 0 ? "; " + std::to_string(e.skipped) +
                             " sampled steps left out because the MPC did not apply its QP's "
                             "answer there.\n\n"
                       : ".\n\n";
}

}  // namespace

std::string prediction_report(const PredictionRun& run, const PredictionRun* sweep) {
  const sim::PredictionErrorRecord& e = run.errors;
  std::string out =
      "# MPC prediction error: " + fs::path(run.scenario).filename().string() + "\n\n";
  out +=
      "**What was measured.** Along the MPC's closed loop, at the sampled control steps, from "
      "the true plant state y₀ (not the measurement) and the tension plan U the MPC applied "
      "(N = " +
      std::to_string(e.horizon) + " stages of Δt = " + printf_string("%.4g s", e.time_step) +
      "), three open-loop predictions with the same piecewise-constant tensions:\n\n";
  out += "- **LTI** (the paper's MPC): the discrete model at y₀ held over the horizon;\n";
  out +=
      "- **LTV** (`model: ltv`): stage 0 discretised at y₀, stage k ≥ 1 at the reference at "
      "t + k·Δt;\n";
  out +=
      "- **truth**: the nonlinear rigid-body dynamics of the MPC's robot model (RK4 on SO(3), "
      "the scenario's sub-steps per Δt), without the disturbances (the MPC does not know "
      "them: this is the error of its model).\n\n";
  out +=
      "Errors at stage k (the state k·Δt ahead): e_trans = ‖p_pred − p_true‖, e_rot = angle "
      "of R_pred·R_trueᵀ. Every row is in `prediction.csv`, the sampled states in "
      "`samples.csv`.\n\n";
  run_section(out, run);
  out += "## Errors by stage\n\n";
  errors_by_stage_table(out, e);
  out += "\n## Where the LTI model breaks down\n\n";
  breakdown_section(out, run);
  if (sweep != nullptr) {
    out += "\n## Over the workspace: " + fs::path(sweep->scenario).filename().string() + "\n\n";
    run_section(out, *sweep);
    out +=
        "Rows in `sweep/prediction.csv` and `sweep/samples.csv`; `fig_error_vs_position` maps "
        "the last-stage errors over the positions.\n\n";
    errors_by_stage_table(out, sweep->errors);
    out += "\n";
    breakdown_section(out, *sweep);
  }
  out +=
      "\nFigures: `fig_error_vs_stage` (mean and max over the samples, per stage), "
      "`fig_error_vs_speed` (last-stage error against the platform's speed and angular "
      "speed), `fig_error_vs_position` (last-stage error over the positions of the " +
      std::string(sweep != nullptr ? "sweep" : "run") + "), each `.png` and `.svg`.\n";
  return out;
}

std::string prediction_summary_json(const PredictionRun& run, const PredictionRun* sweep) {
  nlohmann::ordered_json j;
  const auto describe = [](const PredictionRun& r) {
    nlohmann::ordered_json d;
    d["scenario"] = r.scenario;
    d["samples"] = r.errors.samples.size();
    d["skipped"] = r.errors.skipped;
    d["complete"] = r.run.result.status == sim::SimulationStatus::completed;
    d["stop_time"] = r.run.result.stop_time;
    d["max_translation_error"] = r.run.metrics.max_translation_error;
    d["max_rotation_error"] = r.run.metrics.max_rotation_error;
    return d;
  };
  j["horizon"] = run.errors.horizon;
  j["time_step"] = run.errors.time_step;
  j["every"] = run.errors.every;
  j["run"] = describe(run);
  j["sweep"] = sweep != nullptr ? describe(*sweep) : nlohmann::ordered_json(nullptr);
  return j.dump(2) + "\n";
}

void write_prediction(const std::string& dir, const PredictionRun& run,
                      const PredictionRun* sweep) {
  create_output_folder(dir);
  std::error_code ec;
  const fs::path d(dir);
  if (sweep != nullptr) {
    fs::create_directories(d / "sweep", ec);
    if (ec)
      throw Error((d / "sweep").string() + ": cannot create the folder (" + ec.message() + ")");
    write_file_atomic((d / "sweep" / "prediction.csv").string(), prediction_csv(sweep->errors));
    write_file_atomic((d / "sweep" / "samples.csv").string(),
                      prediction_samples_csv(sweep->errors));
  }
  write_file_atomic((d / "prediction.csv").string(), prediction_csv(run.errors));
  write_file_atomic((d / "samples.csv").string(), prediction_samples_csv(run.errors));
  write_file_atomic((d / "summary.json").string(), prediction_summary_json(run, sweep));
  write_file_atomic((d / "report.md").string(), prediction_report(run, sweep));  // last
}

}  // namespace cdpr::io
