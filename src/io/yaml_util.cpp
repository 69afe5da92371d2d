#include "yaml_util.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace cdpr::io::detail {
namespace {

constexpr std::size_t kMaxValueText = 40;                     // longer scalars are cut in messages
constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;  // robot and scenario files are tiny

std::string join_keys(std::initializer_list<std::string_view> keys) {
  std::string s;
  for (std::string_view k : keys) {
    if (!s.empty()) s += ", ";
    s += k;
  }
  return s;
}

// Control characters from a file must not garble a one-line message.
std::string printable(const std::string& text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto byte = static_cast<unsigned char>(ch);
    if (byte < 0x20 || byte == 0x7f) {
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += ch;
    }
  }
  return out;
}

// The first `size` bytes at most, never half of a UTF-8 sequence.
std::string cut_text(const std::string& text, std::size_t size) {
  if (text.size() <= size) return text;
  while (size > 0 && (static_cast<unsigned char>(text[size]) & 0xc0) == 0x80) --size;
  return text.substr(0, size);
}

// A number must be written as one: a plain (unquoted) scalar.
bool is_plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

}  // namespace

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string index_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

int line_of(const YAML::Node& node) {
  if (!node.IsDefined()) return -1;  // also false for invalid (zombie) nodes, without throwing
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? -1 : mark.line + 1;
}

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined()) return "nothing";
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar: {
      std::string text = node.Scalar();
      if (!is_valid_utf8(text)) return describe_invalid_utf8(text);
      if (text.size() > kMaxValueText) text = cut_text(text, kMaxValueText) + "...";
      text = printable(text);
      return node.Tag() == "!" ? "\"" + text + "\"" : text;
    }
    default:
      return "nothing";
  }
}

void fail(const YAML::Node& node, const std::string& field, const std::string& expected,
          const std::string& file) {
  throw InputError(field, describe(node), expected, file, line_of(node));
}

void fail(const YAML::Node& node, const std::string& field, const std::string& value,
          const std::string& expected, const std::string& file) {
  throw InputError(field, value, expected, file, line_of(node));
}

std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  const std::filesystem::path fs_path(path);
  if (!std::filesystem::exists(fs_path, ec))
    throw InputError("", "no such file", "an existing, readable " + what, path);
  if (std::filesystem::is_directory(fs_path, ec))
    throw InputError("", "a directory", "an existing, readable " + what, path);
  std::ifstream in(fs_path, std::ios::binary);
  if (!in) {
    throw InputError("", std::string("a file that cannot be opened (") + std::strerror(errno) + ")",
                     "an existing, readable " + what, path);
  }
  // Read in chunks up to a cap: a file named by a user may be endless (/proc, a huge log).
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxFileBytes)
      throw InputError("", "a file of more than " + std::to_string(kMaxFileBytes >> 20) + " MiB",
                       "a " + what + " of at most " + std::to_string(kMaxFileBytes >> 20) + " MiB",
                       path);
  }
  if (in.bad()) throw InputError("", "a read error", "an existing, readable " + what, path);
  return text;
}

InputError from_yaml_exception(const YAML::Exception& error, const std::string& file) {
  const int line = error.mark.is_null() ? -1 : error.mark.line + 1;
  if (dynamic_cast<const YAML::DeepRecursion*>(&error) != nullptr)
    return InputError("YAML syntax", "nesting too deep", "valid YAML of reasonable depth", file,
                      line);
  if (dynamic_cast<const YAML::ParserException*>(&error) != nullptr)
    return InputError("YAML syntax", printable(error.msg), "valid YAML", file, line);
  return InputError("", "unreadable YAML (" + error.msg + ")", "the documented file format", file,
                    line);
}

namespace {

// Sees the events of one document without building it: whether it holds anything but a null,
// and where its content starts.
class DocumentProbe final : public YAML::EventHandler {
 public:
  bool has_content = false;
  YAML::Mark mark = YAML::Mark::null_mark();

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    note(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    note(m);
  }
  void OnMapEnd() override {}

 private:
  void note(const YAML::Mark& m) {
    if (!has_content) mark = m;
    has_content = true;
  }
};

// Whether text that yaml-cpp read as a null document really says nothing: only blanks, comments,
// directives, document markers and the spellings of null.
bool only_null_text(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    std::string word = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    if (word[0] == '%') continue;
    if (word.rfind("---", 0) == 0 || word.rfind("...", 0) == 0) {
      word = word.substr(3);
      const auto rest = word.find_first_not_of(" \t");
      if (rest == std::string::npos) continue;
      word = word.substr(rest);
    }
    if (word != "~" && word != "null" && word != "Null" && word != "NULL") return false;
  }
  return true;
}

}  // namespace

YAML::Node parse_document(const std::string& text, const std::string& file) {
  // Not YAML::LoadAll: yaml-cpp 0.7 loops forever there on a stray flow indicator such as ","
  // (yaml-cpp issue #1040, fixed upstream by stopping at the first empty document). One document
  // is loaded; a second one is only probed, and an empty one after the first is ignored.
  YAML::Node document;
  DocumentProbe second;
  try {
    document = YAML::Load(text);
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentProbe first;
    if (parser.HandleNextDocument(first)) (void)parser.HandleNextDocument(second);
  } catch (const YAML::Exception& error) {
    throw from_yaml_exception(error, file);
  }
  if (second.has_content)
    throw InputError("YAML syntax", "a second document", "one YAML document", file,
                     second.mark.is_null() ? -1 : second.mark.line + 1);
  if (document.IsNull() && !only_null_text(text))
    throw InputError("YAML syntax", "text that parses to no document (a stray ',' or bracket?)",
                     "valid YAML", file, 1);
  return document;
}

void require_map(const YAML::Node& node, const std::string& path, const std::string& file,
                 std::initializer_list<std::string_view> keys) {
  if (node.IsMap()) return;
  const std::string expected =
      keys.size() == 0 ? std::string("a map") : "a map with keys " + join_keys(keys);
  fail(node, path.empty() ? std::string("document") : path, expected, file);
}

void check_keys(const YAML::Node& map, std::initializer_list<std::string_view> allowed,
                const std::string& path, const std::string& file) {
  require_map(map, path, file, allowed);
  std::set<std::string> seen;
  for (const auto& entry : map) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar())
      fail(key, child_path(path, "<key>"), describe(key) + " as a key",
           "one of " + join_keys(allowed), file);
    const std::string name =
        is_valid_utf8(key.Scalar()) ? printable(key.Scalar()) : describe_invalid_utf8(key.Scalar());
    bool known = false;
    for (std::string_view a : allowed) known = known || a == name;
    if (!known)
      fail(key, child_path(path, name), "an unknown key", "one of " + join_keys(allowed), file);
    if (!seen.insert(name).second)
      fail(key, child_path(path, name), "a repeated key", "each key at most once", file);
  }
}

YAML::Node optional(const YAML::Node& map, std::string_view key) {
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node const_map = map;  // the const operator[] never inserts
  const YAML::Node child = const_map[std::string(key)];
  if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
  return child;
}

YAML::Node require(const YAML::Node& map, std::string_view key, const std::string& path,
                   const std::string& file, const std::string& expected) {
  require_map(map, path, file);
  YAML::Node child = optional(map, key);
  if (!child.IsDefined()) fail(map, child_path(path, key), "nothing", expected, file);
  if (child.IsNull()) fail(child, child_path(path, key), "null", expected, file);
  return child;
}

double read_number(const YAML::Node& node, const std::string& field, const std::string& file) {
  double value = 0.0;
  if (!is_plain_scalar(node) || !YAML::convert<double>::decode(node, value))
    fail(node, field, "a finite number", file);
  if (!std::isfinite(value)) fail(node, field, "a finite number", file);
  return value;
}

double read_number_at_least(const YAML::Node& node, const std::string& field,
                            const std::string& file, double lower, bool strict,
                            const std::string& unit) {
  const std::string expected = std::string("a finite number ") + (strict ? "> " : ">= ") +
                               format_number(lower) + (unit.empty() ? "" : " (" + unit + ")");
  double value = 0.0;
  if (!is_plain_scalar(node) || !YAML::convert<double>::decode(node, value) ||
      !std::isfinite(value))
    fail(node, field, expected, file);
  if (strict ? !(value > lower) : !(value >= lower)) fail(node, field, expected, file);
  return value;
}

double read_number_within(const YAML::Node& node, const std::string& field, const std::string& file,
                          double lower, bool strict, double upper, const std::string& unit) {
  const std::string expected = std::string("a finite number in ") + (strict ? "(" : "[") +
                               format_number(lower) + ", " + format_number(upper) + "]" +
                               (unit.empty() ? "" : " (" + unit + ")");
  double value = 0.0;
  if (!is_plain_scalar(node) || !YAML::convert<double>::decode(node, value) ||
      !std::isfinite(value))
    fail(node, field, expected, file);
  if ((strict ? !(value > lower) : !(value >= lower)) || !(value <= upper))
    fail(node, field, expected, file);
  return value;
}

long long read_integer(const YAML::Node& node, const std::string& field, const std::string& file) {
  long long value = 0;
  if (!is_plain_scalar(node)) fail(node, field, "an integer", file);
  const std::string& text = node.Scalar();
  // Only optional sign and decimal digits: yaml-cpp would also take hex and octal forms.
  std::size_t start = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  bool digits = text.size() > start;
  for (std::size_t i = start; i < text.size(); ++i)
    digits = digits && text[i] >= '0' && text[i] <= '9';
  if (!digits || !YAML::convert<long long>::decode(node, value))
    fail(node, field, "an integer", file);
  return value;
}

bool read_bool(const YAML::Node& node, const std::string& field, const std::string& file) {
  bool value = false;
  if (!is_plain_scalar(node) || !YAML::convert<bool>::decode(node, value))
    fail(node, field, "true or false", file);
  return value;
}

std::string read_string(const YAML::Node& node, const std::string& field, const std::string& file) {
  if (!node.IsScalar()) fail(node, field, "a string", file);
  require_utf8(node.Scalar(), field, file, line_of(node));
  return node.Scalar();
}

namespace {

// The length of the well-formed UTF-8 prefix of `text` (text.size() when all of it is).
std::size_t valid_utf8_prefix(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto b0 = static_cast<unsigned char>(text[i]);
    if (b0 < 0x80) {
      ++i;
      continue;
    }
    std::size_t length = 0;
    unsigned char low = 0x80, high = 0xbf;  // the allowed range of the second byte
    if (b0 >= 0xc2 && b0 <= 0xdf) {
      length = 2;
    } else if (b0 >= 0xe0 && b0 <= 0xef) {
      length = 3;
      if (b0 == 0xe0) low = 0xa0;   // overlong
      if (b0 == 0xed) high = 0x9f;  // UTF-16 surrogates
    } else if (b0 >= 0xf0 && b0 <= 0xf4) {
      length = 4;
      if (b0 == 0xf0) low = 0x90;   // overlong
      if (b0 == 0xf4) high = 0x8f;  // above U+10FFFF
    } else {
      return i;
    }
    if (i + length > text.size()) return i;
    for (std::size_t k = 1; k < length; ++k) {
      const auto b = static_cast<unsigned char>(text[i + k]);
      if (b < (k == 1 ? low : 0x80) || b > (k == 1 ? high : 0xbf)) return i;
    }
    i += length;
  }
  return i;
}

}  // namespace

bool is_valid_utf8(std::string_view text) { return valid_utf8_prefix(text) == text.size(); }

std::string describe_invalid_utf8(std::string_view text) {
  static constexpr char kHex[] = "0123456789abcdef";
  const std::size_t good = valid_utf8_prefix(text);
  std::string shown = printable(cut_text(std::string(text.substr(0, good)), kMaxValueText));
  if (good > kMaxValueText) shown += "...";
  if (good < text.size()) {
    const auto bad = static_cast<unsigned char>(text[good]);
    shown += "\\x";
    shown += kHex[bad >> 4];
    shown += kHex[bad & 0xf];
  }
  return "\"" + shown + "\" (invalid UTF-8 at byte " + std::to_string(good) + ")";
}

void require_utf8(std::string_view text, const std::string& field, const std::string& file,
                  int line) {
  if (is_valid_utf8(text)) return;
  throw InputError(field, describe_invalid_utf8(text), "UTF-8 text", file, line);
}

VectorX read_vector(const YAML::Node& node, const std::string& field, const std::string& file,
                    Eigen::Index size) {
  const std::string expected = size < 0 ? std::string("a list of finite numbers")
                                        : "a list of " + std::to_string(size) + " finite numbers";
  if (!node.IsSequence()) fail(node, field, expected, file);
  const auto count = static_cast<Eigen::Index>(node.size());
  if ((size >= 0 && count != size) || count == 0) fail(node, field, expected, file);
  VectorX v(count);
  for (Eigen::Index i = 0; i < count; ++i) {
    const YAML::Node item = node[static_cast<std::size_t>(i)];
    v[i] = read_number(item, index_path(field, static_cast<std::size_t>(i)), file);
  }
  return v;
}

Vector3 read_vector3(const YAML::Node& node, const std::string& field, const std::string& file) {
  return read_vector(node, field, file, 3);
}

Vector6 read_vector6(const YAML::Node& node, const std::string& field, const std::string& file) {
  return read_vector(node, field, file, 6);
}

Matrix3 read_matrix3_or_diag(const YAML::Node& node, const std::string& field,
                             const std::string& file) {
  const std::string expected = "3 numbers (the diagonal) or 3 rows of 3 numbers";
  if (!node.IsSequence() || node.size() != 3) fail(node, field, expected, file);
  bool all_rows = true, all_scalars = true;
  for (std::size_t i = 0; i < 3; ++i) {
    all_rows = all_rows && node[i].IsSequence();
    all_scalars = all_scalars && node[i].IsScalar();
  }
  if (all_scalars) return read_vector3(node, field, file).asDiagonal();
  if (!all_rows) fail(node, field, "a mix of numbers and rows", expected, file);
  Matrix3 m;
  for (std::size_t i = 0; i < 3; ++i)
    m.row(static_cast<Eigen::Index>(i)) =
        read_vector3(node[i], index_path(field, i), file).transpose();
  return m;
}

VectorX read_scalar_or_diagonal(const YAML::Node& node, const std::string& field,
                                const std::string& file, Eigen::Index n) {
  if (node.IsScalar()) return VectorX::Constant(n, read_number(node, field, file));
  if (node.IsSequence()) return read_vector(node, field, file, n);
  fail(node, field, "a number or a list of " + std::to_string(n) + " numbers", file);
}

}  // namespace cdpr::io::detail
