#include "cdpr/io/workspace_output.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>

#include "cdpr/core/error.hpp"
#include "cdpr/io/results.hpp"
#include "number_text.hpp"

namespace cdpr::io {
namespace fs = std::filesystem;
namespace {

//! True when the grid varies some angle: each position then carries several orientations.
bool orientation_grid(const analysis::WorkspaceResult& result) {
  return static_cast<long long>(result.points.size()) > result.positions;
}

//! The volume of the feasible positions (m³): feasible poses × S³ without an orientation grid
//! (the contract's feasible × S³), else positions feasible in every orientation × S³ (counting
//! poses would add orientations up as if they were volume).
double feasible_volume(const analysis::WorkspaceResult& result) {
  double cell = 1.0;
  for (int k = 0; k < 3; ++k) cell *= result.grid.axes[static_cast<std::size_t>(k)].step;
  return static_cast<double>(orientation_grid(result) ? result.feasible_positions
                                                      : result.feasible) *
         cell;
}

nlohmann::ordered_json pose_json(const PoseVector& x) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (int k = 0; k < 6; ++k) j.push_back(x[k]);
  return j;
}

nlohmann::ordered_json extreme_json(const analysis::WorkspaceResult& result, long long index) {
  if (index < 0) return nullptr;
  return {{"capacity_margin", result.points[static_cast<std::size_t>(index)].capacity_margin},
          {"pose", pose_json(result.grid.pose(index))}};
}

std::string pose_text(const PoseVector& x) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "[%.4g, %.4g, %.4g, %.4g, %.4g, %.4g]", x[0], x[1], x[2], x[3],
                x[4], x[5]);
  return buf;
}

}  // namespace

std::string workspace_csv(const analysis::WorkspaceResult& result, bool clearance_column) {
  std::string out;
  out.reserve(result.points.size() * 120 + 128);
  out += "x,y,z,roll,pitch,yaw,feasible,capacity_margin,min_static_tension,max_static_tension";
  out += clearance_column ? ",min_cable_clearance\n" : "\n";
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const PoseVector x = result.grid.pose(static_cast<long long>(i));
    const analysis::WorkspacePoint& p = result.points[i];
    for (int k = 0; k < 6; ++k) detail::append_shortest(out, x[k]), out += ',';
    out += p.feasible ? "1," : "0,";
    detail::append_shortest(out, p.capacity_margin);
    out += ',';
    detail::append_shortest(out, p.min_static_tension);
    out += ',';
    detail::append_shortest(out, p.max_static_tension);
    if (clearance_column) {
      out += ',';
      detail::append_shortest(out, p.cable_clearance);
    }
    out += '\n';
  }
  return out;
}

std::string workspace_summary_json(const WorkspaceRun& run) {
  const analysis::WorkspaceResult& r = run.result;
  const auto poses = static_cast<long long>(r.points.size());
  nlohmann::ordered_json j;
  j["poses"] = poses;
  j["feasible"] = r.feasible;
  j["feasible_fraction"] =
      poses > 0 ? static_cast<double>(r.feasible) / static_cast<double>(poses) : 0.0;
  j["volume"] = feasible_volume(r);
  if (orientation_grid(r)) {
    j["positions"] = r.positions;
    j["feasible_positions"] = r.feasible_positions;
    j["orientations_per_position"] = poses / std::max(1LL, r.positions);
  }
  if (run.settings.min_cable_clearance)
    j["min_cable_clearance"] = *run.settings.min_cable_clearance;
  j["robot"] = run.robot->name();
  j["robot_file"] = run.robot_file;
  static const char* names[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  nlohmann::ordered_json grid;
  for (int k = 0; k < 6; ++k) {
    const analysis::GridAxis& a = r.grid.axes[static_cast<std::size_t>(k)];
    grid[names[k]] = {{"min", a.min}, {"max", a.max}, {"step", a.step}, {"count", a.count()}};
  }
  j["grid"] = grid;
  j["moment_length"] = run.settings.margin.moment_length;
  j["external_wrench_min"] = pose_json(run.settings.margin.external_wrench_min);
  j["external_wrench_max"] = pose_json(run.settings.margin.external_wrench_max);
  j["smallest_margin"] = extreme_json(r, r.smallest_margin);
  j["largest_margin"] = extreme_json(r, r.largest_margin);
  j["smallest_feasible_margin"] = extreme_json(r, r.smallest_feasible_margin);
  nlohmann::ordered_json anchors = nlohmann::ordered_json::array();
  for (int i = 0; i < run.robot->num_cables(); ++i) {
    const Vector3 a = run.robot->anchors_world().col(i);
    anchors.push_back({a.x(), a.y(), a.z()});
  }
  j["anchors"] = anchors;
  return j.dump(2) + "\n";
}

std::string workspace_report_md(const WorkspaceRun& run) {
  const analysis::WorkspaceResult& r = run.result;
  const auto poses = static_cast<long long>(r.points.size());
  char line[512];
  std::string md = "# Wrench-feasible workspace of " + run.robot->name() + "\n\n";
  std::snprintf(
      line, sizeof line, "- Poses: %lld; feasible: %lld (%.1f %%); feasible volume: %.4g m^3.\n",
      poses, r.feasible,
      poses > 0 ? 100.0 * static_cast<double>(r.feasible) / static_cast<double>(poses) : 0.0,
      feasible_volume(r));
  md += line;
  if (orientation_grid(r)) {
    // The volume counts positions, the share counts orientations: one number each.
    std::snprintf(
        line, sizeof line,
        "- Positions: %lld; feasible in every one of their %lld orientations: %lld "
        "(the volume above); feasible orientations: %.1f %% of the poses.\n",
        r.positions, poses / std::max(1LL, r.positions), r.feasible_positions,
        poses > 0 ? 100.0 * static_cast<double>(r.feasible) / static_cast<double>(poses) : 0.0);
    md += line;
  }
  if (run.settings.min_cable_clearance) {
    std::snprintf(line, sizeof line,
                  "- Interference: a pose counts as feasible only where no two cables come "
                  "closer than %.4g m.\n",
                  *run.settings.min_cable_clearance);
    md += line;
  }
  const bool external = !run.settings.margin.external_wrench_min.isZero() ||
                        !run.settings.margin.external_wrench_max.isZero();
  std::snprintf(line, sizeof line,
                "- Required wrench: the platform's weight%s; moments divided by %.4g m.\n",
                external ? " and every external wrench of the given box" : " alone",
                run.settings.margin.moment_length);
  md += line;
  for (const auto& [label, index] :
       {std::pair{"Smallest", r.smallest_margin}, std::pair{"Largest", r.largest_margin}}) {
    if (index < 0) continue;
    std::snprintf(line, sizeof line, "- %s capacity margin: %.4g N at pose %s.\n", label,
                  r.points[static_cast<std::size_t>(index)].capacity_margin,
                  pose_text(r.grid.pose(index)).c_str());
    md += line;
  }
  // The extent of the feasible poses along every axis that varies: how far it can move or tilt.
  if (r.feasible > 0) {
    static const char* axes[] = {"x", "y", "z", "roll", "pitch", "yaw"};
    static const char* units[] = {"m", "m", "m", "rad", "rad", "rad"};
    PoseVector lo = PoseVector::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      if (!r.points[i].feasible) continue;
      const PoseVector x = r.grid.pose(static_cast<long long>(i));
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    for (int k = 0; k < 6; ++k) {
      if (r.grid.axes[static_cast<std::size_t>(k)].count() < 2) continue;
      std::snprintf(line, sizeof line, "- Feasible %s from %.4g to %.4g %s.\n", axes[k], lo[k],
                    hi[k], units[k]);
      md += line;
    }
  }
  md +=
      "\nA pose is feasible when tensions within the limits hold the platform at rest there "
      "(for every wrench of the required set); its capacity margin is the signed distance "
      "(N) from the required wrench set to the nearest facet of the available wrench set, "
      "positive inside. See docs/workspace.md.\n";
  return md;
}

void write_workspace(const std::string& dir, const WorkspaceRun& run) {
  // Every text first: one that cannot be made (a name the JSON writer refuses) leaves no file,
  // rather than a workspace.csv without its summary.json.
  const std::string csv = workspace_csv(run.result, run.settings.min_cable_clearance.has_value());
  const std::string summary = workspace_summary_json(run);
  const std::string report = workspace_report_md(run);
  create_output_folder(dir);
  write_file_atomic((fs::path(dir) / "workspace.csv").string(), csv);
  write_file_atomic((fs::path(dir) / "summary.json").string(), summary);
  write_file_atomic((fs::path(dir) / "report.md").string(), report);  // last: marks it complete
}

}  // namespace cdpr::io
