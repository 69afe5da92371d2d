#include "cdpr/analysis/calibration.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/model/forward_kinematics.hpp"
#include "cdpr/model/pose.hpp"

namespace cdpr::analysis {
namespace {

constexpr double kDampingDecrease = 1.0 / 3.0;
constexpr double kDampingIncrease = 4.0;
constexpr double kMaxDamping = 1e10;
// A parameter is reported undetermined when it carries this share of an undetermined direction.
constexpr double kUndeterminedShare = 0.2;
constexpr int kGauge = 6;
// The largest length residual (m) of a start pose from the nominal robot's FK that still counts.
constexpr double kStartFitResidual = 0.1;

const char* const kAxis[3] = {"x", "y", "z"};

// Everything estimated: anchors (3m), offsets (m, optional), poses (N, optional).
struct Estimate {
  Matrix3X anchors;
  VectorX offsets;
  std::vector<model::PlatformPose> poses;
};

struct Layout {
  int m = 0, N = 0;
  bool offsets = false, poses = false;
  int offset_base() const { return 3 * m; }
  int pose_base() const { return 3 * m + (offsets ? m : 0); }
  int size() const { return pose_base() + (poses ? 6 * N : 0); }
};

// r_ij = |A_i − p_j − R_j b_i| + o_i − L_ij, row j·m + i; the Jacobian when asked.
void residuals(const model::RobotModel& model, const Estimate& e, const MatrixX& L,
               const Layout& layout, VectorX& r, MatrixX* J) {
  const int m = layout.m;
  r.resize(static_cast<Eigen::Index>(layout.N) * m);
  if (J) J->setZero(r.size(), layout.size());
  for (int j = 0; j < layout.N; ++j) {
    const model::PlatformPose& pose = e.poses[static_cast<std::size_t>(j)];
    for (int i = 0; i < m; ++i) {
      const Vector3 rb = pose.rotation * model.attachments_platform().col(i);
      const Vector3 v = e.anchors.col(i) - pose.position_world - rb;
      const double length = v.norm();
      const Eigen::Index row = static_cast<Eigen::Index>(j) * m + i;
      r[row] = length + e.offsets[i] - L(j, i);
      if (!J) continue;
      const Vector3 u = v / length;
      J->block<1, 3>(row, 3 * i) = u.transpose();
      if (layout.offsets) (*J)(row, layout.offset_base() + i) = 1.0;
      if (layout.poses) {
        // ∂l/∂[δp; δφ] = −[u; (R b) × u]ᵀ (l̇ = −Wᵀ·ẋ).
        const Eigen::Index c = layout.pose_base() + 6 * j;
        J->block<1, 3>(row, c) = -u.transpose();
        J->block<1, 3>(row, c + 3) = -rb.cross(u).transpose();
      }
    }
  }
}

Estimate moved(const Estimate& e, const VectorX& step, const Layout& layout) {
  Estimate next = e;
  for (int i = 0; i < layout.m; ++i) next.anchors.col(i) += step.segment<3>(3 * i);
  if (layout.offsets) next.offsets += step.segment(layout.offset_base(), layout.m);
  if (layout.poses)
    for (int j = 0; j < layout.N; ++j) {
      const Eigen::Index c = layout.pose_base() + 6 * j;
      model::PlatformPose& p = next.poses[static_cast<std::size_t>(j)];
      p.position_world += step.segment<3>(c);
      p.rotation = rotation_from_vector(step.segment<3>(c + 3)) * p.rotation;
    }
  return next;
}

double rms(const VectorX& r) {
  return r.size() ? std::sqrt(r.squaredNorm() / static_cast<double>(r.size())) : 0.0;
}

void check_measurements(const model::RobotModel& model, const CalibrationMeasurements& data) {
  const int m = model.num_cables();
  if (data.lengths.cols() != m)
    throw InputError("lengths", std::to_string(data.lengths.cols()) + " columns",
                     std::to_string(m) + " columns l_1..l_" + std::to_string(m) +
                         ", one per cable of the robot");
  if (data.lengths.rows() < 1) throw InputError("lengths", "no rows", "at least one measurement");
  if (!data.lengths.allFinite())
    throw InputError("lengths", "a value that is not finite", "finite lengths (m)");
  if (data.poses) {
    if (data.poses->rows() != data.lengths.rows() || data.poses->cols() != 6)
      throw InputError(
          "poses", std::to_string(data.poses->rows()) + " x " + std::to_string(data.poses->cols()),
          std::to_string(data.lengths.rows()) + " x 6, one pose per row of lengths");
    if (!data.poses->allFinite())
      throw InputError("poses", "a value that is not finite", "finite poses");
  }
}

}  // namespace

CalibrationResult calibrate(const model::RobotModel& nominal, const CalibrationMeasurements& data,
                            const CalibrationSettings& settings) {
  check_measurements(nominal, data);
  if (settings.max_iterations < 1 || !(settings.step_tolerance > 0.0) ||
      !(settings.length_noise >= 0.0) || !(settings.undetermined_ratio > 0.0))
    throw ArgumentError("calibrate: settings out of range");
  Layout layout;
  layout.m = nominal.num_cables();
  layout.N = static_cast<int>(data.lengths.rows());
  layout.offsets = settings.estimate_offsets;
  layout.poses = !data.poses.has_value();
  const int n = layout.size();
  const int gauge = layout.poses ? kGauge : 0;
  const int observations = layout.N * layout.m;
  if (observations < n - gauge)
    throw InputError("lengths",
                     std::to_string(layout.N) + " rows (" + std::to_string(observations) +
                         " lengths for " + std::to_string(n - gauge) + " unknowns)",
                     "at least as many measured lengths as unknowns: more rows" +
                         std::string(layout.poses ? " (each unknown pose adds 6 unknowns)" : ""));

  CalibrationResult result;
  result.poses_known = !layout.poses;
  result.observations = observations;
  result.unknowns = n - gauge;

  // Start: the nominal robot, at the given poses or at the FK poses of the nominal robot.
  Estimate e;
  e.anchors = nominal.anchors_world();
  e.offsets = nominal.length_offsets();
  e.poses.resize(static_cast<std::size_t>(layout.N));
  if (data.poses) {
    for (int j = 0; j < layout.N; ++j)
      e.poses[static_cast<std::size_t>(j)] =
          model::PlatformPose::from_vector(data.poses->row(j).transpose());
  } else {
    // The nominal robot is off by what calibration is for (millimetres): its best fit counts.
    model::ForwardKinematicsSettings fk_settings;
    fk_settings.max_fit_residual = kStartFitResidual;
    model::ForwardKinematics fk(nominal, fk_settings);
    model::PlatformPose guess;
    int failures = 0;
    for (int j = 0; j < layout.N; ++j) {
      const VectorX L = data.lengths.row(j).transpose();
      // From the previous row (a robot's measurements come along a path) and from the default
      // guess: the better fit (a warm start from a far row can end in another local minimum).
      const model::ForwardKinematicsResult& cold = fk.solve(L, fk.default_guess(L));
      model::PlatformPose best = cold.pose;
      double best_residual = cold.max_residual;
      bool converged = cold.converged;
      if (j > 0) {
        const model::ForwardKinematicsResult& warm = fk.solve(L, guess);
        if (warm.max_residual < best_residual) {
          best = warm.pose;
          best_residual = warm.max_residual;
          converged = warm.converged;
        }
      }
      if (!converged) ++failures;
      guess = best;
      e.poses[static_cast<std::size_t>(j)] = best;
    }
    if (failures > 0)
      result.warnings.push_back(std::to_string(failures) +
                                " rows have no pose on the nominal robot within 0.1 m of their "
                                "lengths; their poses start from the best fit found");
  }

  VectorX r;
  MatrixX J;
  residuals(nominal, e, data.lengths, layout, r, nullptr);
  result.rms_residual_before = rms(r);

  // The gauge's null-space basis Z (orthonormal): steps δ = Z·y keep C·ΔA = 0.
  MatrixX Z;
  if (gauge > 0) {
    MatrixX C = MatrixX::Zero(gauge, n);
    const Vector3 centroid = nominal.anchors_world().rowwise().mean();
    for (int i = 0; i < layout.m; ++i) {
      C.block<3, 3>(0, 3 * i).setIdentity();
      C.block<3, 3>(3, 3 * i) = skew(nominal.anchors_world().col(i) - centroid);
    }
    const Eigen::HouseholderQR<MatrixX> qr(C.transpose());
    const MatrixX Q = qr.householderQ();
    Z = Q.rightCols(n - gauge);
  } else {
    Z = MatrixX::Identity(n, n);
  }
  const Eigen::Index reduced = Z.cols();

  residuals(nominal, e, data.lengths, layout, r, &J);
  double cost = r.squaredNorm();
  double lambda = 1e-6;
  MatrixX JZ, H;
  VectorX column_scale(reduced), g;
  Eigen::SelfAdjointEigenSolver<MatrixX> eigen;
  Eigen::Array<bool, Eigen::Dynamic, 1> determined;
  auto decompose = [&] {
    JZ = J * Z;
    for (Eigen::Index c = 0; c < reduced; ++c) {
      const double norm = JZ.col(c).norm();
      column_scale[c] = norm > 0.0 ? 1.0 / norm : 1.0;
    }
    JZ = JZ * column_scale.asDiagonal();
    H = JZ.transpose() * JZ;
    eigen.compute(H);
    const double largest = eigen.eigenvalues().maxCoeff();
    const double floor = settings.undetermined_ratio * settings.undetermined_ratio * largest;
    determined = eigen.eigenvalues().array() > floor;
    g = JZ.transpose() * r;
  };
  decompose();

  for (result.iterations = 0; result.iterations < settings.max_iterations;) {
    ++result.iterations;
    bool accepted = false, small_step = false;
    const double previous_cost = cost;
    while (!accepted) {
      const double largest = eigen.eigenvalues().maxCoeff();
      VectorX projected = eigen.eigenvectors().transpose() * g;
      for (Eigen::Index k = 0; k < reduced; ++k)
        projected[k] =
            determined[k] ? -projected[k] / (eigen.eigenvalues()[k] + lambda * largest) : 0.0;
      const VectorX step = Z * (column_scale.asDiagonal() * (eigen.eigenvectors() * projected));
      small_step = step.cwiseAbs().maxCoeff() <= settings.step_tolerance;
      const Estimate trial = moved(e, step, layout);
      VectorX trial_r;
      residuals(nominal, trial, data.lengths, layout, trial_r, nullptr);
      const double trial_cost = trial_r.squaredNorm();
      if (trial_cost < cost) {
        e = trial;
        cost = trial_cost;
        lambda = std::max(lambda * kDampingDecrease, 1e-15);
        accepted = true;
      } else if (small_step) {
        break;  // rounding keeps a negligible step from lowering the cost: stationary
      } else {
        lambda *= kDampingIncrease;
        if (lambda > kMaxDamping) break;
      }
    }
    if (!accepted) {
      result.converged = small_step;
      break;
    }
    residuals(nominal, e, data.lengths, layout, r, &J);
    decompose();
    // A step that no longer changes the cost beyond rounding: converged too.
    if (previous_cost - cost <= 1e-14 * previous_cost) small_step = true;
    if (small_step) {
      result.converged = true;
      break;
    }
  }
  residuals(nominal, e, data.lengths, layout, r, &J);
  decompose();
  result.rms_residual_after = rms(r);

  // σ_l: given, or from the residuals with the determined directions' degrees of freedom.
  const int rank = static_cast<int>(determined.count());
  if (settings.length_noise > 0.0) {
    result.length_noise = settings.length_noise;
  } else if (observations > rank) {
    result.length_noise = std::sqrt(r.squaredNorm() / (observations - rank));
  } else {
    result.length_noise = 0.0;
    result.warnings.push_back(
        "no redundant measurements: the length noise cannot be estimated, sigmas are 0 (give "
        "--length-noise)");
  }

  // Covariance of the parameters: σ²·Z·S·V_d·E_d⁻¹·V_dᵀ·S·Zᵀ; only its diagonal is reported.
  MatrixX factor = MatrixX::Zero(n, rank);
  {
    Eigen::Index c = 0;
    for (Eigen::Index k = 0; k < reduced; ++k) {
      if (!determined[k]) continue;
      factor.col(c++) = Z * (column_scale.asDiagonal() * eigen.eigenvectors().col(k)) /
                        std::sqrt(eigen.eigenvalues()[k]);
    }
  }
  const VectorX variance =
      factor.rowwise().squaredNorm() * (result.length_noise * result.length_noise);
  // Undetermined: the parameters that carry an undetermined direction.
  std::vector<bool> undetermined(static_cast<std::size_t>(n), false);
  for (Eigen::Index k = 0; k < reduced; ++k) {
    if (determined[k]) continue;
    const VectorX direction = Z * (column_scale.asDiagonal() * eigen.eigenvectors().col(k));
    const double norm = direction.norm();
    for (int p = 0; p < n; ++p)
      if (std::abs(direction[p]) > kUndeterminedShare * norm)
        undetermined[static_cast<std::size_t>(p)] = true;
  }

  result.robot = nominal.description();
  for (int i = 0; i < layout.m; ++i) {
    model::CableDescription& cable = result.robot.cables[static_cast<std::size_t>(i)];
    const std::string prefix = "cables[" + std::to_string(i) + "].";
    for (int k = 0; k < 3; ++k) {
      const int p = 3 * i + k;
      result.parameters.push_back({prefix + "anchor." + kAxis[k], cable.anchor_world[k],
                                   e.anchors(k, i), std::sqrt(variance[p]),
                                   !undetermined[static_cast<std::size_t>(p)]});
    }
    cable.anchor_world = e.anchors.col(i);
    if (layout.offsets) {
      const int p = layout.offset_base() + i;
      result.parameters.push_back({prefix + "length_offset", cable.length_offset, e.offsets[i],
                                   std::sqrt(variance[p]),
                                   !undetermined[static_cast<std::size_t>(p)]});
      cable.length_offset = e.offsets[i];
    }
  }
  std::string names;
  int undetermined_count = 0;
  for (CalibrationParameter& p : result.parameters)
    if (!p.determined) {
      p.sigma = 0.0;
      names += (undetermined_count++ ? ", " : "") + p.name;
    }
  if (layout.poses)
    for (int j = 0; j < layout.N; ++j)
      for (int k = 0; k < 6; ++k)
        if (undetermined[static_cast<std::size_t>(layout.pose_base() + 6 * j + k)]) {
          names += (undetermined_count++ ? ", " : "") + ("poses[" + std::to_string(j) + "]");
          break;
        }
  if (undetermined_count > 0)
    result.warnings.push_back(
        "the measurements do not determine " + names +
        " (kept at the nominal values, sigma 0): measure at more varied poses");
  if (!result.converged)
    result.warnings.push_back("the estimation stopped after " + std::to_string(result.iterations) +
                              " iterations without converging");
  for (const model::PlatformPose& p : e.poses) result.poses.push_back(p.to_vector());
  return result;
}

}  // namespace cdpr::analysis
