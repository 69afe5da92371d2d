#include "cdpr/io/replay.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cdpr/core/error.hpp"
#include "cdpr/io/results.hpp"
#include "replay_template.hpp"

namespace cdpr::io {
namespace {

constexpr std::string_view kDataMarker = "@CDPR_REPLAY_DATA@";

//! A JSON string of arbitrary text (invalid UTF-8 replaced, not refused).
std::string json_string(const std::string& text) {
  return nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

//! A number with at most `decimals` decimals, trailing zeros dropped: the page's resolution
//! (1 µm, 1 µrad, 0.01 N) at a fraction of the shortest round-trip form's size.
void append_number(std::string& out, double value, int decimals) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  char buffer[64];
  int length = std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  if (length <= 0 || length >= static_cast<int>(sizeof buffer)) {
    out += format_number(value);
    return;
  }
  std::string_view text(buffer, static_cast<std::size_t>(length));
  if (text.find('.') != std::string_view::npos) {
    while (text.back() == '0') text.remove_suffix(1);
    if (text.back() == '.') text.remove_suffix(1);
  }
  if (text == "-0") text = "0";
  out += text;
}

//! `width` values per kept sample, flattened: get(k, c) for each kept k and c < width.
template <typename Get>
void append_samples(std::string& out, const std::vector<std::size_t>& samples, int width,
                    int decimals, Get get) {
  out += '[';
  bool first = true;
  for (std::size_t k : samples)
    for (int c = 0; c < width; ++c) {
      if (!first) out += ',';
      first = false;
      append_number(out, get(k, c), decimals);
    }
  out += ']';
}

void append_vector(std::string& out, const Eigen::Ref<const VectorX>& v, int decimals) {
  out += '[';
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) out += ',';
    append_number(out, v[i], decimals);
  }
  out += ']';
}

//! The data block: JSON in which '<', '>' and '&' appear only as \u escapes, so that no text from
//! an input file (say a robot named "</script><img …>") can end the script element or open a tag.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

}  // namespace

ReplayRun replay_run(const RunOutput& run) {
  ReplayRun replay;
  replay.controller = run.controller;
  replay.result = &run.result;
  // With elastic cables or winches the page shows the tension in each cable at the platform
  // (what the platform feels), not the controller's command.
  if (run.result.record.has_cable_tensions)
    replay.cable_tensions = &run.result.record.cable_tensions;
  return replay;
}

std::string replay_html(const Scenario& scenario, const std::vector<ReplayRun>& runs,
                        const ReplaySampling& sampling) {
  if (runs.empty()) throw ArgumentError("replay_html: no runs");
  const model::RobotModel& robot = *scenario.robot;
  const int m = robot.num_cables();
  const bool cable_tensions = runs.front().cable_tensions != nullptr;

  std::string json = "{\"format\":\"cdpr-replay-1\",\"robot\":{\"name\":";
  json += json_string(robot.name());
  json += ",\"file\":" + json_string(scenario.robot_path);
  json += ",\"anchors\":";
  append_vector(json, robot.anchors_world().reshaped(), 6);
  json += ",\"attachments\":";
  append_vector(json, robot.attachments_platform().reshaped(), 6);
  json += ",\"tension_min\":";
  append_vector(json, robot.tension_min(), 2);
  json += ",\"tension_max\":";
  append_vector(json, robot.tension_max(), 2);
  json += "},\"scenario\":{\"file\":" + json_string(scenario.path) + ",\"disturbances\":[";
  for (std::size_t d = 0; d < scenario.simulation.disturbances.size(); ++d) {
    const sim::Disturbance& disturbance = scenario.simulation.disturbances[d];
    if (d) json += ',';
    json += "{\"start\":" + format_number(disturbance.start) +
            ",\"duration\":" + format_number(disturbance.duration) + ",\"wrench\":";
    append_vector(json, disturbance.wrench, 6);
    json += '}';
  }
  json += "]},\"tension_source\":";
  json += json_string(cable_tensions ? "cable tensions" : "commanded tensions");
  json += ",\"runs\":[";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const ReplayRun& run = runs[r];
    if (run.result == nullptr) throw ArgumentError("replay_html: a run without a result");
    const sim::Record& record = run.result->record;
    if (record.size() == 0)
      throw ArgumentError("replay_html: run " + run.controller + " has no samples");
    const std::vector<VectorX>& tensions =
        run.cable_tensions != nullptr ? *run.cable_tensions : record.tensions;
    if (tensions.size() != record.size())
      throw ArgumentError("replay_html: the tension source of " + run.controller +
                          " has another length than its record");
    const std::vector<std::size_t> samples =
        replay_sample_indices(record, tensions, scenario.simulation.disturbances, sampling);
    if (r) json += ',';
    json += "{\"controller\":" + json_string(run.controller);
    json += ",\"complete\":";
    json += run.result->status == sim::SimulationStatus::completed ? "true" : "false";
    json += ",\"stop_time\":" + format_number(run.result->stop_time);
    json += ",\"message\":" + json_string(run.result->message);
    json += ",\"t\":";
    append_samples(json, samples, 1, 6, [&](std::size_t k, int) { return record.time[k]; });
    json += ",\"pose\":";
    append_samples(json, samples, 6, 6, [&](std::size_t k, int c) { return record.pose[k][c]; });
    json += ",\"ref\":";
    append_samples(json, samples, 6, 6,
                   [&](std::size_t k, int c) { return record.pose_ref[k][c]; });
    json += ",\"e_trans\":";
    append_samples(json, samples, 1, 9,
                   [&](std::size_t k, int) { return record.error_translation[k]; });
    json += ",\"tension\":";
    append_samples(json, samples, m, 2, [&](std::size_t k, int c) { return tensions[k][c]; });
    json += '}';
  }
  json += "]}";

  const std::string_view page = replay_template();
  const std::size_t at = page.find(kDataMarker);
  if (at == std::string_view::npos) throw Error("the replay page template has no data marker");
  std::string html;
  html.reserve(page.size() + json.size());
  html += page.substr(0, at);
  html += script_safe(json);
  html += page.substr(at + kDataMarker.size());
  return html;
}

void write_replay(const std::string& path, const Scenario& scenario,
                  const std::vector<ReplayRun>& runs) {
  write_file_atomic(path, replay_html(scenario, runs));
}

}  // namespace cdpr::io
