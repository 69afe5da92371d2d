#include "cdpr/io/csv.hpp"

namespace cdpr::io {

void append_csv_field(std::string& out, std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) {
    out.append(text);
    return;
  }
  out += '"';
  for (const char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
}

std::string csv_field(std::string_view text) {
  std::string out;
  append_csv_field(out, text);
  return out;
}

std::string csv_field_one_line(std::string_view text) {
  std::string line(text);
  for (char& ch : line)
    if (ch == '\r' || ch == '\n') ch = ' ';
  return csv_field(line);
}

}  // namespace cdpr::io
