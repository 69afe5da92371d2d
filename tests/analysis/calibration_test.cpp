// Calibration against a known truth: a robot whose anchors (and length offsets) were perturbed,
// measured at seeded poses with seeded 10 µm length noise; the nominal robot is what calibrate()
// starts from. The estimates must come back to the truth, and their sigmas must cover the error.
#include "cdpr/analysis/calibration.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <random>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/kinematics.hpp"
#include "support/paths.hpp"

namespace cdpr::analysis {
namespace {

struct Truth {
  model::RobotModel nominal;
  model::RobotModel robot;
};

Truth perturbed_standin(double anchor_sigma, double offset_sigma, unsigned seed) {
  const model::RobotModel nominal = io::load_robot(test::example_robot());
  model::RobotDescription d = nominal.description();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> anchor(0.0, anchor_sigma), offset(0.0, offset_sigma);
  for (model::CableDescription& c : d.cables) {
    for (int k = 0; k < 3; ++k) c.anchor_world[k] += anchor(rng);
    if (offset_sigma > 0.0) c.length_offset = offset(rng);
  }
  return {nominal, model::RobotModel(d)};
}

// Poses spread through the stand-in's workspace (x in [0.5, 3.5], y in [-4, 4], z in [2, 11],
// orientations within ±0.3 rad), seeded.
MatrixX spread_poses(int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  MatrixX poses(count, 6);
  for (int j = 0; j < count; ++j) {
    poses(j, 0) = 0.5 + 3.0 * u(rng);
    poses(j, 1) = -4.0 + 8.0 * u(rng);
    poses(j, 2) = 2.0 + 9.0 * u(rng);
    for (int k = 3; k < 6; ++k) poses(j, k) = -0.3 + 0.6 * u(rng);
  }
  return poses;
}

MatrixX measure(const model::RobotModel& robot, const MatrixX& poses, double noise, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  MatrixX L(poses.rows(), robot.num_cables());
  for (Eigen::Index j = 0; j < poses.rows(); ++j) {
    const VectorX l =
        model::cable_state(robot, model::PlatformPose::from_vector(poses.row(j).transpose()))
            .lengths +
        robot.length_offsets();
    for (Eigen::Index i = 0; i < l.size(); ++i) L(j, i) = l[i] + n(rng);
  }
  return L;
}

double anchor_rms_error(const model::RobotDescription& estimate, const model::RobotModel& truth) {
  double sum = 0.0;
  for (int i = 0; i < truth.num_cables(); ++i)
    sum +=
        (estimate.cables[static_cast<std::size_t>(i)].anchor_world - truth.anchors_world().col(i))
            .squaredNorm();
  return std::sqrt(sum / (3.0 * truth.num_cables()));
}

double true_value(const std::string& name, const model::RobotModel& truth) {
  // "cables[I].anchor.X" or "cables[I].length_offset"
  const std::size_t open = name.find('['), close = name.find(']');
  const int i = std::stoi(name.substr(open + 1, close - open - 1));
  const std::string leaf = name.substr(close + 2);
  if (leaf == "length_offset") return truth.length_offsets()[i];
  const int k = leaf.back() - 'x';
  return truth.anchors_world()(k, i);
}

TEST(Calibration, KnownPosesRecoverAnchorsPerturbedBy5mmToBelowATenthOfAMillimetre) {
  const Truth t = perturbed_standin(5e-3, 0.0, 1);
  const MatrixX poses = spread_poses(50, 2);
  CalibrationMeasurements data{measure(t.robot, poses, 10e-6, 3), poses};
  const CalibrationResult r = calibrate(t.nominal, data);
  ASSERT_TRUE(r.converged);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_GT(anchor_rms_error(t.nominal.description(), t.robot), 3e-3);  // the task is real
  EXPECT_LT(anchor_rms_error(r.robot, t.robot), 1e-4);
  EXPECT_GT(r.rms_residual_before, 1e-3);
  EXPECT_LT(r.rms_residual_after, 12e-6);
  EXPECT_NEAR(r.length_noise, 10e-6, 2e-6);
  ASSERT_EQ(r.parameters.size(), 4u * 8u);  // anchors and offsets
  for (const CalibrationParameter& p : r.parameters) {
    EXPECT_TRUE(p.determined) << p.name;
    EXPECT_GT(p.sigma, 0.0) << p.name;
    EXPECT_LT(std::abs(p.estimate - true_value(p.name, t.robot)), 4.0 * p.sigma) << p.name;
  }
}

TEST(Calibration, KnownPosesRecoverLengthOffsets) {
  const Truth t = perturbed_standin(5e-3, 0.02, 4);
  const MatrixX poses = spread_poses(50, 5);
  CalibrationMeasurements data{measure(t.robot, poses, 10e-6, 6), poses};
  const CalibrationResult r = calibrate(t.nominal, data);
  ASSERT_TRUE(r.converged);
  EXPECT_LT(anchor_rms_error(r.robot, t.robot), 1e-4);
  for (const CalibrationParameter& p : r.parameters)
    EXPECT_LT(std::abs(p.estimate - true_value(p.name, t.robot)), 4.0 * p.sigma) << p.name;
  // The written robot carries them, and they are what moved: 2 cm of offsets, not anchors.
  for (const CalibrationParameter& p : r.parameters) {
    const std::size_t i = static_cast<std::size_t>(std::stoi(p.name.substr(7)));
    if (p.name.ends_with("length_offset")) {
      EXPECT_EQ(r.robot.cables[i].length_offset, p.estimate) << p.name;
    }
  }
  for (int i = 0; i < 8; ++i)
    EXPECT_NEAR(r.robot.cables[static_cast<std::size_t>(i)].length_offset,
                t.robot.length_offsets()[i], 3e-4);
}

// The best rigid transform (Kabsch) of `from` onto `to`: the gauge-free comparison.
Matrix3X aligned(const Matrix3X& from, const Matrix3X& to) {
  const Vector3 cf = from.rowwise().mean(), ct = to.rowwise().mean();
  const Matrix3X a = from.colwise() - cf, b = to.colwise() - ct;
  const Eigen::JacobiSVD<Matrix3> svd(b * a.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 D = Matrix3::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1.0 : -1.0;
  const Matrix3 R = svd.matrixU() * D * svd.matrixV().transpose();
  return (R * a).colwise() + ct;
}

TEST(Calibration, UnknownPosesRecoverTheAnchorGeometryUpToTheFrame) {
  const Truth t = perturbed_standin(5e-3, 0.0, 7);
  const MatrixX poses = spread_poses(50, 8);
  CalibrationMeasurements data{measure(t.robot, poses, 10e-6, 9), std::nullopt};
  CalibrationSettings settings;
  settings.estimate_offsets = false;  // 8 cables, unknown poses: anchors and poses only
  const CalibrationResult r = calibrate(t.nominal, data, settings);
  ASSERT_TRUE(r.converged);
  EXPECT_FALSE(r.poses_known);
  EXPECT_LT(r.rms_residual_after, 12e-6);
  Matrix3X estimate(3, 8);
  for (int i = 0; i < 8; ++i)
    estimate.col(i) = r.robot.cables[static_cast<std::size_t>(i)].anchor_world;
  const Matrix3X fitted = aligned(estimate, t.robot.anchors_world());
  const double rms = std::sqrt((fitted - t.robot.anchors_world()).squaredNorm() / (3.0 * 8.0));
  EXPECT_LT(rms, 2e-4);
  // The gauge: the corrections have no mean translation.
  const Vector3 mean_change = (estimate - t.nominal.anchors_world()).rowwise().mean();
  EXPECT_LT(mean_change.norm(), 1e-9);
}

TEST(Calibration, OnePoseRepeatedLeavesAnchorsUndeterminedAndSaysSo) {
  const Truth t = perturbed_standin(5e-3, 0.0, 10);
  MatrixX poses(50, 6);
  for (int j = 0; j < 50; ++j) poses.row(j) << 2.0, 0.0, 6.0, 0.0, 0.0, 0.0;
  CalibrationMeasurements data{measure(t.robot, poses, 10e-6, 11), poses};
  const CalibrationResult r = calibrate(t.nominal, data);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("do not determine"), std::string::npos) << r.warnings.front();
  int undetermined = 0;
  for (const CalibrationParameter& p : r.parameters) undetermined += p.determined ? 0 : 1;
  EXPECT_GT(undetermined, 0);
}

TEST(Calibration, MeasurementsThatDoNotFitTheRobotAreInputErrors) {
  const model::RobotModel nominal = io::load_robot(test::example_robot());
  EXPECT_THROW(calibrate(nominal, {MatrixX::Ones(10, 7), std::nullopt}), InputError);
  // 2 unknown poses: 16 lengths for 8·4 + 12 − 6 unknowns.
  EXPECT_THROW(calibrate(nominal, {MatrixX::Constant(2, 8, 5.0), std::nullopt}), InputError);
  EXPECT_THROW(calibrate(nominal, {MatrixX::Constant(5, 8, 5.0), MatrixX::Zero(4, 6)}), InputError);
}

}  // namespace
}  // namespace cdpr::analysis
