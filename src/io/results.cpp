#include "cdpr/io/results.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "cdpr/core/error.hpp"
#include "cdpr/io/csv.hpp"
#include "number_text.hpp"

namespace cdpr::io {
namespace fs = std::filesystem;

void write_file_atomic(const std::string& path, const std::string& contents) {
  const fs::path target(path);
  fs::path tmp = target;
  tmp += ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw Error(path + ": cannot open " + tmp.filename().string() + " for writing (" +
                  std::strerror(errno) + ")");
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw Error(path + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    // The rename's error, not the clean-up's: reusing `ec` once printed "(Success)".
    std::error_code ignored;
    fs::remove(tmp, ignored);
    if (fs::is_directory(target, ignored))
      throw InputError("", "a folder in the way of an output file (" + ec.message() + ")",
                       "a path where the file " + target.filename().string() +
                           " can be written (remove or rename that folder)",
                       path);
    throw Error(path + ": cannot rename " + tmp.filename().string() + " into place (" +
                ec.message() + ")");
  }
}

void create_output_folder(const std::string& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  const std::string expected =
      "an output folder (an existing one, or a path where one can be created)";
  // The first part of the path that exists decides: a file there can never hold a folder.
  for (fs::path p = fs::path(dir).lexically_normal(); !p.empty(); p = p.parent_path()) {
    const fs::file_status status = fs::status(p, ec);
    if (fs::exists(status) && !fs::is_directory(status)) {
      const std::string what =
          fs::is_regular_file(status) ? "an existing file" : "an existing non-folder";
      throw InputError("",
                       p.string() == fs::path(dir).lexically_normal().string()
                           ? what
                           : what + " at " + p.string(),
                       expected, dir);
    }
    if (fs::exists(status) || p == p.parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the output folder (" + ec.message() + ")");
}

std::string timeseries_csv(const sim::Record& record) {
  const int m = record.num_cables;
  std::string out;
  out.reserve(record.size() * static_cast<std::size_t>(40 + 2 * m) * 12 + 512);
  out += "t,x,y,z,roll,pitch,yaw,x_ref,y_ref,z_ref,roll_ref,pitch_ref,yaw_ref,e_trans,e_rot";
  for (int i = 1; i <= m; ++i) out += ",tension_" + std::to_string(i);
  out += ",tension_case,wrench_error,qp_status,qp_iterations,kkt_residual,clipped,control_time_us";
  // An elastic plant: the tension each cable exerts on the platform (the contract's Part 2).
  const bool cable_tensions = record.has_cable_tensions;
  if (cable_tensions)
    for (int i = 1; i <= m; ++i) out += ",cable_tension_" + std::to_string(i);
  // Sagging cables: each one's sag (m), docs/geometry.md.
  const bool cable_sags = record.has_cable_sags;
  if (cable_sags)
    for (int i = 1; i <= m; ++i) out += ",cable_sag_" + std::to_string(i);
  out += '\n';
  for (std::size_t k = 0; k < record.size(); ++k) {
    detail::append_shortest(out, record.time[k]);
    for (int j = 0; j < 6; ++j) out += ',', detail::append_shortest(out, record.pose[k][j]);
    for (int j = 0; j < 6; ++j) out += ',', detail::append_shortest(out, record.pose_ref[k][j]);
    out += ',', detail::append_shortest(out, record.error_translation[k]);
    out += ',', detail::append_shortest(out, record.error_rotation[k]);
    for (int i = 0; i < m; ++i) out += ',', detail::append_shortest(out, record.tensions[k][i]);
    const control::ControlDiagnostics& d = record.diagnostics[k];
    out += ',';
    append_csv_field(out, tension::to_string(d.tension_case));
    out += ',', detail::append_shortest(out, d.wrench_error_norm);
    out += ',';
    append_csv_field(out, qp::to_string(d.qp_status));
    out += ',' + std::to_string(d.qp_iterations);
    out += ',', detail::append_shortest(out, d.kkt_residual);
    out += d.clipped ? ",1" : ",0";
    out += ',', detail::append_shortest(out, record.control_time_us[k]);
    if (cable_tensions)
      for (int i = 0; i < m; ++i)
        out += ',', detail::append_shortest(out, record.cable_tensions[k][i]);
    if (cable_sags)
      for (int i = 0; i < m; ++i) out += ',', detail::append_shortest(out, record.cable_sags[k][i]);
    out += '\n';
  }
  return out;
}

std::string metrics_json(const sim::Metrics& m, const sim::SimulationResult& result,
                         const std::string& controller) {
  nlohmann::ordered_json j;
  j["controller"] = controller;
  j["max_translation_error"] = m.max_translation_error;
  j["rms_translation_error"] = m.rms_translation_error;
  j["max_rotation_error"] = m.max_rotation_error;
  j["rms_rotation_error"] = m.rms_rotation_error;
  j["max_tension"] = m.max_tension;
  j["min_tension"] = m.min_tension;
  j["max_tension_rate"] = m.max_tension_rate;
  j["max_rms_tension_rate"] = m.max_rms_tension_rate;
  j["energy"] = m.energy;
  if (m.has_cable_tensions) {
    j["max_cable_tension"] = m.max_cable_tension;
    j["min_cable_tension"] = m.min_cable_tension;
  }
  j["control_time_us"] = {{"median", m.control_time_us.median},
                          {"p99", m.control_time_us.p99},
                          {"max", m.control_time_us.max}};
  // Steps on the tension limits (see sim::SaturationCounts): a run can complete with its
  // tensions banging between τmin and τmax, and these say so.
  j["tension_fallback_steps"] = m.saturation.tension_fallback;
  j["clipped_steps"] = m.saturation.clipped;
  j["saturated_steps"] = m.saturation.saturated;
  // Steps on the tension bounds or on the rate cap, whatever the controller did to get there (an
  // MPC plans onto its QP's bounds without falling back or clipping): docs/interfaces.md, Part 3.
  j["bound_steps"] = m.bound_steps;
  j["rate_limited_steps"] = m.rate_limited_steps;
  j["tension_max_steps"] = m.tension_max_steps;
  if (m.has_cable_tensions) {
    j["cable_over_max_steps"] = m.cable_over_max_steps;
    j["slack_cable_steps"] = m.slack_cable_steps;
  }
  j["status"] = std::string(sim::to_string(result.status));
  j["complete"] = result.status == sim::SimulationStatus::completed;
  j["stop_time"] = result.stop_time;
  if (!result.message.empty()) j["message"] = result.message;
  j["samples"] = result.record.size();
  return j.dump(2) + "\n";
}

}  // namespace cdpr::io
