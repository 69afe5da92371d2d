#pragma once
//! Private helpers of the YAML loaders (robot and scenario files). Every failure throws
//! cdpr::InputError located in the file: "FILE:LINE: FIELD: got VALUE; expected WHAT".
//!
//! Field paths are built with child_path("platform", "mass") → "platform.mass" and
//! index_path("cables", 3) → "cables[3]" (0-based, the position in the YAML list). A missing key
//! is reported at the line of the map that should hold it. Wrap the whole read in
//! `guard_yaml(file, [&] { ... })` so that any exception of yaml-cpp becomes an InputError too.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include "cdpr/core/error.hpp"
#include "cdpr/core/types.hpp"

namespace cdpr::io::detail {

//! "a.b" (or "b" when the parent path is empty).
std::string child_path(const std::string& parent, std::string_view key);
//! "a[3]".
std::string index_path(const std::string& parent, std::size_t index);

//! 1-based line of a node, or -1 when unknown (invalid or null-mark node).
int line_of(const YAML::Node& node);

//! How a node shows in an error: the scalar text (shortened), "a list of 2 items", "a map", "null".
std::string describe(const YAML::Node& node);

//! Throws InputError(field, describe(node), expected) at the node's line.
[[noreturn]] void fail(const YAML::Node& node, const std::string& field,
                       const std::string& expected, const std::string& file);
//! The same with an explicit value text.
[[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& value,
                       const std::string& expected, const std::string& file);

//! Reads a whole text file; a missing, unreadable file or a directory throws InputError naming
//! the path ("got no such file; expected an existing, readable WHAT").
std::string read_text_file(const std::string& path, const std::string& what = "YAML file");

//! Parses one YAML document. Syntax errors become InputError("YAML syntax", message, ...) with the
//! parser's line; more than one document is an error. An empty text gives a null node.
YAML::Node parse_document(const std::string& text, const std::string& file);

//! Runs `body` and converts any yaml-cpp exception escaping it (BadConversion, InvalidNode, …)
//! into an InputError at the exception's line. InputErrors pass through unchanged.
template <class Body>
decltype(auto) guard_yaml(const std::string& file, Body&& body);

//! `node` must be a map, else InputError(path, describe(node), "a map with keys ...").
void require_map(const YAML::Node& node, const std::string& path, const std::string& file,
                 std::initializer_list<std::string_view> keys = {});

//! Every key of the map must be one of `allowed` (and appear once); otherwise
//! "PATH.KEY: got an unknown key; expected one of a, b, c". Also checks that node is a map.
void check_keys(const YAML::Node& map, std::initializer_list<std::string_view> allowed,
                const std::string& path, const std::string& file);

//! The child `key` of a map; missing (or null) → "PATH.KEY: got nothing; expected WHAT" at the
//! map's line.
YAML::Node require(const YAML::Node& map, std::string_view key, const std::string& path,
                   const std::string& file, const std::string& expected = "a value");

//! The child `key` of a map, or an undefined node (`!node.IsDefined()`) when it is absent.
//! Never inserts (works on a const copy).
YAML::Node optional(const YAML::Node& map, std::string_view key);

//! A finite number (rejects .nan/.inf, strings, lists, maps). `field` is the full path.
double read_number(const YAML::Node& node, const std::string& field, const std::string& file);
//! A finite number ≥ lower (> lower when strict); `unit` is appended to the expectation text
//! ("a finite number > 0 (kg)").
double read_number_at_least(const YAML::Node& node, const std::string& field,
                            const std::string& file, double lower, bool strict,
                            const std::string& unit = {});
//! A finite number in [lower, upper] ((lower, upper] when strict): the plausible range of a
//! magnitude, so that no finite value reaches the numerics as an overflow or a zero ("a finite
//! number in (0, 1e+09] (N)").
double read_number_within(const YAML::Node& node, const std::string& field, const std::string& file,
                          double lower, bool strict, double upper, const std::string& unit = {});
//! An integer (plain decimal digits; 2.5 or 1e3 are rejected).
long long read_integer(const YAML::Node& node, const std::string& field, const std::string& file);
//! true/false.
bool read_bool(const YAML::Node& node, const std::string& field, const std::string& file);
//! A scalar as text (numbers are accepted as their text); text that is not valid UTF-8 is
//! refused (it would reach JSON outputs and the replay page, which must be UTF-8).
std::string read_string(const YAML::Node& node, const std::string& field, const std::string& file);

//! Whether `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, ≤ U+10FFFF).
bool is_valid_utf8(std::string_view text);
//! How invalid UTF-8 shows in a message: the valid prefix, then the first bad byte as \xNN.
std::string describe_invalid_utf8(std::string_view text);
//! Refuses text that is not UTF-8: InputError(field, "...", "UTF-8 text", file, line).
void require_utf8(std::string_view text, const std::string& field, const std::string& file,
                  int line = -1);

//! A list of exactly `size` finite numbers (size < 0: any length ≥ 1).
VectorX read_vector(const YAML::Node& node, const std::string& field, const std::string& file,
                    Eigen::Index size = -1);
Vector3 read_vector3(const YAML::Node& node, const std::string& field, const std::string& file);
Vector6 read_vector6(const YAML::Node& node, const std::string& field, const std::string& file);
//! 3 numbers (the diagonal) or 3 rows of 3 numbers.
Matrix3 read_matrix3_or_diag(const YAML::Node& node, const std::string& field,
                             const std::string& file);
//! A scalar s (s·I, n×n) or a list of n numbers (the diagonal): the contract's gain convention.
VectorX read_scalar_or_diagonal(const YAML::Node& node, const std::string& field,
                                const std::string& file, Eigen::Index n);

//! Converts a caught yaml-cpp exception to an InputError at its mark.
InputError from_yaml_exception(const YAML::Exception& error, const std::string& file);

template <class Body>
decltype(auto) guard_yaml(const std::string& file, Body&& body) {
  try {
    return std::forward<Body>(body)();
  } catch (const InputError&) {
    throw;
  } catch (const YAML::Exception& error) {
    throw from_yaml_exception(error, file);
  }
}

}  // namespace cdpr::io::detail
