#include "cdpr/io/calibration_file.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "cdpr/core/error.hpp"
#include "csv_cells.hpp"
#include "yaml_util.hpp"

namespace cdpr::io {
namespace {

constexpr std::array<std::string_view, 6> kPoseColumns = {"x", "y", "z", "roll", "pitch", "yaw"};

double parse_cell(std::string_view cell, const std::string& column, const std::string& unit,
                  const std::string& file, int line) {
  const std::string text(cell);
  const std::string expected = "a finite number (" + unit + ")";
  char* end = nullptr;
  errno = 0;
  const double value = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value))
    throw InputError(column, detail::shown_cell(cell), expected, file, line);
  return value;
}

}  // namespace

analysis::CalibrationMeasurements parse_calibration_csv(const std::string& text, int num_cables,
                                                        const std::string& file) {
  std::vector<std::string> columns;
  for (int i = 1; i <= num_cables; ++i) columns.push_back("l_" + std::to_string(i));
  std::string lengths_header;
  for (std::size_t c = 0; c < columns.size(); ++c) lengths_header += (c ? "," : "") + columns[c];
  const std::string header_text = "the header " + lengths_header +
                                  ", optionally preceded by x,y,z,roll,pitch,yaw (poses known)";
  bool header_seen = false, with_poses = false;
  std::vector<std::vector<double>> rows;
  int line_number = 0, last_data_line = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t newline = text.find('\n', start);
    const std::string_view line = detail::trim_cell(std::string_view(text).substr(
        start, newline == std::string::npos ? std::string::npos : newline - start));
    start = newline == std::string::npos ? text.size() + 1 : newline + 1;
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> cells = detail::split_commas(line);
    if (!header_seen) {
      with_poses = cells.size() == columns.size() + kPoseColumns.size();
      bool matches = with_poses || cells.size() == columns.size();
      const std::size_t first = with_poses ? kPoseColumns.size() : 0;
      for (std::size_t c = 0; matches && c < first; ++c) matches = cells[c] == kPoseColumns[c];
      for (std::size_t c = first; matches && c < cells.size(); ++c)
        matches = cells[c] == columns[c - first];
      if (!matches) throw InputError("header", detail::shown_cell(line), header_text, file, line_number);
      header_seen = true;
      continue;
    }
    const std::size_t width = columns.size() + (with_poses ? kPoseColumns.size() : 0);
    if (cells.size() != width)
      throw InputError("row", std::to_string(cells.size()) + " values",
                       std::to_string(width) + " comma-separated numbers, as the header", file,
                       line_number);
    std::vector<double> row(width);
    for (std::size_t c = 0; c < width; ++c) {
      const bool pose = with_poses && c < kPoseColumns.size();
      const std::string name =
          pose ? std::string(kPoseColumns[c]) : columns[c - (with_poses ? kPoseColumns.size() : 0)];
      row[c] = parse_cell(cells[c], name, pose ? (c < 3 ? "m" : "rad") : "m", file, line_number);
    }
    rows.push_back(std::move(row));
    last_data_line = line_number;
  }
  if (!header_seen) throw InputError("header", "nothing", header_text, file, 1);
  if (rows.empty())
    throw InputError("rows", "no data rows", "at least one row of measured lengths", file,
                     last_data_line > 0 ? last_data_line : 1);
  analysis::CalibrationMeasurements out;
  const auto N = static_cast<Eigen::Index>(rows.size());
  const std::size_t first = with_poses ? kPoseColumns.size() : 0;
  out.lengths.resize(N, num_cables);
  if (with_poses) out.poses = MatrixX(N, 6);
  for (Eigen::Index j = 0; j < N; ++j) {
    const std::vector<double>& row = rows[static_cast<std::size_t>(j)];
    for (std::size_t c = 0; c < first; ++c) (*out.poses)(j, static_cast<Eigen::Index>(c)) = row[c];
    for (int i = 0; i < num_cables; ++i)
      out.lengths(j, i) = row[first + static_cast<std::size_t>(i)];
  }
  return out;
}

analysis::CalibrationMeasurements load_calibration_csv(const std::string& path, int num_cables) {
  return parse_calibration_csv(detail::read_text_file(path, "measurements file (CSV)"), num_cables,
                               path);
}

std::string calibration_summary_json(const analysis::CalibrationResult& result) {
  nlohmann::ordered_json out;
  out["rms_residual_before"] = result.rms_residual_before;
  out["rms_residual_after"] = result.rms_residual_after;
  nlohmann::ordered_json sigma = nlohmann::ordered_json::object();
  nlohmann::ordered_json estimate = nlohmann::ordered_json::object();
  nlohmann::ordered_json change = nlohmann::ordered_json::object();
  nlohmann::ordered_json undetermined = nlohmann::ordered_json::array();
  for (const analysis::CalibrationParameter& p : result.parameters) {
    sigma[p.name] = p.sigma;
    estimate[p.name] = p.estimate;
    change[p.name] = p.estimate - p.nominal;
    if (!p.determined) undetermined.push_back(p.name);
  }
  out["sigma"] = sigma;
  out["estimate"] = estimate;
  out["change"] = change;
  out["undetermined"] = undetermined;
  out["length_noise"] = result.length_noise;
  out["poses_known"] = result.poses_known;
  out["observations"] = result.observations;
  out["unknowns"] = result.unknowns;
  out["iterations"] = result.iterations;
  out["converged"] = result.converged;
  out["warnings"] = result.warnings;
  return out.dump(2);
}

}  // namespace cdpr::io
