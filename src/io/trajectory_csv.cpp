#include "cdpr/io/trajectory_csv.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "csv_cells.hpp"
#include "yaml_util.hpp"

namespace cdpr::io {
namespace {

constexpr std::array<std::string_view, 7> kColumns = {"t", "x", "y", "z", "roll", "pitch", "yaw"};
constexpr std::array<std::string_view, 7> kUnits = {"s", "m", "m", "m", "rad", "rad", "rad"};

// A finite decimal number, the whole cell (strtod also reads "nan" and "inf": refused).
double parse_cell(std::string_view cell, std::size_t column, const std::string& file, int line) {
  const std::string text(cell);
  const std::string field(kColumns[column]);
  const std::string expected = "a finite number (" + std::string(kUnits[column]) + ")";
  if (text.empty()) throw InputError(field, detail::shown_cell(cell), expected, file, line);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value))
    throw InputError(field, detail::shown_cell(cell), expected, file, line);
  return value;
}

}  // namespace

std::vector<trajectory::TimedPose> parse_trajectory_csv(const std::string& text,
                                                        const std::string& file) {
  std::vector<trajectory::TimedPose> rows;
  bool header_seen = false;
  int line_number = 0, last_data_line = 0;
  // Spreadsheets save "CSV UTF-8" with a byte-order mark: it is not part of the header.
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  std::size_t start =
      std::string_view(text).starts_with(kByteOrderMark) ? kByteOrderMark.size() : 0;
  const std::string header_text = "the header t,x,y,z,roll,pitch,yaw";
  while (start <= text.size()) {
    const std::size_t newline = text.find('\n', start);
    const std::string_view line = detail::trim_cell(std::string_view(text).substr(
        start, newline == std::string::npos ? std::string::npos : newline - start));
    start = newline == std::string::npos ? text.size() + 1 : newline + 1;
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> cells = detail::split_commas(line);
    if (!header_seen) {
      bool matches = cells.size() == kColumns.size();
      for (std::size_t c = 0; matches && c < cells.size(); ++c) matches = cells[c] == kColumns[c];
      if (!matches) throw InputError("header", detail::shown_cell(line), header_text, file, line_number);
      header_seen = true;
      continue;
    }
    if (cells.size() != kColumns.size())
      throw InputError("row", std::to_string(cells.size()) + " values",
                       "7 comma-separated numbers t,x,y,z,roll,pitch,yaw", file, line_number);
    trajectory::TimedPose row;
    row.time = parse_cell(cells[0], 0, file, line_number);
    for (std::size_t c = 1; c < kColumns.size(); ++c)
      row.pose[static_cast<Eigen::Index>(c - 1)] = parse_cell(cells[c], c, file, line_number);
    if (!rows.empty() && !(row.time > rows.back().time))
      throw InputError("t", format_number(row.time),
                       "a time after the previous row's t = " + format_number(rows.back().time) +
                           " s (line " + std::to_string(last_data_line) +
                           "): times must strictly increase",
                       file, line_number);
    rows.push_back(row);
    last_data_line = line_number;
  }
  if (!header_seen) throw InputError("header", "nothing", header_text, file, 1);
  if (rows.size() < 2)
    throw InputError("rows", std::to_string(rows.size()) + " data rows",
                     "at least 2 timed poses after the header", file,
                     last_data_line > 0 ? last_data_line : 1);
  return rows;
}

std::vector<trajectory::TimedPose> load_trajectory_csv(const std::string& path) {
  return parse_trajectory_csv(detail::read_text_file(path, "trajectory file (CSV)"), path);
}

}  // namespace cdpr::io
