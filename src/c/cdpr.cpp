// The C API (include/cdpr/c/cdpr.h): thin handles over io::Scenario, control::Controller,
// the simulator's loop stages and tension::TensionDistributor. Every entry point catches
// everything: no exception may unwind into a C caller.
#include "cdpr/c/cdpr.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <optional>
#include <string>

#include "cdpr/core/error.hpp"
#include "cdpr/core/rotation.hpp"
#include "cdpr/io/robot_file.hpp"
#include "cdpr/io/scenario_file.hpp"
#include "cdpr/model/dynamics.hpp"
#include "cdpr/model/forward_kinematics.hpp"
#include "cdpr/model/kinematics.hpp"
#include "cdpr/sim/delay_line.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/robot_as_built.hpp"

namespace {

using cdpr::PoseVector;
using cdpr::TwistVector;
using cdpr::VectorX;

//! Messages of the step functions go into a fixed buffer of the handle: no allocation there.
struct ErrorText {
  char text[256] = {0};
  void set(const char* message) {
    std::strncpy(text, message, sizeof(text) - 1);
    text[sizeof(text) - 1] = '\0';
  }
  void clear() { text[0] = '\0'; }
};

void copy_message(const char* message, char* error, size_t error_size) {
  if (error == nullptr || error_size == 0) return;
  std::strncpy(error, message, error_size - 1);
  error[error_size - 1] = '\0';
}

//! Runs `body`, turning every exception into a status and a message.
template <class Body>
int guarded(Body&& body, char* error, size_t error_size) {
  try {
    copy_message("", error, error_size);
    return body();
  } catch (const cdpr::InputError& e) {
    copy_message(e.what(), error, error_size);
    return CDPR_ERROR_INPUT;
  } catch (const cdpr::ArgumentError& e) {
    copy_message(e.what(), error, error_size);
    return CDPR_ERROR_ARGUMENT;
  } catch (const cdpr::Error& e) {
    copy_message(e.what(), error, error_size);
    return CDPR_ERROR_INPUT;  // cdpr::Error is a file that cannot be read or written
  } catch (const std::bad_alloc&) {
    copy_message("out of memory", error, error_size);
    return CDPR_ERROR_INTERNAL;
  } catch (const std::exception& e) {
    copy_message(e.what(), error, error_size);
    return CDPR_ERROR_INTERNAL;
  } catch (...) {
    copy_message("unknown error", error, error_size);
    return CDPR_ERROR_INTERNAL;
  }
}

bool all_finite(const double* values, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(values[i])) return false;
  return true;
}

void to_c_state(const cdpr::control::PlatformState& in, cdpr_state& out) {
  for (int i = 0; i < 3; ++i) out.position[i] = in.pose.position_world(i);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.rotation[3 * r + c] = in.pose.rotation(r, c);
  for (int i = 0; i < 6; ++i) out.twist[i] = in.twist(i);
  const bool encoders = in.cable_length_changes.size() > 0;
  out.cable_length_changes = encoders ? in.cable_length_changes.data() : nullptr;
  out.cable_length_change_rates = encoders ? in.cable_length_change_rates.data() : nullptr;
}

}  // namespace

struct cdpr_controller {
  cdpr::io::Scenario scenario;
  std::shared_ptr<const cdpr::trajectory::Trajectory> reference;
  std::unique_ptr<cdpr::control::Controller> controller;
  std::string name;  //!< "pid_plus", "smc" or "mpc"
  int num_cables = 0;
  // Two preallocated states: with and without encoder data, so that either kind of caller is
  // served without resizing (allocating) in step.
  cdpr::control::PlatformState state, state_with_encoders;
  VectorX tensions;
  cdpr::control::ControlDiagnostics diagnostics;
  ErrorText error;

  //! Fills the state the controller gets from a cdpr_state (false with a message when invalid).
  const cdpr::control::PlatformState* from_c_state(const cdpr_state& in) {
    if (!all_finite(in.position, 3) || !all_finite(in.rotation, 9) || !all_finite(in.twist, 6)) {
      error.set("cdpr_state: every number must be finite");
      return nullptr;
    }
    const bool encoders = in.cable_length_changes != nullptr;
    if (encoders != (in.cable_length_change_rates != nullptr)) {
      error.set("cdpr_state: give both encoder arrays or neither");
      return nullptr;
    }
    cdpr::control::PlatformState& s = encoders ? state_with_encoders : state;
    for (int i = 0; i < 3; ++i) s.pose.position_world(i) = in.position[i];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s.pose.rotation(r, c) = in.rotation[3 * r + c];
    s.pose_vector = s.pose.to_vector();
    for (int i = 0; i < 6; ++i) s.twist(i) = in.twist[i];
    if (encoders) {
      if (!all_finite(in.cable_length_changes, num_cables) ||
          !all_finite(in.cable_length_change_rates, num_cables)) {
        error.set("cdpr_state: the encoder values must be finite");
        return nullptr;
      }
      for (int i = 0; i < num_cables; ++i) {
        s.cable_length_changes(i) = in.cable_length_changes[i];
        s.cable_length_change_rates(i) = in.cable_length_change_rates[i];
      }
    }
    return &s;
  }

  int step(double t, const cdpr::control::PlatformState& s, double* out) {
    diagnostics = cdpr::control::ControlDiagnostics{};
    controller->step(t, s, *reference, tensions, diagnostics);
    if (tensions.size() != num_cables || !tensions.allFinite()) {
      error.set("the controller returned no usable tensions");
      return CDPR_ERROR_NUMERICAL;
    }
    for (int i = 0; i < num_cables; ++i) out[i] = tensions(i);
    return CDPR_OK;
  }
};

struct cdpr_plant {
  std::shared_ptr<const cdpr::model::RobotModel> controllers_robot;
  cdpr::sim::SimulationConfig config;
  cdpr::trajectory::TrajectorySample start;
  double duration = 0.0;
  std::unique_ptr<cdpr::sim::RobotAsBuilt> as_built;
  std::unique_ptr<cdpr::sim::RigidPlant> rigid;
  cdpr::sim::IdealActuator ideal_actuator;
  cdpr::sim::ExactSensor exact_sensor;
  cdpr::sim::Loop loop;
  std::optional<cdpr::sim::DelayLine> delay;
  cdpr::control::PlatformState measured;
  VectorX command, input;
  bool fresh = false, was_reset = false;
  ErrorText error;
};

struct cdpr_robot {
  explicit cdpr_robot(cdpr::model::RobotModel m)
      : model(std::move(m)),
        cables(cdpr::model::make_cable_state(model)),
        distributor(model),
        tensions(VectorX::Zero(model.num_cables())),
        forward_kinematics(model),
        measured_lengths(VectorX::Zero(model.num_cables())) {}
  cdpr::model::RobotModel model;
  cdpr::model::CableState cables;
  cdpr::model::DynamicsTerms dynamics;
  cdpr::tension::TensionDistributor distributor;
  VectorX tensions;
  cdpr::model::ForwardKinematics forward_kinematics;  // refers to `model` (declared before it)
  VectorX measured_lengths;
  ErrorText error;
};

extern "C" {

const char* cdpr_version(void) { return CDPR_VERSION; }

const char* cdpr_status_text(int status) {
  switch (status) {
    case CDPR_OK:
      return "ok";
    case CDPR_ERROR_INPUT:
      return "bad input";
    case CDPR_ERROR_ARGUMENT:
      return "bad argument";
    case CDPR_ERROR_NUMERICAL:
      return "numerical failure";
    case CDPR_ERROR_INTERNAL:
      return "internal error";
    default:
      return "unknown status";
  }
}

int cdpr_controller_create(const char* scenario_path, const char* controller, cdpr_controller** out,
                           char* error, size_t error_size) {
  if (out != nullptr) *out = nullptr;
  return guarded(
      [&]() -> int {
        if (scenario_path == nullptr || controller == nullptr || out == nullptr)
          throw cdpr::ArgumentError("cdpr_controller_create: null argument");
        auto handle = std::make_unique<cdpr_controller>();
        handle->scenario = cdpr::io::load_scenario(scenario_path);
        handle->name = controller;
        handle->controller = cdpr::io::make_controller(handle->scenario, handle->name);
        handle->reference = handle->scenario.make_reference();
        const int m = handle->scenario.robot->num_cables();
        handle->num_cables = m;
        handle->tensions = VectorX::Zero(m);
        handle->state_with_encoders.cable_length_changes = VectorX::Zero(m);
        handle->state_with_encoders.cable_length_change_rates = VectorX::Zero(m);
        // At rest at the reference's start, as simulate() starts; encoders when the scenario's
        // plant has winches (they then read zero at the start).
        const cdpr::trajectory::TrajectorySample start = handle->reference->sample(0.0);
        const bool winches = handle->scenario.plant && handle->scenario.plant->winches;
        cdpr::control::PlatformState& first = winches ? handle->state_with_encoders : handle->state;
        first.pose = {start.pose.head<3>(), start.rotation};
        first.pose_vector = first.pose.to_vector();
        first.twist.setZero();
        handle->controller->reset(0.0, first, *handle->reference);
        *out = handle.release();
        return CDPR_OK;
      },
      error, error_size);
}

int cdpr_controller_step(cdpr_controller* c, double t, const double state[12], double* tensions) {
  if (c == nullptr) return CDPR_ERROR_ARGUMENT;
  return guarded(
      [&]() -> int {
        c->error.clear();
        if (state == nullptr || tensions == nullptr) {
          c->error.set("cdpr_controller_step: null state or tensions");
          return CDPR_ERROR_ARGUMENT;
        }
        if (!std::isfinite(t) || !all_finite(state, 12)) {
          c->error.set("cdpr_controller_step: the time and the state must be finite");
          return CDPR_ERROR_ARGUMENT;
        }
        cdpr::control::PlatformState& s = c->state;
        for (int i = 0; i < 6; ++i) s.pose_vector(i) = state[i];
        const cdpr::Vector3 rpy(state[3], state[4], state[5]);
        if (!(std::abs(std::cos(rpy(1))) > 1e-9)) {
          c->error.set("cdpr_controller_step: pitch at +-pi/2 (the Euler angles are singular)");
          return CDPR_ERROR_ARGUMENT;
        }
        s.pose = cdpr::model::PlatformPose::from_vector(s.pose_vector);
        const cdpr::Vector3 rpy_rate(state[9], state[10], state[11]);
        s.twist << state[6], state[7], state[8],
            cdpr::angular_velocity_from_rpy_rates(rpy) * rpy_rate;
        return c->step(t, s, tensions);
      },
      c->error.text, sizeof(c->error.text));
}

int cdpr_controller_step_state(cdpr_controller* c, double t, const cdpr_state* state,
                               double* tensions) {
  if (c == nullptr) return CDPR_ERROR_ARGUMENT;
  return guarded(
      [&]() -> int {
        c->error.clear();
        if (state == nullptr || tensions == nullptr || !std::isfinite(t)) {
          c->error.set("cdpr_controller_step_state: null state or tensions, or time not finite");
          return CDPR_ERROR_ARGUMENT;
        }
        const cdpr::control::PlatformState* s = c->from_c_state(*state);
        if (s == nullptr) return CDPR_ERROR_ARGUMENT;
        return c->step(t, *s, tensions);
      },
      c->error.text, sizeof(c->error.text));
}

int cdpr_controller_reset(cdpr_controller* c, double t0, const cdpr_state* state) {
  if (c == nullptr) return CDPR_ERROR_ARGUMENT;
  return guarded(
      [&]() -> int {
        c->error.clear();
        if (state == nullptr || !std::isfinite(t0)) {
          c->error.set("cdpr_controller_reset: null state or time not finite");
          return CDPR_ERROR_ARGUMENT;
        }
        const cdpr::control::PlatformState* s = c->from_c_state(*state);
        if (s == nullptr) return CDPR_ERROR_ARGUMENT;
        // A new controller, reset once: exactly the state simulate() starts from (a second
        // reset of the same object could keep solver warm starts from the first).
        c->controller = cdpr::io::make_controller(c->scenario, c->name);
        c->controller->reset(t0, *s, *c->reference);
        return CDPR_OK;
      },
      c->error.text, sizeof(c->error.text));
}

int cdpr_controller_cable_count(const cdpr_controller* c) {
  return c == nullptr ? 0 : c->num_cables;
}
double cdpr_controller_period(const cdpr_controller* c) {
  return c == nullptr ? 0.0 : c->controller->control_period();
}
double cdpr_controller_duration(const cdpr_controller* c) {
  return c == nullptr ? 0.0 : c->reference->duration();
}
const char* cdpr_controller_last_error(const cdpr_controller* c) {
  return c == nullptr ? "null controller" : c->error.text;
}
void cdpr_controller_destroy(cdpr_controller* c) { delete c; }

int cdpr_plant_create(const char* scenario_path, cdpr_plant** out, char* error, size_t error_size) {
  if (out != nullptr) *out = nullptr;
  return guarded(
      [&]() -> int {
        if (scenario_path == nullptr || out == nullptr)
          throw cdpr::ArgumentError("cdpr_plant_create: null argument");
        const cdpr::io::Scenario scenario = cdpr::io::load_scenario(scenario_path);
        auto p = std::make_unique<cdpr_plant>();
        p->controllers_robot = scenario.robot;
        p->config = scenario.simulation;
        const auto reference = scenario.make_reference();
        p->start = reference->sample(0.0);
        p->duration = p->config.duration < 0.0 ? reference->duration() : p->config.duration;
        // The same stages as io::run_scenario builds for `cdpr simulate`.
        if (scenario.plant) {
          p->as_built = std::make_unique<cdpr::sim::RobotAsBuilt>(*scenario.plant, scenario.robot,
                                                                  p->config.control_period);
          p->loop = p->as_built->loop();
        } else {
          p->rigid = std::make_unique<cdpr::sim::RigidPlant>(*p->controllers_robot);
          p->loop = cdpr::sim::Loop{p->rigid.get(), &p->ideal_actuator, &p->exact_sensor, 0};
        }
        p->delay.emplace(p->loop.delay_steps);
        const int m = p->loop.plant->model().num_cables();
        p->command = VectorX::Zero(m);
        p->input = VectorX::Zero(m);
        *out = p.release();
        return CDPR_OK;
      },
      error, error_size);
}

int cdpr_plant_reset(cdpr_plant* p, cdpr_state* first) {
  if (p == nullptr) return CDPR_ERROR_ARGUMENT;
  return guarded(
      [&]() -> int {
        p->error.clear();
        p->loop.plant->set_state({p->start.pose.head<3>(), p->start.rotation}, TwistVector::Zero());
        p->loop.sensor->reset(0.0, *p->loop.plant, p->measured);
        p->delay->reset(p->measured);
        p->fresh = true;
        p->was_reset = true;
        if (first != nullptr) to_c_state(p->measured, *first);
        return CDPR_OK;
      },
      p->error.text, sizeof(p->error.text));
}

int cdpr_plant_measure(cdpr_plant* p, double t, cdpr_state* out) {
  if (p == nullptr) return CDPR_ERROR_ARGUMENT;
  return guarded(
      [&]() -> int {
        p->error.clear();
        if (!p->was_reset || out == nullptr) {
          p->error.set("cdpr_plant_measure: reset the plant first, and give an output state");
          return CDPR_ERROR_ARGUMENT;
        }
        if (!p->fresh) p->loop.sensor->measure(t, *p->loop.plant, p->measured);
        p->fresh = false;
        to_c_state(p->delay->push(p->measured), *out);
        return CDPR_OK;
      },
      p->error.text, sizeof(p->error.text));
}

int cdpr_plant_advance(cdpr_plant* p, double t, const double* tensions) {
  if (p == nullptr) return CDPR_ERROR_ARGUMENT;
  return guarded(
      [&]() -> int {
        p->error.clear();
        if (!p->was_reset || tensions == nullptr) {
          p->error.set("cdpr_plant_advance: reset the plant first, and give the tensions");
          return CDPR_ERROR_ARGUMENT;
        }
        for (Eigen::Index i = 0; i < p->command.size(); ++i) p->command(i) = tensions[i];
        p->loop.actuator->apply(p->command, p->input);
        try {
          p->loop.plant->advance(t, p->config.control_period, p->config.substeps, p->input,
                                 p->config.disturbances);
        } catch (const cdpr::ArgumentError& e) {
          // A cable of zero length: the platform ran into the frame (simulate calls it diverged).
          p->error.set(e.what());
          return CDPR_ERROR_NUMERICAL;
        }
        if (!p->loop.plant->state_is_finite()) {
          p->error.set("cdpr_plant_advance: the plant state is not finite");
          return CDPR_ERROR_NUMERICAL;
        }
        return CDPR_OK;
      },
      p->error.text, sizeof(p->error.text));
}

int cdpr_plant_true_state(const cdpr_plant* p, double pose[6], double twist[6]) {
  if (p == nullptr) return CDPR_ERROR_ARGUMENT;
  return guarded(
      [&]() -> int {
        const PoseVector x = p->loop.plant->pose().to_vector();
        const TwistVector& v = p->loop.plant->twist();
        for (int i = 0; i < 6; ++i) {
          if (pose != nullptr) pose[i] = x(i);
          if (twist != nullptr) twist[i] = v(i);
        }
        return CDPR_OK;
      },
      nullptr, 0);
}

int cdpr_plant_cable_count(const cdpr_plant* p) {
  return p == nullptr ? 0 : static_cast<int>(p->command.size());
}
double cdpr_plant_period(const cdpr_plant* p) {
  return p == nullptr ? 0.0 : p->config.control_period;
}
double cdpr_plant_duration(const cdpr_plant* p) { return p == nullptr ? 0.0 : p->duration; }
const char* cdpr_plant_last_error(const cdpr_plant* p) {
  return p == nullptr ? "null plant" : p->error.text;
}
void cdpr_plant_destroy(cdpr_plant* p) { delete p; }

int cdpr_robot_load(const char* robot_path, cdpr_robot** out, char* error, size_t error_size) {
  if (out != nullptr) *out = nullptr;
  return guarded(
      [&]() -> int {
        if (robot_path == nullptr || out == nullptr)
          throw cdpr::ArgumentError("cdpr_robot_load: null argument");
        *out = new cdpr_robot(cdpr::io::load_robot(robot_path));
        return CDPR_OK;
      },
      error, error_size);
}

int cdpr_robot_cable_count(const cdpr_robot* r) { return r == nullptr ? 0 : r->model.num_cables(); }

int cdpr_robot_static_tensions(cdpr_robot* r, const double pose[6], double* tensions) {
  if (r == nullptr) return CDPR_ERROR_ARGUMENT;
  return guarded(
      [&]() -> int {
        r->error.clear();
        if (pose == nullptr || tensions == nullptr || !all_finite(pose, 6)) {
          r->error.set("cdpr_robot_static_tensions: null or non-finite pose, or null tensions");
          return CDPR_ERROR_ARGUMENT;
        }
        PoseVector x;
        for (int i = 0; i < 6; ++i) x(i) = pose[i];
        const cdpr::model::PlatformPose platform = cdpr::model::PlatformPose::from_vector(x);
        try {
          cdpr::model::compute_cable_state(r->model, platform, r->cables);
        } catch (const cdpr::ArgumentError&) {
          r->error.set("cdpr_robot_static_tensions: a cable has zero length at this pose");
          return CDPR_ERROR_ARGUMENT;
        }
        cdpr::model::compute_mass_and_gravity(r->model, platform, r->dynamics);
        const cdpr::tension::TensionResult result =
            r->distributor.solve(r->cables.wrench_matrix, -r->dynamics.gravity_wrench, r->tensions);
        for (int i = 0; i < r->model.num_cables(); ++i) tensions[i] = r->tensions(i);
        if (result.kind != cdpr::tension::TensionCase::exact) {
          r->error.set("cdpr_robot_static_tensions: no tensions within the limits hold this pose");
          return CDPR_ERROR_NUMERICAL;
        }
        return CDPR_OK;
      },
      r->error.text, sizeof(r->error.text));
}

int cdpr_robot_forward_kinematics(cdpr_robot* r, const double* lengths, const double guess[6],
                                  double pose[6], double* max_residual, double covariance[36]) {
  if (r == nullptr) return CDPR_ERROR_ARGUMENT;
  return guarded(
      [&]() -> int {
        r->error.clear();
        const int m = r->model.num_cables();
        if (lengths == nullptr || pose == nullptr || !all_finite(lengths, m) ||
            (guess != nullptr && !all_finite(guess, 6))) {
          r->error.set("cdpr_robot_forward_kinematics: null or non-finite lengths, guess or pose");
          return CDPR_ERROR_ARGUMENT;
        }
        for (int i = 0; i < m; ++i) r->measured_lengths(i) = lengths[i];
        cdpr::model::PlatformPose start;
        if (guess != nullptr) {
          PoseVector x;
          for (int i = 0; i < 6; ++i) x(i) = guess[i];
          start = cdpr::model::PlatformPose::from_vector(x);
        } else {
          start = r->forward_kinematics.default_guess(r->measured_lengths);
        }
        const cdpr::model::ForwardKinematicsResult& result =
            r->forward_kinematics.solve(r->measured_lengths, start);
        for (int i = 0; i < 6; ++i) pose[i] = result.pose_vector(i);
        if (max_residual != nullptr) *max_residual = result.max_residual;
        if (covariance != nullptr)
          for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j) covariance[6 * i + j] = result.covariance(i, j);
        if (result.status != cdpr::model::ForwardKinematicsStatus::converged) {
          r->error.set(result.status == cdpr::model::ForwardKinematicsStatus::ill_conditioned
                           ? "cdpr_robot_forward_kinematics: the lengths do not determine the "
                             "pose there (ill-conditioned)"
                           : "cdpr_robot_forward_kinematics: did not converge");
          return CDPR_ERROR_NUMERICAL;
        }
        return CDPR_OK;
      },
      r->error.text, sizeof(r->error.text));
}

const char* cdpr_robot_last_error(const cdpr_robot* r) {
  return r == nullptr ? "null robot" : r->error.text;
}
void cdpr_robot_destroy(cdpr_robot* r) { delete r; }

}  // extern "C"
