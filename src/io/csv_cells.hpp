#pragma once
// The cells of one line of a CSV file cdpr reads (trajectory.csv, calibration measurements):
// private to io, like yaml_util.hpp. Plain numeric files: no quoting, cells trimmed.
#include <string>
#include <string_view>
#include <vector>

#include "yaml_util.hpp"

namespace cdpr::io::detail {

inline std::string_view trim_cell(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

inline std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(
        trim_cell(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

//! A cell as a message shows it: at most 40 bytes, and invalid UTF-8 named, never copied.
inline std::string shown_cell(std::string_view cell) {
  if (cell.empty()) return "an empty cell";
  if (!is_valid_utf8(cell)) return describe_invalid_utf8(cell);
  return std::string(cell.size() > 40 ? cell.substr(0, 40) : cell) +
         (cell.size() > 40 ? "..." : "");
}

}  // namespace cdpr::io::detail
