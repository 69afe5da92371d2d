#pragma once
//! Numbers in the CSV outputs (private to the io layer): the shortest text that reads back to the
//! same double (std::to_chars without a precision), as the contract's "shortest round-trip form".
#include <charconv>
#include <string>

namespace cdpr::io::detail {

inline void append_shortest(std::string& out, double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  out.append(buffer, end);
}

}  // namespace cdpr::io::detail
