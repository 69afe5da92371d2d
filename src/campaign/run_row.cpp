#include "cdpr/campaign/run_row.hpp"

#include <chrono>
#include <ctime>
#include <exception>
#include <stdexcept>

#include "cdpr/io/preflight_policy.hpp"
#include "cdpr/io/csv.hpp"
#include "cdpr/io/scenario_file.hpp"

namespace cdpr::campaign {

namespace {

constexpr const char* kMetricColumns[] = {
    "max_translation_error", "rms_translation_error", "max_rotation_error",
    "rms_rotation_error",    "max_tension",           "min_tension",
    "max_tension_rate",      "max_rms_tension_rate",  "energy"};

// RFC 4180 (io/csv.hpp), on one line: the results store reads runs.csv a line per row.
std::string csv_cell(const std::string& text) { return io::csv_field_one_line(text); }

// A run the pre-flight check refuses (its one-line reason).
struct PreflightRefusal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double thread_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

std::string runs_csv_header(const io::Campaign& campaign) {
  std::string h = "run,controller,sample";
  for (const io::VaryRule& r : campaign.vary) h += "," + csv_cell(r.path);
  for (const char* m : kMetricColumns) h += std::string(",") + m;
  h += ",status,max_cable_tension,min_cable_tension,stop_time,message";
  // Appended after the first columns of the contract, so that readers by position still work.
  h += ",bound_steps,rate_limited_steps";
  return h;
}

std::size_t runs_csv_fields(const io::Campaign& campaign) {
  return 3 + campaign.vary.size() + std::size(kMetricColumns) + 5 + 2;
}

RunResult execute_run(const io::Campaign& campaign, std::size_t run, io::RunOutput* output) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_seconds();
  const io::RunSpec spec = campaign.run_spec(run);
  RunResult result;
  result.run = run;
  std::string row =
      std::to_string(run) + "," + csv_cell(spec.controller) + "," + std::to_string(spec.sample);
  for (const std::string& v : spec.values) row += "," + csv_cell(v);
  try {
    const io::Scenario scenario =
        io::parse_scenario(campaign.variant_scenario_yaml(run),
                           campaign.scenario_path + " (campaign run " + std::to_string(run) + ")",
                           campaign.scenario_dir());
    // The pre-flight policy of every entry point: a refused run is a row, not a simulation.
    if (const io::PreflightDecision preflight = io::preflight_scenario(scenario);
        preflight.refused && !campaign.force_preflight)
      throw PreflightRefusal(preflight.refusal);
    io::RunOutput out = io::run_scenario(scenario, spec.controller);
    const sim::Metrics& m = out.metrics;
    for (const double v : {m.max_translation_error, m.rms_translation_error, m.max_rotation_error,
                           m.rms_rotation_error, m.max_tension, m.min_tension, m.max_tension_rate,
                           m.max_rms_tension_rate, m.energy})
      row += "," + io::shortest_number(v);
    row += ",";
    row += sim::to_string(out.result.status);
    if (m.has_cable_tensions)
      row += "," + io::shortest_number(m.max_cable_tension) + "," +
             io::shortest_number(m.min_cable_tension);
    else
      row += ",,";
    row += "," + io::shortest_number(out.result.stop_time) + "," + csv_cell(out.result.message);
    row += "," + std::to_string(m.bound_steps) + "," + std::to_string(m.rate_limited_steps);
    result.failed = out.result.status != sim::SimulationStatus::completed;
    if (output) *output = std::move(out);
  } catch (const PreflightRefusal& refusal) {
    for (std::size_t i = 0; i < std::size(kMetricColumns); ++i) row += ",";
    row += ",refused,,,," + csv_cell(refusal.what()) + ",,";
    result.failed = result.refused = true;
  } catch (const std::exception& e) {
    // A run that cannot be built or run is a row of its own, not the end of the campaign.
    for (std::size_t i = 0; i < std::size(kMetricColumns); ++i) row += ",";
    row += ",error,,,," + csv_cell(e.what()) + ",,";
    result.failed = true;
  }
  result.row = std::move(row);
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.cpu_seconds = thread_cpu_seconds() - cpu_start;
  return result;
}

}  // namespace cdpr::campaign
