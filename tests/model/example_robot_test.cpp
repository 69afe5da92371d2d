// The numbers `cdpr inspect` prints for the example robot, against a straightforward computation
// written here with plain arrays from the numbers of robots/hephaestus_standin.yaml.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>

#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "support/paths.hpp"

namespace cdpr::model {
namespace {

using Vec = std::array<double, 3>;
using Mat = std::array<Vec, 3>;

constexpr double kMass = 1000.0, kGravity = 9.81;
constexpr Vec kCom{0.0, 0.5, 0.0};
constexpr Vec kInertiaDiag{400.0, 100.0, 400.0};
constexpr std::array<Vec, 8> kAnchors{{{0, -7, 13},
                                       {4, -7, 13},
                                       {0, 7, 13},
                                       {4, 7, 13},
                                       {0, -7, 0},
                                       {4, -7, 0},
                                       {0, 7, 0},
                                       {4, 7, 0}}};
constexpr std::array<Vec, 8> kAttachments{{{-0.5, -1, -0.5},
                                           {0.5, -1, -0.5},
                                           {-0.5, 1, -0.5},
                                           {0.5, 1, -0.5},
                                           {-0.5, -1, 0.5},
                                           {0.5, -1, 0.5},
                                           {-0.5, 1, 0.5},
                                           {0.5, 1, 0.5}}};

Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec apply(const Mat& R, const Vec& v) {
  Vec out{};
  for (int r = 0; r < 3; ++r) out[r] = R[r][0] * v[0] + R[r][1] * v[1] + R[r][2] * v[2];
  return out;
}
Mat rpy_matrix(double roll, double pitch, double yaw) {
  // Rz(yaw)·Ry(pitch)·Rx(roll), multiplied out by hand.
  const Mat Rx{
      {{1, 0, 0}, {0, std::cos(roll), -std::sin(roll)}, {0, std::sin(roll), std::cos(roll)}}};
  const Mat Ry{
      {{std::cos(pitch), 0, std::sin(pitch)}, {0, 1, 0}, {-std::sin(pitch), 0, std::cos(pitch)}}};
  const Mat Rz{{{std::cos(yaw), -std::sin(yaw), 0}, {std::sin(yaw), std::cos(yaw), 0}, {0, 0, 1}}};
  auto mul = [](const Mat& a, const Mat& b) {
    Mat c{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
    return c;
  };
  return mul(Rz, mul(Ry, Rx));
}

void check_pose(const RobotModel& model, const std::array<double, 6>& x) {
  SCOPED_TRACE("pose " + std::to_string(x[0]) + " " + std::to_string(x[3]));
  const Mat R = rpy_matrix(x[3], x[4], x[5]);
  PoseVector xv;
  xv << x[0], x[1], x[2], x[3], x[4], x[5];
  const PlatformPose pose = PlatformPose::from_vector(xv);
  const CableState s = cable_state(model, pose);
  DynamicsTerms terms;
  compute_mass_and_gravity(model, pose, terms);

  for (int i = 0; i < 8; ++i) {
    const Vec rb = apply(R, kAttachments[i]);
    Vec v{};
    for (int k = 0; k < 3; ++k) v[k] = kAnchors[i][k] - x[k] - rb[k];
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    EXPECT_NEAR(s.lengths[i], l, 1e-12) << "cable " << i;
    const Vec u{v[0] / l, v[1] / l, v[2] / l};
    const Vec moment = cross(rb, u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s.wrench_matrix(k, i), u[k], 1e-12);
      EXPECT_NEAR(s.wrench_matrix(3 + k, i), moment[k], 1e-12);
    }
  }

  // M = [m·I, −m·ĉ; m·ĉ, I_w + m(|c|²·I − c·cᵀ)] element by element, c = R·c_p, I_w = R·I·Rᵀ.
  const Vec c = apply(R, kCom);
  double I_w[3][3] = {};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) I_w[i][j] += R[i][k] * kInertiaDiag[k] * R[j][k];
  const double c_hat[3][3] = {{0, -c[2], c[1]}, {c[2], 0, -c[0]}, {-c[1], c[0], 0}};
  const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(terms.mass_matrix(i, j), i == j ? kMass : 0.0, 1e-12);
      EXPECT_NEAR(terms.mass_matrix(i, 3 + j), -kMass * c_hat[i][j], 1e-12);
      EXPECT_NEAR(terms.mass_matrix(3 + i, j), kMass * c_hat[i][j], 1e-12);
      const double H = I_w[i][j] + kMass * ((i == j ? cc : 0.0) - c[i] * c[j]);
      EXPECT_NEAR(terms.mass_matrix(3 + i, 3 + j), H, 1e-12 * 400.0);
    }
  const double mg = kMass * kGravity;
  const double g_expected[6] = {0, 0, -mg, -mg * c[1], mg * c[0], 0};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(terms.gravity_wrench[k], g_expected[k], 1e-12 * mg);
}

TEST(ExampleRobot, InspectNumbersMatchAStraightforwardComputation) {
  const RobotModel model = io::load_robot(test::example_robot());
  ASSERT_EQ(model.num_cables(), 8);
  EXPECT_EQ(model.name(), "hephaestus-standin");
  EXPECT_EQ(model.mass(), kMass);
  EXPECT_EQ(model.gravity(), kGravity);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(model.tension_min()[i], 100.0);
    EXPECT_EQ(model.tension_max()[i], 14000.0);
  }
  check_pose(model, {2, -1, 4, 0, 0, 0});
  check_pose(model, {2.5, 0.3, 5.0, 0.1, -0.2, 0.3});
  // A hand-checkable entry: at [2,-1,4,0,0,0] cable 0 runs from B = (1.5, −2, 3.5) to A = (0, −7,
  // 13).
  PoseVector x;
  x << 2, -1, 4, 0, 0, 0;
  const CableState s = cable_state(model, PlatformPose::from_vector(x));
  EXPECT_NEAR(s.lengths[0], std::sqrt(1.5 * 1.5 + 5.0 * 5.0 + 9.5 * 9.5), 1e-12);
}

}  // namespace
}  // namespace cdpr::model
