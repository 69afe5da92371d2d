#include "cdpr/io/plausibility.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "cdpr/trajectory/trajectory.hpp"

namespace cdpr::io {

namespace {

constexpr double kMaxFrameSize = 1000.0;    // m: beyond it, probably millimetres
constexpr double kMaxPlatformSize = 100.0;  // m
constexpr double kSteelDensity = 7850.0;    // kg/m³
constexpr const char* kAngleNames[] = {"roll", "pitch", "yaw"};

std::string short_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

// Largest side of the points' bounding box, m.
double extent(const Matrix3X& points) {
  if (points.cols() == 0) return 0.0;
  return (points.rowwise().maxCoeff() - points.rowwise().minCoeff()).maxCoeff();
}

void check_pose_angles(const PoseVector& pose, const std::string& field, const std::string& file,
                       std::vector<PlausibilityWarning>& out) {
  for (int k = 0; k < 3; ++k) {
    const double angle = pose[3 + k];
    if (!(std::abs(angle) > std::numbers::pi)) continue;
    out.push_back({file, field + "[" + std::to_string(3 + k) + "] (" + kAngleNames[k] +
                             "): " + short_text(angle) +
                             " rad is beyond ±π (did you mean degrees? " + short_text(angle) +
                             "° = " + short_text(angle * std::numbers::pi / 180.0) + " rad)"});
  }
}

}  // namespace

std::vector<PlausibilityWarning> plausibility_warnings(const model::RobotModel& robot,
                                                       const std::string& file) {
  std::vector<PlausibilityWarning> out;
  const double frame = extent(robot.anchors_world());
  if (frame > kMaxFrameSize)
    out.push_back({file, "cables[].anchor: the frame spans " + short_text(frame) +
                             " m (did you mean millimetres? robot files are in metres: " +
                             short_text(frame / 1000.0) + " m)"});
  const double platform = extent(robot.attachments_platform());
  if (platform > kMaxPlatformSize)
    out.push_back({file, "cables[].attachment: the platform spans " + short_text(platform) +
                             " m (did you mean millimetres? robot files are in metres: " +
                             short_text(platform / 1000.0) + " m)"});
  const double solid_steel = kSteelDensity * frame * frame * frame;
  if (frame > 0.0 && robot.mass() > solid_steel)
    out.push_back({file, "platform.mass: " + short_text(robot.mass()) + " kg for a frame of " +
                             short_text(frame) + " m, heavier than solid steel filling it (" +
                             short_text(solid_steel) + " kg) (did you mean grams? " +
                             short_text(robot.mass() / 1000.0) + " kg)"});
  return out;
}

std::vector<PlausibilityWarning> plausibility_warnings(const Scenario& scenario) {
  std::vector<PlausibilityWarning> out =
      plausibility_warnings(*scenario.robot, scenario.robot_path);
  const std::string& file = scenario.path;
  if (!scenario.waypoints.empty()) {
    for (std::size_t i = 0; i < scenario.waypoints.size(); ++i)
      check_pose_angles(scenario.waypoints[i], "trajectory.waypoints[" + std::to_string(i) + "]",
                        file, out);
  } else if (!scenario.trajectory_csv.empty()) {
    // A recorded path: one line for its first sample beyond ±π.
    const std::shared_ptr<const trajectory::Trajectory> reference = scenario.make_reference();
    for (const double t : reference->knot_times()) {
      std::vector<PlausibilityWarning> found;
      check_pose_angles(reference->sample(t).pose, "trajectory.csv at t = " + short_text(t) + " s",
                        scenario.trajectory_csv, found);
      if (!found.empty()) {
        out.push_back(found.front());
        break;
      }
    }
  } else {
    check_pose_angles(scenario.trajectory.start, "trajectory.start", file, out);
    check_pose_angles(scenario.trajectory.goal, "trajectory.goal", file, out);
  }
  return out;
}

}  // namespace cdpr::io
