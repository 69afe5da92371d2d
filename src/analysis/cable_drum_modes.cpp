#include "cdpr/analysis/cable_drum_modes.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "cdpr/core/error.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/kinematics.hpp"

namespace cdpr::analysis {

CableDrumModes cable_drum_modes(const model::RobotModel& robot, const model::PlatformPose& pose,
                                const WinchCableModel& winches) {
  const int m = robot.num_cables();
  if (winches.cable_stiffness.size() != m || !winches.cable_stiffness.allFinite() ||
      !(winches.cable_stiffness.array() > 0.0).all())
    throw ArgumentError("cable_drum_modes: need " + std::to_string(m) +
                        " finite cable stiffnesses EA > 0 (N)");
  if (!(winches.drum_radius > 0.0) || !(winches.drum_inertia > 0.0) ||
      !std::isfinite(winches.drum_radius) || !std::isfinite(winches.drum_inertia))
    throw ArgumentError("cable_drum_modes: drum radius and inertia must be finite and > 0");
  const model::CableState cables = model::cable_state(robot, pose);
  model::DynamicsTerms terms;
  model::compute_mass_and_gravity(robot, pose, terms);
  const int n = 6 + m;
  MatrixX mass = MatrixX::Zero(n, n);
  mass.topLeftCorner<6, 6>() = terms.mass_matrix;
  const double reflected = winches.drum_inertia / (winches.drum_radius * winches.drum_radius);
  for (int i = 0; i < m; ++i) mass(6 + i, 6 + i) = reflected;
  // δe = S·δz with S = [−Wᵀ, −I]; K = Sᵀ·diag(k)·S.
  MatrixX stretch(m, n);
  stretch.leftCols(6) = -cables.wrench_matrix.transpose();
  stretch.rightCols(m) = -MatrixX::Identity(m, m);
  const VectorX k = winches.cable_stiffness.cwiseQuotient(cables.lengths);
  const MatrixX stiffness = stretch.transpose() * k.asDiagonal() * stretch;
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixX> solver(stiffness, mass);
  CableDrumModes out;
  out.frequencies_hz.resize(n);
  out.drum_energy_share.resize(n);
  std::vector<double> drum;
  for (int j = 0; j < n; ++j) {
    const double omega2 = std::max(solver.eigenvalues()[j], 0.0);
    out.frequencies_hz[j] = std::sqrt(omega2) / (2.0 * std::numbers::pi);
    const VectorX v = solver.eigenvectors().col(j);
    const double platform = v.head<6>().dot(terms.mass_matrix * v.head<6>());
    const double drums = reflected * v.tail(m).squaredNorm();
    out.drum_energy_share[j] = drums / (platform + drums);
    if (out.drum_energy_share[j] > 0.5) drum.push_back(out.frequencies_hz[j]);
  }
  out.cable_drum_hz =
      Eigen::Map<const VectorX>(drum.data(), static_cast<Eigen::Index>(drum.size()));
  out.lowest_cable_drum_hz = drum.empty() ? std::numeric_limits<double>::infinity()
                                          : *std::min_element(drum.begin(), drum.end());
  return out;
}

}  // namespace cdpr::analysis
