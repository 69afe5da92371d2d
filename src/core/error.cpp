#include "cdpr/core/error.hpp"

#include <charconv>
#include <cmath>

namespace cdpr {
namespace {

std::string compose(const std::string& field, const std::string& value, const std::string& expected,
                    const std::string& file, int line) {
  std::string msg;
  if (!file.empty()) {
    msg.append(file);
    if (line > 0) msg.append(":").append(std::to_string(line));
    msg.append(": ");
  }
  if (!field.empty()) msg.append(field).append(": ");
  if (!value.empty()) msg.append("got ").append(value);
  if (!expected.empty()) msg.append(value.empty() ? "expected " : "; expected ").append(expected);
  // One line, always: a value taken from a file must not break the message.
  for (char& c : msg)
    if (c == '\n' || c == '\r') c = ' ';
  return msg;
}

}  // namespace

InputError::InputError(std::string field, std::string value, std::string expected, std::string file,
                       int line)
    : Error(compose(field, value, expected, file, line)),
      field_(std::move(field)),
      value_(std::move(value)),
      expected_(std::move(expected)),
      file_(std::move(file)),
      line_(line) {}

InputError InputError::in_file(const std::string& file, int line) const {
  return InputError(field_, value_, expected_, file, line > 0 ? line : line_);
}

InputError InputError::under(const std::string& prefix) const {
  std::string field = field_.empty() ? prefix
                      : (field_.front() == '[' ? prefix + field_ : prefix + "." + field_);
  return InputError(field, value_, expected_, file_, line_);
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

}  // namespace cdpr
