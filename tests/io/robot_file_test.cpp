// Robot file loader: the example loads; every malformed file throws a one-line InputError naming
// the file, the line where it can, and the field; nothing crashes.
#include "cdpr/io/robot_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cdpr/core/error.hpp"
#include "cdpr/io/robot_file_writer.hpp"
#include "support/paths.hpp"

namespace cdpr::io {
namespace {

// Line numbers matter below: keep this text's layout.
const std::string kValid =
    "name: test-robot\n"                                         // 1
    "gravity: 9.81\n"                                            // 2
    "platform:\n"                                                // 3
    "  mass: 1000.0\n"                                           // 4
    "  com: [0.0, 0.5, 0.0]\n"                                   // 5
    "  inertia: [400.0, 100.0, 400.0]\n"                         // 6
    "tension: {min: 100.0, max: 14000.0}\n"                      // 7
    "cables:\n"                                                  // 8
    "  - {anchor: [0, -7, 13], attachment: [-0.5, -1, -0.5]}\n"  // 9   cables[0]
    "  - {anchor: [4, -7, 13], attachment: [0.5, -1, -0.5]}\n"   // 10  cables[1]
    "  - {anchor: [0, 7, 13], attachment: [-0.5, 1, -0.5]}\n"    // 11  cables[2]
    "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5]}\n"     // 12  cables[3]
    "  - {anchor: [0, -7, 0], attachment: [-0.5, -1, 0.5]}\n"    // 13  cables[4]
    "  - {anchor: [4, -7, 0], attachment: [0.5, -1, 0.5]}\n"     // 14  cables[5]
    "  - {anchor: [0, 7, 0], attachment: [-0.5, 1, 0.5]}\n"      // 15  cables[6]
    "  - {anchor: [4, 7, 0], attachment: [0.5, 1, 0.5]}\n";      // 16  cables[7]

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test text has no " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct BadCase {
  const char* label;
  std::string text;
  std::string field;  // must appear in what(); empty: only the file is checked
  int line;           // expected line; 0: not checked
};

std::vector<BadCase> bad_cases() {
  const std::string cable3 = "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5]}\n";
  return {
      // A missing key is reported where its map starts (here the line of com, the first key).
      {"missing mass", replaced(kValid, "  mass: 1000.0\n", ""), "platform.mass", 4},
      {"mistyped mass", replaced(kValid, "mass: 1000.0", "mass: abc"), "platform.mass", 4},
      {"quoted mass", replaced(kValid, "mass: 1000.0", "mass: \"1000\""), "platform.mass", 4},
      {"negative mass", replaced(kValid, "mass: 1000.0", "mass: -5"), "platform.mass", 4},
      {"nan mass", replaced(kValid, "mass: 1000.0", "mass: .nan"), "platform.mass", 4},
      {"inf com", replaced(kValid, "com: [0.0, 0.5, 0.0]", "com: [0.0, .inf, 0.0]"),
       "platform.com[1]", 5},
      {"com of 2", replaced(kValid, "com: [0.0, 0.5, 0.0]", "com: [0.0, 0.5]"), "platform.com", 5},
      {"com a map", replaced(kValid, "com: [0.0, 0.5, 0.0]", "com: {x: 1}"), "platform.com", 5},
      {"inertia not PD",
       replaced(kValid, "inertia: [400.0, 100.0, 400.0]", "inertia: [400, -100, 400]"),
       "platform.inertia", 6},
      {"inertia asymmetric",
       replaced(kValid, "inertia: [400.0, 100.0, 400.0]",
                "inertia: [[400, 1, 0], [0, 100, 0], [0, 0, 400]]"),
       "platform.inertia", 6},
      {"inertia bad row",
       replaced(kValid, "inertia: [400.0, 100.0, 400.0]",
                "inertia: [[400, 0, 0], [0, 100], [0, 0, 400]]"),
       "platform.inertia[1]", 6},
      {"inertia mixed",
       replaced(kValid, "inertia: [400.0, 100.0, 400.0]", "inertia: [400, [1], 3]"),
       "platform.inertia", 6},
      {"unknown platform key", replaced(kValid, "  mass: 1000.0\n", "  mass: 1000.0\n  masss: 1\n"),
       "platform.masss", 5},
      {"unknown top key", kValid + "colour: red\n", "colour", 17},
      {"repeated key", replaced(kValid, "gravity: 9.81\n", "gravity: 9.81\ngravity: 1.0\n"),
       "gravity", 3},
      {"negative gravity", replaced(kValid, "gravity: 9.81", "gravity: -9.81"), "gravity", 2},
      {"gravity a list", replaced(kValid, "gravity: 9.81", "gravity: [9.81]"), "gravity", 2},
      {"min >= max", replaced(kValid, "{min: 100.0, max: 14000.0}", "{min: 500, max: 500}"),
       "tension.max", 7},
      {"negative min", replaced(kValid, "{min: 100.0, max: 14000.0}", "{min: -1, max: 500}"),
       "tension.min", 7},
      {"tension missing max", replaced(kValid, "{min: 100.0, max: 14000.0}", "{min: 1}"),
       "tension.max", 7},
      {"tension unknown key",
       replaced(kValid, "{min: 100.0, max: 14000.0}", "{min: 1, maximum: 5}"), "tension.maximum",
       7},
      {"five cables", kValid.substr(0, kValid.find("  - {anchor: [4, -7, 0]")), "cables", 9},
      {"cables a map", kValid.substr(0, kValid.find("cables:")) + "cables: {a: 1}\n", "cables", 8},
      {"cables a scalar", kValid.substr(0, kValid.find("cables:")) + "cables: 8\n", "cables", 8},
      {"missing attachment", replaced(kValid, cable3, "  - {anchor: [4, 7, 13]}\n"),
       "cables[3].attachment", 12},
      {"cable a list", replaced(kValid, cable3, "  - [4, 7, 13]\n"), "cables[3]", 12},
      {"unknown cable key",
       replaced(kValid, cable3,
                "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5], length: 3}\n"),
       "cables[3].length", 12},
      {"override min >= max",
       replaced(kValid, cable3,
                "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5], tension: {max: 50}}\n"),
       "cables[3].tension.max", 12},
      {"override mistyped",
       replaced(kValid, cable3,
                "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5], tension: {min: x}}\n"),
       "cables[3].tension.min", 12},
      {"override a number",
       replaced(kValid, cable3,
                "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5], tension: 5}\n"),
       "cables[3].tension", 12},
      {"override empty",
       replaced(kValid, cable3,
                "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5], tension: {}}\n"),
       "cables[3].tension", 12},
      {"anchor strings", replaced(kValid, "anchor: [0, 7, 0]", "anchor: [a, b, c]"),
       "cables[6].anchor[0]", 15},
      {"name a list", replaced(kValid, "name: test-robot", "name: [a]"), "name", 1},
      {"syntax error", replaced(kValid, "  com: [0.0, 0.5, 0.0]\n", "  com: [0.0, 0.5, 0.0\n"),
       "YAML syntax", 0},
      {"bad indentation", replaced(kValid, "  inertia:", " inertia:"), "YAML syntax", 0},
      {"tab", replaced(kValid, "  mass:", "\tmass:"), "YAML syntax", 0},
      {"empty file", "", "", 0},
      {"only a comment", "# nothing here\n", "", 0},
      {"a list at the top", "- 1\n- 2\n", "document", 1},
      {"a scalar at the top", "hello\n", "document", 1},
      {"two documents", kValid + "---\n" + kValid, "YAML syntax", 0},
      {"binary junk", std::string("\x01\x02\xff\xfe{[:", 7), "", 0},
      {"deep nesting", std::string(5000, '[') + std::string(5000, ']'), "", 0},
      {"alias loop-ish", "a: &x [*x]\n", "", 0},
  };
}

void expect_one_line_error(const InputError& e, const std::string& file, const BadCase& c) {
  const std::string what = e.what();
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  EXPECT_EQ(what.rfind(file, 0), 0u) << "does not start with the file: " << what;
  EXPECT_EQ(e.file(), file);
  if (!c.field.empty()) {
    EXPECT_NE(what.find(c.field + ":"), std::string::npos) << what;
  }
  if (c.line > 0) {
    EXPECT_EQ(e.line(), c.line) << what;
    EXPECT_NE(what.find(file + ":" + std::to_string(c.line) + ":"), std::string::npos) << what;
  }
}

TEST(RobotFile, ValidTextParses) {
  const model::RobotDescription d = parse_robot_description(kValid, "valid.yaml");
  EXPECT_EQ(d.name, "test-robot");
  EXPECT_EQ(d.mass, 1000.0);
  EXPECT_EQ(d.com_platform, Vector3(0.0, 0.5, 0.0));
  EXPECT_EQ(d.inertia_com_platform, Matrix3(Vector3(400, 100, 400).asDiagonal()));
  ASSERT_EQ(d.cables.size(), 8u);
  EXPECT_EQ(d.cables[3].anchor_world, Vector3(4, 7, 13));
  EXPECT_EQ(d.cables[3].attachment_platform, Vector3(0.5, 1, -0.5));
  EXPECT_EQ(d.cables[3].tension_min, 100.0);
  EXPECT_EQ(d.cables[3].tension_max, 14000.0);
}

TEST(RobotFile, OptionalFieldsDefaultsAndOverrides) {
  std::string text = replaced(kValid, "name: test-robot\ngravity: 9.81\n", "");
  text = replaced(
      text, "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5]}\n",
      "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5], tension: {min: 5, max: 50}}\n");
  text = replaced(text, "inertia: [400.0, 100.0, 400.0]",
                  "inertia: [[400, 1, 0], [1, 100, 0], [0, 0, 400]]");
  const model::RobotDescription d = parse_robot_description(text, "t.yaml");
  EXPECT_EQ(d.name, "");
  EXPECT_EQ(d.gravity, 9.81);
  EXPECT_EQ(d.cables[3].tension_min, 5.0);
  EXPECT_EQ(d.cables[3].tension_max, 50.0);
  EXPECT_EQ(d.cables[2].tension_min, 100.0);
  EXPECT_EQ(d.inertia_com_platform(0, 1), 1.0);
  EXPECT_EQ(d.inertia_com_platform(1, 0), 1.0);
  // Without a shared block every cable must carry its own limits.
  std::string per_cable = replaced(kValid, "tension: {min: 100.0, max: 14000.0}\n", "");
  EXPECT_THROW(parse_robot_description(per_cable, "t.yaml"), InputError);
}

TEST(RobotFile, ExampleRobotLoads) {
  const model::RobotModel model = load_robot(test::example_robot());
  EXPECT_EQ(model.num_cables(), 8);
  EXPECT_EQ(model.name(), "hephaestus-standin");
  EXPECT_EQ(model.com_platform(), Vector3(0.0, 0.5, 0.0));
}

TEST(RobotFile, MalformedTextsThrowOneLineErrorsNamingFileAndField) {
  const std::vector<BadCase> cases = bad_cases();
  ASSERT_GE(cases.size(), 20u);
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.label);
    try {
      parse_robot_description(c.text, "bad.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      expect_one_line_error(e, "bad.yaml", c);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
}

TEST(RobotFile, MalformedFilesThrowThroughLoadRobotToo) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("cdpr_robot_file_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  int k = 0;
  for (const BadCase& c : bad_cases()) {
    SCOPED_TRACE(c.label);
    const std::string path = (dir / ("case" + std::to_string(k++) + ".yaml")).string();
    std::ofstream(path, std::ios::binary) << c.text;
    try {
      load_robot(path);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      expect_one_line_error(e, path, c);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(RobotFile, MissingFileAndDirectorySaySo) {
  try {
    load_robot("/nonexistent/robot.yaml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  try {
    load_robot(std::filesystem::temp_directory_path().string());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
  }
}

TEST(RobotFile, MessageShowsTheValueAndTheExpectation) {
  try {
    parse_robot_description(replaced(kValid, "mass: 1000.0", "mass: abc"), "r.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "r.yaml:4: platform.mass: got abc; expected a finite number > 0 (kg)");
  }
  try {
    parse_robot_description(replaced(kValid, "  mass: 1000.0\n", "  mass: 1000.0\n  masss: 1\n"),
                            "r.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "r.yaml:5: platform.masss: got an unknown key; expected one of mass, com, inertia");
  }
}

// NIST RoboCrane's cables leave their drawing points in pairs: a file with shared drawing and
// attachment points loads (it was refused as "expected distinct drawing points").
TEST(RobotFile, SharedDrawingAndAttachmentPointsLoad) {
  const std::string text = replaced(replaced(kValid, "anchor: [0, -7, 0]", "anchor: [4, -7, 13]"),
                                    "attachment: [0.5, 1, 0.5]", "attachment: [0.5, -1, -0.5]");
  const model::RobotDescription d = parse_robot_description(text, "shared.yaml");
  EXPECT_EQ(d.cables[4].anchor_world, d.cables[1].anchor_world);
  EXPECT_EQ(d.cables[7].attachment_platform, d.cables[1].attachment_platform);
}

}  // namespace
}  // namespace cdpr::io

namespace cdpr::io {
namespace {

TEST(RobotFile, PulleysParseRoundTripAndRefuseBadValues) {
  const std::string text =
      replaced(kValid, "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5]}\n",
               "  - {anchor: [4, 7, 13], attachment: [0.5, 1, -0.5],\n"
               "     pulley: {radius: 0.1, axis: [0, 0, 1]}}\n");
  const model::RobotDescription d = parse_robot_description(text, "p.yaml");
  EXPECT_TRUE(d.cables[3].has_pulley());
  EXPECT_FALSE(d.cables[2].has_pulley());
  EXPECT_EQ(d.cables[3].pulley.radius, 0.1);
  EXPECT_EQ(d.cables[3].pulley.axis_world, Vector3(0, 0, 1));
  const model::RobotDescription back =
      parse_robot_description(robot_file_yaml(d, "round trip"), "back.yaml");
  for (std::size_t i = 0; i < d.cables.size(); ++i) {
    EXPECT_EQ(back.cables[i].has_pulley(), d.cables[i].has_pulley()) << i;
    EXPECT_EQ(back.cables[i].pulley.radius, d.cables[i].pulley.radius);
    EXPECT_EQ(back.cables[i].pulley.axis_world, d.cables[i].pulley.axis_world);
  }
  for (const auto& [pulley, field] :
       {std::pair{"{radius: 0, axis: [0, 0, 1]}", "cables[3].pulley.radius"},
        std::pair{"{radius: -0.1, axis: [0, 0, 1]}", "cables[3].pulley.radius"},
        std::pair{"{radius: 0.1, axis: [0, 0, 0]}", "cables[3].pulley.axis"},
        std::pair{"{radius: 0.1}", "cables[3].pulley.axis"},
        std::pair{"{radius: 0.1, axis: [0, 0, 1], width: 2}", "cables[3].pulley.width"}}) {
    const std::string bad = replaced(text, "{radius: 0.1, axis: [0, 0, 1]}", pulley);
    try {
      parse_robot_description(bad, "bad.yaml");
      ADD_FAILURE() << "accepted " << pulley;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace cdpr::io
