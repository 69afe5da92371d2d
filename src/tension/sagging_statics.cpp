#include "cdpr/tension/sagging_statics.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/model/cable_ends.hpp"

namespace cdpr::tension {
namespace {

// The directions have settled when no unit tangent moves by more than this between passes.
constexpr double kDirectionTolerance = 1e-10;  // the tensions are found to ~1e-10
constexpr int kMaxPasses = 100;

}  // namespace

SaggingStatics sagging_static_tensions(const model::RobotModel& robot,
                                       const model::PlatformPose& pose, const SaggingCables& cables,
                                       const Vector6& wrench, TensionDistributor& distributor) {
  const Eigen::Index m = robot.num_cables();
  if (cables.mass_per_length.size() != m || cables.stiffness.size() != m)
    throw ArgumentError("sagging_static_tensions: mass_per_length and stiffness need " +
                        std::to_string(m) + " values");
  if (!cables.mass_per_length.allFinite() || (cables.mass_per_length.array() < 0.0).any() ||
      !(cables.stiffness.array() > 0.0).all())
    throw ArgumentError(
        "sagging_static_tensions: mass_per_length must be finite and >= 0 (kg/m), stiffness > 0 "
        "(N)");
  const model::CableState state = model::cable_state(robot, pose);
  SaggingStatics out;
  out.wrench_matrix = state.wrench_matrix;
  out.attachment_tensions = VectorX::Zero(m);
  out.anchor_tensions = VectorX::Zero(m);
  out.unstrained_lengths = VectorX::Zero(m);
  out.sags = VectorX::Zero(m);
  out.forces.assign(static_cast<std::size_t>(m), {});
  Matrix3X directions = state.unit_vectors;
  std::vector<model::CatenarySolution> solutions(static_cast<std::size_t>(m));
  // A heavy cable cannot pull with less than its own weight asks for: where the distribution
  // wants less, that cable's lower limit is raised to what it can do and the distribution rerun.
  VectorX floor = robot.tension_min();
  std::unique_ptr<TensionDistributor> raised;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    out.iterations = pass + 1;
    out.distribution =
        (raised ? *raised : distributor).solve(out.wrench_matrix, wrench, out.attachment_tensions);
    bool lengths_found = true, floor_raised = false;
    double moved = 0.0;
    for (Eigen::Index i = 0; i < m; ++i) {
      const model::CatenaryCable cable{cables.mass_per_length[i] * robot.gravity(),
                                       cables.stiffness[i]};
      const Vector3 fixed = model::cable_fixed_end(pose, state, i);
      const Vector3 attachment = model::cable_attachment_end(pose, state, i);
      const double tau = out.attachment_tensions[i];
      model::CatenarySolution& sol = solutions[static_cast<std::size_t>(i)];
      if (!(tau > 0.0)) {
        // A cable the distribution leaves unloaded: as long as its chord, sagging freely.
        out.unstrained_lengths[i] = state.lengths[i];
        sol = model::solve_catenary(fixed, attachment, state.lengths[i], cable);
        if (cable.weight_per_length > 0.0) lengths_found = false;
        continue;
      }
      double length = 0.0;
      const bool found =
          model::unstrained_length_for_tension(fixed, attachment, tau, cable, length, sol);
      lengths_found = found && lengths_found;
      if (!found && sol.tension_attachment > tau && sol.tension_attachment > floor[i] &&
          sol.tension_attachment < robot.tension_max()[i]) {
        floor[i] = sol.tension_attachment * (1.0 + 1e-9);
        floor_raised = true;
      }
      out.unstrained_lengths[i] = length;
      if (sol.tension_attachment > 0.0) {
        const Vector3 d = model::attachment_direction(sol);
        moved = std::max(moved, (d - directions.col(i)).norm());
        directions.col(i) = d;
      }
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      out.wrench_matrix.col(i).head<3>() = directions.col(i);
      out.wrench_matrix.col(i).tail<3>() = state.attachments_world.col(i).cross(directions.col(i));
    }
    out.converged = lengths_found && moved <= kDirectionTolerance;
    if (floor_raised) {
      model::RobotDescription d = robot.description();
      for (Eigen::Index i = 0; i < m; ++i)
        d.cables[static_cast<std::size_t>(i)].tension_min = floor[i];
      raised = std::make_unique<TensionDistributor>(model::RobotModel(std::move(d)),
                                                    distributor.settings());
      continue;
    }
    if (moved <= kDirectionTolerance) break;
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    const model::CatenarySolution& sol = solutions[static_cast<std::size_t>(i)];
    const model::CatenaryCable cable{cables.mass_per_length[i] * robot.gravity(),
                                     cables.stiffness[i]};
    out.anchor_tensions[i] = sol.tension_anchor;
    out.forces[static_cast<std::size_t>(i)] = sol.forces;
    out.sags[i] = model::catenary_sag(model::cable_fixed_end(pose, state, i),
                                      model::cable_attachment_end(pose, state, i),
                                      out.unstrained_lengths[i], cable, sol.forces);
  }
  return out;
}

}  // namespace cdpr::tension
