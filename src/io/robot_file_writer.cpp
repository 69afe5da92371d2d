#include "cdpr/io/robot_file_writer.hpp"

#include "cdpr/core/error.hpp"

namespace cdpr::io {
namespace {

std::string vector_text(const Vector3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) +
         "]";
}

// A double-quoted YAML scalar: backslash and quote escaped, control characters dropped.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) out += c;
  }
  return out + "\"";
}

std::string limits_text(double min_N, double max_N) {
  return "{min: " + format_number(min_N) + ", max: " + format_number(max_N) + "}";
}

}  // namespace

std::string robot_file_yaml(const model::RobotDescription& robot, const std::string& comment) {
  std::string out;
  std::string line;
  for (std::size_t i = 0; i <= comment.size(); ++i) {
    if (i == comment.size() || comment[i] == '\n') {
      out += line.empty() ? "#\n" : "# " + line + "\n";
      line.clear();
    } else {
      const auto c = static_cast<unsigned char>(comment[i]);
      line += (c < 0x20 || c == 0x7f) ? '?' : comment[i];
    }
  }
  out += "name: " + quoted(robot.name) + "\n";
  out += "gravity: " + format_number(robot.gravity) + "\n";
  out += "platform:\n";
  out += "  mass: " + format_number(robot.mass) + "\n";
  out += "  com: " + vector_text(robot.com_platform) + "\n";
  out += "  inertia:\n";
  for (int r = 0; r < 3; ++r)
    out += "    - " + vector_text(robot.inertia_com_platform.row(r).transpose()) + "\n";

  bool shared = !robot.cables.empty();
  for (const model::CableDescription& c : robot.cables)
    shared = shared && c.tension_min == robot.cables.front().tension_min &&
             c.tension_max == robot.cables.front().tension_max;
  if (shared)
    out += "tension: " +
           limits_text(robot.cables.front().tension_min, robot.cables.front().tension_max) + "\n";
  out += "cables:\n";
  for (const model::CableDescription& c : robot.cables) {
    out += "  - {anchor: " + vector_text(c.anchor_world) +
           ", attachment: " + vector_text(c.attachment_platform);
    if (!shared) out += ", tension: " + limits_text(c.tension_min, c.tension_max);
    if (c.length_offset != 0.0) out += ", length_offset: " + format_number(c.length_offset);
    if (c.has_pulley())
      out += ", pulley: {radius: " + format_number(c.pulley.radius) +
             ", axis: " + vector_text(c.pulley.axis_world) + "}";
    out += "}\n";
  }
  return out;
}

}  // namespace cdpr::io
