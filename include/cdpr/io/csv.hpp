#pragma once
//! One CSV field as RFC 4180 writes it, for every CSV file cdpr writes (timeseries, metrics.csv,
//! runs.csv, timing.csv, ladder.csv, ...): a field holding a comma, a double quote, a CR or a LF is
//! enclosed in double quotes, each quote inside doubled; any other field is written as it is (so
//! numbers and plain names stay bare).
#include <string>
#include <string_view>

namespace cdpr::io {

//! `text` as one CSV field (quoted only when it must be).
std::string csv_field(std::string_view text);

//! Appends csv_field(text) to `out`.
void append_csv_field(std::string& out, std::string_view text);

//! The same for files read line by line (runs.csv, timing.csv: a resumed campaign reads them a
//! line per row): CR and LF become spaces first, so that a row stays on one line.
std::string csv_field_one_line(std::string_view text);

}  // namespace cdpr::io
