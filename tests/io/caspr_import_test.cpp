// CASPR import: the real robots' numbers arrive where cdpr expects them, CASPR's inertia
// reference is honoured, the file written reads back bit for bit, and every model cdpr cannot
// represent is refused with one line naming the file, the line and the place.
#include "cdpr/io/caspr_import.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/robot_file_writer.hpp"
#include "support/paths.hpp"

namespace cdpr::io {
namespace {

std::string fixture(const std::string& name) {
  return cdpr::test::source_dir() + "/tests/io/data/caspr/" + name;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The error of importing (bodies, cables) text, or "" when it imports.
std::string import_error(const std::string& bodies, const std::string& cables,
                         const std::string& set = {}) {
  try {
    (void)parse_caspr(bodies, "b.xml", cables, "c.xml", set);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(CasprImport, CoGiRoNumbersLandInTheRobot) {
  const CasprModel m = load_caspr(fixture("CoGiRo_bodies.xml"), fixture("CoGiRo_cables.xml"));
  EXPECT_EQ(m.cable_set, "original");
  EXPECT_EQ(m.robot.name, "CoGiRo");
  EXPECT_EQ(m.robot.mass, 91.058);
  EXPECT_EQ(m.robot.com_platform, Vector3(-0.034, -0.013, 0.264));
  Matrix3 inertia;
  inertia << 36.598, -0.453, 3.012, -0.453, 35.982, -1.539, 3.012, -1.539, 25.439;
  EXPECT_EQ(m.robot.inertia_com_platform, inertia);
  ASSERT_EQ(m.robot.cables.size(), 8U);
  EXPECT_EQ(m.robot.cables[1].anchor_world, Vector3(-7.4594, -5.1504, 5.3999));
  EXPECT_EQ(m.robot.cables[6].attachment_platform, Vector3(0.5021, 0.2750, -0.0007));
  EXPECT_EQ(m.robot.cables[3].tension_min, 100.0);
  EXPECT_EQ(m.robot.cables[3].tension_max, 5000.0);
}

// ref="joint": CASPR moves the inertia to the CoM by the parallel-axis theorem; the same body
// given both ways is the same robot.
TEST(CasprImport, InertiaAboutTheJointIsMovedToTheCom) {
  const CasprModel com = load_caspr(fixture("CoGiRo_bodies.xml"), fixture("CoGiRo_cables.xml"));
  const CasprModel joint =
      load_caspr(fixture("CoGiRo_joint_inertia_bodies.xml"), fixture("CoGiRo_cables.xml"));
  EXPECT_LT(
      (joint.robot.inertia_com_platform - com.robot.inertia_com_platform).cwiseAbs().maxCoeff(),
      1e-9);
}

// attachment_reference="com": the link-1 location is from the CoM, so the joint-frame point is
// com_location + location.
TEST(CasprImport, ComReferencedAttachmentsAreShiftedByTheCom) {
  const std::string cables = read(fixture("CoGiRo_cables.xml"));
  std::string from_com = cables;
  for (std::size_t at = 0;
       (at = from_com.find("attachment_reference=\"joint\"", at)) != std::string::npos;)
    from_com.replace(at, 28, "attachment_reference=\"com\"");
  const CasprModel a = parse_caspr(read(fixture("CoGiRo_bodies.xml")), "b", cables, "c");
  const CasprModel b = parse_caspr(read(fixture("CoGiRo_bodies.xml")), "b", from_com, "c");
  for (std::size_t i = 0; i < a.robot.cables.size(); ++i) {
    EXPECT_EQ(b.robot.cables[i].anchor_world, a.robot.cables[i].anchor_world);
    EXPECT_LT((b.robot.cables[i].attachment_platform - a.robot.cables[i].attachment_platform -
               a.robot.com_platform)
                  .norm(),
              1e-15);
  }
}

TEST(CasprImport, WrittenFileReadsBackBitForBit) {
  for (const auto& [bodies, cables, set] :
       {std::tuple{"CoGiRo_bodies.xml", "CoGiRo_cables.xml", ""},
        std::tuple{"CAROCA_bodies.xml", "CAROCA_cables.xml", "gazebo_sim"},
        std::tuple{"CAROCA_bodies.xml", "CAROCA_cables.xml", "with_rotating_pulleys"},
        std::tuple{"NIST_RoboCrane_bodies.xml", "NIST_RoboCrane_cables.xml", ""},
        std::tuple{"CoGiRo_joint_inertia_bodies.xml", "CoGiRo_cables.xml", ""}}) {
    const CasprModel m = load_caspr(fixture(bodies), fixture(cables), set);
    const model::RobotDescription back =
        parse_robot_description(robot_file_yaml(m.robot, "a comment\nof two lines"), "w.yaml");
    EXPECT_EQ(back.name, m.robot.name);
    EXPECT_EQ(back.mass, m.robot.mass);
    EXPECT_EQ(back.com_platform, m.robot.com_platform);
    EXPECT_EQ(back.inertia_com_platform, m.robot.inertia_com_platform) << bodies;
    ASSERT_EQ(back.cables.size(), m.robot.cables.size());
    for (std::size_t i = 0; i < back.cables.size(); ++i) {
      EXPECT_EQ(back.cables[i].anchor_world, m.robot.cables[i].anchor_world);
      EXPECT_EQ(back.cables[i].attachment_platform, m.robot.cables[i].attachment_platform);
      EXPECT_EQ(back.cables[i].tension_min, m.robot.cables[i].tension_min);
      EXPECT_EQ(back.cables[i].tension_max, m.robot.cables[i].tension_max) << bodies << i;
      EXPECT_EQ(back.cables[i].has_pulley(), m.robot.cables[i].has_pulley());
      EXPECT_EQ(back.cables[i].pulley.radius, m.robot.cables[i].pulley.radius);
      EXPECT_EQ(back.cables[i].pulley.axis_world, m.robot.cables[i].pulley.axis_world);
    }
  }
}

// CAROCA's second cable set: every cable enters a swivel pulley (fixed_location, pulley_radius,
// cable_entry_vector) before its platform attachment.
TEST(CasprImport, RotatingPulleysImport) {
  const CasprModel m = load_caspr(fixture("CAROCA_bodies.xml"), fixture("CAROCA_cables.xml"),
                                  "with_rotating_pulleys");
  ASSERT_EQ(m.robot.cables.size(), 8U);
  for (const model::CableDescription& c : m.robot.cables) {
    EXPECT_TRUE(c.has_pulley());
    EXPECT_EQ(c.pulley.radius, 0.045);
    EXPECT_EQ(c.pulley.axis_world, Vector3(0, 0, 1));
  }
  EXPECT_EQ(m.robot.cables[0].anchor_world, Vector3(1.659, -2.850, 3.221));
  EXPECT_EQ(m.robot.cables[0].attachment_platform, Vector3(0.16, 0.14, 0.105));
  EXPECT_TRUE(model::RobotModel(m.robot).has_pulleys());
  // The original set has none.
  const CasprModel plain = load_caspr(fixture("CAROCA_bodies.xml"), fixture("CAROCA_cables.xml"));
  for (const model::CableDescription& c : plain.robot.cables) EXPECT_FALSE(c.has_pulley());
}

// NIST RoboCrane (pairs of cables share a drawing point) and CAROCA's gazebo set import.
TEST(CasprImport, SharedDrawingPointsImport) {
  const CasprModel nist =
      load_caspr(fixture("NIST_RoboCrane_bodies.xml"), fixture("NIST_RoboCrane_cables.xml"));
  ASSERT_EQ(nist.robot.cables.size(), 6U);
  EXPECT_EQ(nist.robot.cables[0].anchor_world, nist.robot.cables[1].anchor_world);
  EXPECT_EQ(nist.robot.cables[0].tension_max, 1000.0);  // per-cable limits kept
  EXPECT_EQ(nist.robot.cables[1].tension_max, 5000.0);
}

TEST(CasprImport, RefusesWhatCdprCannotRepresent) {
  const std::string bodies = read(fixture("CoGiRo_bodies.xml"));
  const std::string cables = read(fixture("CoGiRo_cables.xml"));
  const std::string caroca_bodies = read(fixture("CAROCA_bodies.xml"));
  const std::string caroca_cables = read(fixture("CAROCA_cables.xml"));
  struct Case {
    const char* name;
    std::string error;
    const char* must_contain;
  };
  const Case cases[] = {
      {"other pulleys",
       import_error(caroca_bodies,
                    replaced(replaced(caroca_cables, "<base_rotating_pulley>",
                                      "<screw_drive_rotating_pulley>"),
                             "</base_rotating_pulley>", "</screw_drive_rotating_pulley>"),
                    "with_rotating_pulleys"),
       "c.xml:141: cable_set[with_rotating_pulleys]/cable_ideal[1] (cable 1)/attachments/"
       "screw_drive_rotating_pulley: got a <screw_drive_rotating_pulley>; expected plain "
       "<attachment> points, or one <base_rotating_pulley> first"},
      {"pulley radius",
       import_error(caroca_bodies,
                    replaced(caroca_cables, "<pulley_radius>0.045", "<pulley_radius>0"),
                    "with_rotating_pulleys"),
       "base_rotating_pulley/pulley_radius: got 0; expected a radius > 0 (m)"},
      {"two links", import_error(read(fixture("two_links_bodies.xml")), cables),
       "b.xml:25: bodies_system/links: got 2 <link_rigid> links; expected exactly one rigid link"},
      {"missing set", import_error(bodies, cables, "nope"),
       "got no cable set 'nope'; expected one of: original"},
      {"units", import_error(replaced(bodies, "<mass>", "<mass unit=\"g\">"), cables),
       "b.xml:8: mass@unit: got 'g'; expected SI units"},
      {"spring cable",
       import_error(bodies, replaced(replaced(cables, "<cable_ideal name=\"cable 2\"",
                                              "<cable_linear_spring name=\"cable 2\""),
                                     "</cable_ideal>\n    <cable_ideal name=\"cable 3\"",
                                     "</cable_linear_spring>\n    <cable_ideal name=\"cable 3\"")),
       "cable_linear_spring[2] (cable 2): got a <cable_linear_spring> cable"},
      {"routing",
       import_error(bodies, replaced(cables, "        <attachment>\n          <link>1</link>",
                                     "        <attachment>\n          <link>1</link>\n"
                                     "          <location>0 0 0</location>\n        </attachment>\n"
                                     "        <attachment>\n          <link>1</link>")),
       "got 3 attachment points; expected exactly 2"},
      {"planar joint", import_error(replaced(bodies, "SPATIAL_EULER_XYZ", "PLANAR_XY"), cables),
       "joint@type: got 'PLANAR_XY'; expected a 6-DoF spatial joint"},
      {"offset parent",
       import_error(
           replaced(bodies, "<location>0.0 0.0 0.0</location>", "<location>1 0 0</location>"),
           cables),
       "parent/location: got '1 0 0'; expected 0 0 0"},
      {"nan mass", import_error(replaced(bodies, "91.058", "nan"), cables),
       "b.xml:8: bodies_system/links/link_rigid/physical/mass: got 'nan'; expected a finite number "
       "(kg)"},
      {"short location",
       import_error(bodies, replaced(cables, "-7.1775 -5.4361 5.3911", "-7.1775 -5.4361")),
       "attachment[1]/location: got '-7.1775 -5.4361'; expected 3 finite numbers (m)"},
      {"missing force", import_error(bodies, replaced(cables, "<force_max>5000</force_max>", "")),
       "properties/force_max: got nothing; expected a finite number (N)"},
      {"bad limits",
       import_error(bodies,
                    replaced(cables, "<force_max>5000</force_max>", "<force_max>50</force_max>")),
       "c.xml: cables[0].tension.max: got 50; expected a finite number > tension.min = 100 (N)"},
      {"negative mass", import_error(replaced(bodies, "91.058", "-1"), cables),
       "b.xml: platform.mass: got -1"},
      {"not xml", import_error("<bodies_system><links>", cables), "b.xml:1: XML syntax: got"},
      {"cables file", import_error(bodies, bodies), "b.xml" /* never: see below */},
  };
  for (const Case& c : cases) {
    if (std::string(c.name) == "cables file") {
      EXPECT_NE(
          c.error.find("c.xml:3: bodies_system: got <bodies_system>; expected a CASPR cables file"),
          std::string::npos)
          << c.error;
      continue;
    }
    EXPECT_NE(c.error.find(c.must_contain), std::string::npos) << c.name << ": " << c.error;
    EXPECT_EQ(c.error.find('\n'), std::string::npos) << c.name << ": one line";
  }
}

}  // namespace
}  // namespace cdpr::io
