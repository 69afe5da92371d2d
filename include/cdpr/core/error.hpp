#pragma once
//! Typed errors. The library throws these for bad input; expected numerical outcomes (an
//! infeasible QP, an iteration limit) are statuses, never exceptions. Only the CLI prints.
#include <stdexcept>
#include <string>

namespace cdpr {

//! Base of every exception cdpr throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Bad user input: a file, a field inside it, the value found and what was expected.
//! what() is one line: "FILE:LINE: FIELD: got VALUE; expected EXPECTED" (parts omitted when
//! unknown).
class InputError : public Error {
 public:
  InputError(std::string field, std::string value, std::string expected, std::string file = {},
             int line = -1);

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }  //!< 1-based; -1 when the parser does not know it
  const std::string& field() const noexcept { return field_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& expected() const noexcept { return expected_; }

  //! The same error located in a file (used by loaders that validate through the model).
  InputError in_file(const std::string& file, int line = -1) const;
  //! The same error with its field path prefixed ("cables[3]" + "anchor").
  InputError under(const std::string& prefix) const;

 private:
  std::string field_, value_, expected_, file_;
  int line_;
};

//! A library function called with arguments of the wrong size or meaning (a programming error of
//! the caller, not of a user's file).
class ArgumentError : public Error {
 public:
  using Error::Error;
};

//! Formats a double the way error messages and JSON show it (shortest round-trip form).
std::string format_number(double value);

}  // namespace cdpr
