// Text that reaches cdpr's outputs must be UTF-8 (JSON, the replay page): names in robot files and
// CASPR models are checked where they are read, against an independent UTF-8 encoder; a CSV saved
// with a byte-order mark reads as the same CSV without it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/io/campaign_file.hpp"
#include "cdpr/io/caspr_import.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/trajectory_csv.hpp"
#include "support/paths.hpp"

namespace cdpr::io {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// RFC 3629's table, written out: the encoding of one code point.
std::string encode(char32_t c) {
  std::string out;
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xc0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3f));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xe0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (c & 0x3f));
  } else {
    out += static_cast<char>(0xf0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3f));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (c & 0x3f));
  }
  return out;
}

std::string robot_named(const std::string& name) {
  static const std::string robot = slurp(test::example_robot());
  std::string text = robot;
  const std::string from = "name: hephaestus-standin";
  text.replace(text.find(from), from.size(), "name: \"" + name + "\"");
  return text;
}

TEST(TextValidation, EveryEncodedCodePointIsAcceptedAsARobotName) {
  std::mt19937 random(27);
  std::uniform_int_distribution<std::uint32_t> code(0xa0, 0x10ffff);
  for (int k = 0; k < 300; ++k) {
    char32_t c = code(random);
    if (c >= 0xd800 && c <= 0xdfff) continue;  // surrogates are not characters
    if (c == 0xfeff || c == 0x85) continue;    // YAML reads these as a BOM / line break
    if (c >= 0x2028 && c <= 0x2029) continue;  // likewise
    const std::string name = "robot " + encode(c) + " " + encode(0x20ac);
    const model::RobotDescription d = parse_robot_description(robot_named(name), "named.yaml");
    EXPECT_EQ(d.name, name) << "U+" << std::hex << static_cast<std::uint32_t>(c);
  }
}

TEST(TextValidation, MalformedUtf8NamesAreRefusedNamingTheField) {
  const char* const malformed[] = {
      "Co\xff\xfeGi\xfd",      // Latin-1 bytes (the CASPR name)
      "\xc0\xaf",              // overlong "/"
      "\xe0\x80\xaf",          // overlong, 3 bytes
      "\xed\xa0\x80",          // a UTF-16 surrogate, U+D800
      "\xf4\x90\x80\x80",      // above U+10FFFF
      "ab\xe2\x82",            // a sequence cut short
      "\x80",                  // a lone continuation byte
      "\xf8\x88\x80\x80\x80",  // a 5-byte form
  };
  for (const char* bad : malformed) {
    try {
      (void)parse_robot_description(robot_named(bad), "named.yaml");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "name");
      EXPECT_EQ(e.expected(), "UTF-8 text");
      EXPECT_NE(e.value().find("\\x"), std::string::npos) << e.value();  // shown escaped
      EXPECT_NE(e.value().find("invalid UTF-8"), std::string::npos) << e.value();
    }
  }
}

TEST(TextValidation, CasprNameThatIsNotUtf8IsTheBodiesFilesError) {
  const std::string dir = test::source_dir() + "/tests/io/data/caspr/";
  std::string bodies = slurp(dir + "CoGiRo_bodies.xml");
  const std::string from = "name=\"CoGiRo\"";
  bodies.replace(bodies.find(from), from.size(), "name=\"Co\xff\xfeGi\xfd\"");
  const std::string cables = slurp(dir + "CoGiRo_cables.xml");
  try {
    (void)parse_caspr(bodies, "bodies.xml", cables, "cables.xml", "");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bodies.xml");
    EXPECT_NE(e.field().find("link_rigid@name"), std::string::npos) << e.field();
    EXPECT_EQ(e.expected(), "UTF-8 text");
  }
  // The untouched model imports with its name.
  EXPECT_EQ(parse_caspr(slurp(dir + "CoGiRo_bodies.xml"), "bodies.xml", cables, "cables.xml", "")
                .robot.name,
            "CoGiRo");
}

TEST(TextValidation, CampaignTextThatIsNotUtf8IsRefusedNamingTheField) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("cdpr_text_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string head = "scenario: " + test::example_scenario() +
                           "\ncontrollers: [smc]\nseed: 1\nvary:\n";
  const struct {
    std::string vary, field;
  } cases[] = {
      {"  plant.perturb.mass_scale: {values: [1.0]}\n  \"x\xff\": {values: [1.0]}\n", "vary"},
      {"  controllers.mpc.model: {values: [lti, \"lt\xfe\"]}\n",
       "vary.controllers.mpc.model.values[1]"},
  };
  for (const auto& c : cases) {
    const std::string path = (dir / "campaign.yaml").string();
    std::ofstream(path, std::ios::binary) << head << c.vary;
    try {
      (void)load_campaign(path);
      ADD_FAILURE() << "accepted " << c.vary;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_EQ(e.expected(), "UTF-8 text") << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(TextValidation, ATrajectoryCsvWithAByteOrderMarkReadsAsWithout) {
  const std::string csv =
      "t,x,y,z,roll,pitch,yaw\n0,2,-1,4,0,0,0\n0.5,2,-0.9,4.1,0,0,0.01\n1,2,-0.8,4.2,0,0,0.02\n";
  const auto plain = parse_trajectory_csv(csv, "plain.csv");
  const auto marked = parse_trajectory_csv("\xEF\xBB\xBF" + csv, "marked.csv");
  ASSERT_EQ(marked.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(marked[i].time, plain[i].time);
    EXPECT_EQ(marked[i].pose, plain[i].pose);
  }
  // Only at the start: a mark inside the header is not one, and the message shows what is there.
  EXPECT_THROW(
      parse_trajectory_csv("t,x,\xEF\xBB\xBFy,z,roll,pitch,yaw\n" + csv.substr(23), "in.csv"),
      InputError);
  // A header that is not UTF-8 is shown escaped (a message must be text).
  try {
    (void)parse_trajectory_csv("t,\xff,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n", "latin1.csv");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "header");
    EXPECT_NE(e.value().find("\\xff"), std::string::npos) << e.value();
  }
}

}  // namespace
}  // namespace cdpr::io
