// RobotModel validation: every bad description throws InputError naming the field.
#include "cdpr/model/robot_model.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "cdpr/core/error.hpp"
#include "random_robot.hpp"

namespace cdpr::model {
namespace {

RobotDescription valid_description() {
  std::mt19937 rng(7);
  return test::random_robot_description(rng, 8);
}

// Applies `edit` to a valid description and expects an InputError on `field`.
void expect_rejected(const std::function<void(RobotDescription&)>& edit, const std::string& field,
                     const std::string& what_fragment = {}) {
  RobotDescription d = valid_description();
  edit(d);
  try {
    RobotModel model(d);
    ADD_FAILURE() << "accepted, expected an error on " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    if (!what_fragment.empty()) {
      EXPECT_NE(std::string(e.what()).find(what_fragment), std::string::npos) << e.what();
    }
  }
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(RobotModel, ValidDescriptionFillsMatricesInCableOrder) {
  const RobotDescription d = valid_description();
  const RobotModel model(d);
  ASSERT_EQ(model.num_cables(), 8);
  for (int i = 0; i < 8; ++i) {
    const auto& c = d.cables[static_cast<std::size_t>(i)];
    EXPECT_EQ(model.anchors_world().col(i), c.anchor_world);
    EXPECT_EQ(model.attachments_platform().col(i), c.attachment_platform);
    EXPECT_EQ(model.tension_min()[i], c.tension_min);
    EXPECT_EQ(model.tension_max()[i], c.tension_max);
  }
  EXPECT_EQ(model.mass(), d.mass);
  EXPECT_EQ(model.com_platform(), d.com_platform);
}

TEST(RobotModel, RejectsFewerThanSixCables) {
  expect_rejected([](RobotDescription& d) { d.cables.resize(5); }, "cables", "5 cables");
  expect_rejected([](RobotDescription& d) { d.cables.clear(); }, "cables");
}

TEST(RobotModel, RejectsBadScalars) {
  expect_rejected([](RobotDescription& d) { d.gravity = -1.0; }, "gravity");
  expect_rejected([](RobotDescription& d) { d.gravity = kNaN; }, "gravity");
  expect_rejected([](RobotDescription& d) { d.mass = 0.0; }, "platform.mass");
  expect_rejected([](RobotDescription& d) { d.mass = -3.0; }, "platform.mass", "-3");
  expect_rejected([](RobotDescription& d) { d.mass = kInf; }, "platform.mass");
  expect_rejected([](RobotDescription& d) { d.com_platform.y() = kNaN; }, "platform.com");
  // Finite mass whose weight overflows: the dynamics would produce inf.
  expect_rejected([](RobotDescription& d) { d.mass = 1e308; }, "platform.mass", "m*g");
}

TEST(RobotModel, RejectsBadInertia) {
  expect_rejected([](RobotDescription& d) { d.inertia_com_platform(0, 1) += 1.0; },
                  "platform.inertia", "symmetric");
  expect_rejected(
      [](RobotDescription& d) { d.inertia_com_platform = Vector3(1, -1, 1).asDiagonal(); },
      "platform.inertia", "positive definite");
  expect_rejected([](RobotDescription& d) { d.inertia_com_platform.setZero(); },
                  "platform.inertia");
  expect_rejected([](RobotDescription& d) { d.inertia_com_platform(2, 2) = kNaN; },
                  "platform.inertia");
  // Symmetric within rounding is accepted.
  RobotDescription d = valid_description();
  d.inertia_com_platform(0, 1) *= 1.0 + 1e-13;
  EXPECT_NO_THROW(RobotModel{d});
}

TEST(RobotModel, RejectsBadTensionLimits) {
  expect_rejected([](RobotDescription& d) { d.cables[3].tension_min = -1.0; },
                  "cables[3].tension.min");
  expect_rejected([](RobotDescription& d) { d.cables[3].tension_max = d.cables[3].tension_min; },
                  "cables[3].tension.max");
  expect_rejected([](RobotDescription& d) { d.cables[0].tension_max = kInf; },
                  "cables[0].tension.max");
  expect_rejected([](RobotDescription& d) { d.cables[5].tension_min = kNaN; },
                  "cables[5].tension.min");
}

TEST(RobotModel, RejectsNonFinitePoints) {
  expect_rejected([](RobotDescription& d) { d.cables[2].anchor_world.x() = kInf; },
                  "cables[2].anchor");
  expect_rejected([](RobotDescription& d) { d.cables[7].attachment_platform.z() = kNaN; },
                  "cables[7].attachment");
}

// Several cables leaving one drawing point (NIST RoboCrane: pairs of cables share a pulley) or
// ending at one attachment point (CAROCA's second cable set) are real robots, not typos.
TEST(RobotModel, AcceptsSharedDrawingAndAttachmentPoints) {
  RobotDescription d = valid_description();
  d.cables[4].anchor_world = d.cables[1].anchor_world;
  d.cables[6].attachment_platform = d.cables[0].attachment_platform;
  const RobotModel model(d);
  EXPECT_EQ(model.anchors_world().col(4), model.anchors_world().col(1));
  EXPECT_EQ(model.attachments_platform().col(6), model.attachments_platform().col(0));
}

}  // namespace
}  // namespace cdpr::model
