// Forward kinematics against independent truths: the pose that generated the lengths (every
// shipped robot, seeded feasible poses), a finite-difference length Jacobian in the contract's
// pose coordinates for the covariance, and the statistics of noisy solves against it.
#include "cdpr/model/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <vector>

#include "cdpr/core/error.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/tension/tension_distribution.hpp"
#include "random_robot.hpp"
#include "support/paths.hpp"

namespace cdpr::model {
namespace {

VectorX lengths_at(const RobotModel& model, const PoseVector& x) {
  return cable_state(model, PlatformPose::from_vector(x)).lengths + model.length_offsets();
}

std::vector<std::string> shipped_robots() {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_dir() + "/robots"))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Feasible: the static tensions holding the platform's weight exist within the limits (the
// wrench-feasible workspace at zero external wrench), every cable longer than 1 cm.
bool statically_feasible(const RobotModel& model, tension::TensionDistributor& distributor,
                         const PoseVector& x) {
  const PlatformPose pose = PlatformPose::from_vector(x);
  for (Eigen::Index i = 0; i < model.num_cables(); ++i) {
    const Vector3 v = model.anchors_world().col(i) - pose.position_world -
                      pose.rotation * model.attachments_platform().col(i);
    if (v.norm() < 1e-2) return false;
  }
  const CableState cables = cable_state(model, pose);
  DynamicsTerms terms;
  compute_mass_and_gravity(model, pose, terms);
  VectorX tensions(model.num_cables());
  return distributor.solve(cables.wrench_matrix, -terms.gravity_wrench, tensions).kind ==
         tension::TensionCase::exact;
}

// Seeded feasible poses: positions in the anchors' bounding box (and below it, for suspended
// robots), orientations within ±0.3 rad per Euler angle.
std::vector<PoseVector> feasible_poses(const RobotModel& model, int count, unsigned seed) {
  std::mt19937 rng(seed);
  tension::TensionDistributor distributor(model);
  const Vector3 lo = model.anchors_world().rowwise().minCoeff();
  const Vector3 hi = model.anchors_world().rowwise().maxCoeff();
  const double extent = (hi - lo).maxCoeff();
  std::vector<PoseVector> poses;
  for (int attempt = 0; attempt < 200000 && static_cast<int>(poses.size()) < count; ++attempt) {
    PoseVector x;
    x << test::uniform(rng, lo.x(), hi.x()), test::uniform(rng, lo.y(), hi.y()),
        test::uniform(rng, lo.z() - 0.5 * extent, hi.z()), test::uniform(rng, -0.3, 0.3),
        test::uniform(rng, -0.3, 0.3), test::uniform(rng, -0.3, 0.3);
    if (statically_feasible(model, distributor, x)) poses.push_back(x);
  }
  return poses;
}

double position_error(const ForwardKinematicsResult& r, const PoseVector& truth) {
  return (r.pose.position_world - truth.head<3>()).norm();
}

double rotation_error(const ForwardKinematicsResult& r, const PoseVector& truth) {
  return rotation_angle(r.pose.rotation * rotation_from_rpy(truth.tail<3>()).transpose());
}

TEST(ForwardKinematics, ExactLengthsGiveTheTruePoseOnEveryShippedRobot) {
  const std::vector<std::string> robots = shipped_robots();
  ASSERT_GE(robots.size(), 4u);
  for (const std::string& file : robots) {
    SCOPED_TRACE(file);
    const RobotModel model = io::load_robot(file);
    const std::vector<PoseVector> poses = feasible_poses(model, 50, 11);
    ASSERT_EQ(poses.size(), 50u) << "too few feasible poses sampled";
    ForwardKinematics fk(model);
    std::mt19937 rng(3);
    double worst = 0.0;
    int most_iterations = 0;
    for (const PoseVector& truth : poses) {
      const VectorX L = lengths_at(model, truth);
      // Warm start: the pose of a moment ago (a few cm, a few degrees away).
      PoseVector warm = truth;
      warm.head<3>() += test::uniform_vector(rng, -0.05, 0.05);
      warm.tail<3>() += test::uniform_vector(rng, -0.05, 0.05);
      const ForwardKinematicsResult& r = fk.solve(L, PlatformPose::from_vector(warm));
      ASSERT_TRUE(r.converged) << to_string(r.status) << " at " << truth.transpose();
      EXPECT_LT(position_error(r, truth), 1e-9);
      EXPECT_LT(rotation_error(r, truth), 1e-9);
      EXPECT_LT(r.max_residual, 1e-10);
      EXPECT_LT(r.iterations, 20);
      worst = std::max(worst, position_error(r, truth));
      most_iterations = std::max(most_iterations, r.iterations);
    }
    const std::string name = std::filesystem::path(file).stem().string();
    RecordProperty(name + "_max_position_error_m", format_number(worst));
    RecordProperty(name + "_max_iterations", most_iterations);
  }
}

TEST(ForwardKinematics, ColdStartFromTheDefaultGuessFindsTheTruePose) {
  // Fully constrained (hephaestus) and suspended robots (caroca, robocrane: anchors in one plane,
  // where the mirror image above the anchors has the same lengths).
  for (const std::string& file : shipped_robots()) {
    SCOPED_TRACE(file);
    const RobotModel model = io::load_robot(file);
    ForwardKinematics fk(model);
    int found = 0;
    const std::vector<PoseVector> poses = feasible_poses(model, 30, 17);
    for (const PoseVector& truth : poses) {
      const VectorX L = lengths_at(model, truth);
      const ForwardKinematicsResult& r = fk.solve(L, fk.default_guess(L));
      if (r.converged && position_error(r, truth) < 1e-9 && rotation_error(r, truth) < 1e-9)
        ++found;
    }
    EXPECT_EQ(found, static_cast<int>(poses.size()));
  }
}

TEST(ForwardKinematics, CovarianceIsTheInverseNormalMatrixOfFiniteDifferenceLengthJacobian) {
  // Independent of W and of the twist-to-Euler-rate map: central differences of the length
  // function in the contract's coordinates [x y z roll pitch yaw].
  std::mt19937 rng(8);
  for (int trial = 0; trial < 10; ++trial) {
    const RobotModel model(test::random_robot_description(rng, test::random_cable_count(rng)));
    const PoseVector truth = test::random_pose_vector(rng);
    const VectorX L = lengths_at(model, truth);
    MatrixX J(model.num_cables(), 6);
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      PoseVector plus = truth, minus = truth;
      plus[j] += h;
      minus[j] -= h;
      J.col(j) = (lengths_at(model, plus) - lengths_at(model, minus)) / (2 * h);
    }
    const Matrix6 expected = (J.transpose() * J).inverse();
    ForwardKinematics fk(model);
    const ForwardKinematicsResult& r = fk.solve(L, PlatformPose::from_vector(truth));
    ASSERT_TRUE(r.converged);
    const double scale = expected.cwiseAbs().maxCoeff();
    EXPECT_LT((r.covariance - expected).cwiseAbs().maxCoeff(), 1e-6 * scale)
        << "expected\n"
        << expected << "\ngot\n"
        << r.covariance;
  }
}

TEST(ForwardKinematics, ErrorFromLengthNoiseMatchesTheCovariance) {
  // 200 solves from lengths with 10 µm white noise: the mean squared Mahalanobis distance of the
  // pose error under σ²·covariance is chi-square(6)/200: mean 6, standard deviation √(12/200)
  // ≈ 0.245; the band is ±4 of those. Seeded: the same 200 draws every run.
  const RobotModel model = io::load_robot(test::example_robot());
  const double sigma = 10e-6;
  const int trials = 200;
  for (const PoseVector& truth : feasible_poses(model, 3, 5)) {
    SCOPED_TRACE(truth.transpose());
    ForwardKinematics fk(model);
    const VectorX exact = lengths_at(model, truth);
    std::mt19937_64 rng(42);
    std::normal_distribution<double> noise(0.0, sigma);
    double sum = 0.0;
    for (int k = 0; k < trials; ++k) {
      VectorX L = exact;
      for (Eigen::Index i = 0; i < L.size(); ++i) L[i] += noise(rng);
      const ForwardKinematicsResult& r = fk.solve(L, PlatformPose::from_vector(truth));
      ASSERT_TRUE(r.converged) << to_string(r.status);
      PoseVector e = r.pose_vector - truth;
      const Matrix6 cov = sigma * sigma * r.covariance;
      sum += e.dot(cov.ldlt().solve(e));
    }
    const double mean = sum / trials;
    RecordProperty("mean_mahalanobis2_at_z_" + format_number(truth[2]), format_number(mean));
    const double band = 4.0 * std::sqrt(12.0 / trials);
    EXPECT_NEAR(mean, 6.0, band);
  }
}

TEST(ForwardKinematics, LengthOffsetsAreSubtractedFromTheMeasurement) {
  std::mt19937 rng(21);
  RobotDescription d = test::random_robot_description(rng, 8);
  for (CableDescription& c : d.cables) c.length_offset = test::uniform(rng, -0.2, 0.2);
  const RobotModel model(d);
  const PoseVector truth = test::random_pose_vector(rng);
  // Measured = geometric + offset.
  const VectorX L =
      cable_state(model, PlatformPose::from_vector(truth)).lengths + model.length_offsets();
  ForwardKinematics fk(model);
  const ForwardKinematicsResult& r = fk.solve(L, fk.default_guess(L));
  ASSERT_TRUE(r.converged) << to_string(r.status);
  EXPECT_LT(position_error(r, truth), 1e-9);
}

TEST(ForwardKinematics, AllAttachmentsAtOnePointIsIllConditioned) {
  // The lengths then do not depend on the orientation at all.
  std::mt19937 rng(4);
  RobotDescription d = test::random_robot_description(rng, 6);
  for (CableDescription& c : d.cables) c.attachment_platform = Vector3(0.1, -0.2, 0.05);
  const RobotModel model(d);
  PoseVector truth;
  truth << 0.3, -0.4, 5.0, 0, 0, 0;
  ForwardKinematics fk(model);
  const VectorX L = lengths_at(model, truth);
  PoseVector guess = truth;
  guess.head<3>() += Vector3(0.05, 0.05, -0.05);
  const ForwardKinematicsResult& r = fk.solve(L, PlatformPose::from_vector(guess));
  EXPECT_EQ(r.status, ForwardKinematicsStatus::ill_conditioned);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.condition_number, fk.settings().max_condition_number);
}

TEST(ForwardKinematics, LengthsNoPoseCanHaveDoNotConverge) {
  const RobotModel model = io::load_robot(test::example_robot());
  ForwardKinematics fk(model);
  // Every cable 1 mm long: the anchors are metres apart, no pose is near.
  const VectorX L = VectorX::Constant(model.num_cables(), 1e-3);
  const ForwardKinematicsResult& r = fk.solve(L, fk.default_guess(L));
  EXPECT_EQ(r.status, ForwardKinematicsStatus::not_converged);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.max_residual, 0.1);
}

TEST(ForwardKinematics, BadInputThrows) {
  const RobotModel model = io::load_robot(test::example_robot());
  ForwardKinematics fk(model);
  EXPECT_THROW(fk.solve(VectorX::Ones(model.num_cables() - 1), PlatformPose{}), ArgumentError);
  VectorX L = VectorX::Constant(model.num_cables(), 5.0);
  L[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fk.solve(L, PlatformPose{}), ArgumentError);
  ForwardKinematicsSettings bad;
  bad.max_iterations = 0;
  EXPECT_THROW(ForwardKinematics(model, bad), ArgumentError);
}

}  // namespace
}  // namespace cdpr::model
