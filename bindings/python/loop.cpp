// The pieces of the closed loop a user steps in their own Python loop: the measured state, the
// reference trajectory, the controllers and the plant (the robot as built, when the scenario
// has one). Stepping them as docs/python.md shows reproduces simulate() exactly.
#include <pybind11/stl.h>

#include <optional>

#include "bindings.hpp"
#include "cdpr/sim/delay_line.hpp"
#include "cdpr/sim/rigid_plant.hpp"
#include "cdpr/sim/robot_as_built.hpp"
#include "cdpr/trajectory/line_trajectory.hpp"
#include "convert.hpp"

namespace cdpr::python {

namespace {

struct Trajectory {
  std::shared_ptr<const trajectory::Trajectory> line;  //!< the scenario's reference (any form)
};

//! A controller with its output buffers, so step() allocates nothing in C++.
struct Controller {
  std::shared_ptr<control::Controller> impl;
  int num_cables = 0;
  VectorX tensions;
  control::ControlDiagnostics diagnostics;
  bool was_reset = false;
};

//! The plant, actuator, sensor and delay of one loop, as simulate() builds them.
class Plant {
 public:
  explicit Plant(const io::Scenario& scenario)
      : controllers_robot_(scenario.robot),
        config_(scenario.simulation),
        start_(scenario.make_reference()->sample(0.0)) {
    if (scenario.plant) {
      as_built_ = std::make_unique<sim::RobotAsBuilt>(*scenario.plant, scenario.robot,
                                                      config_.control_period);
      loop_ = as_built_->loop();
    } else {
      rigid_ = std::make_unique<sim::RigidPlant>(*controllers_robot_);
      loop_ = sim::Loop{rigid_.get(), &ideal_actuator_, &exact_sensor_, 0};
    }
    delay_.emplace(loop_.delay_steps);
    input_ = VectorX::Zero(loop_.plant->model().num_cables());
  }

  //! At rest at the trajectory's start (as simulate() starts); returns the first measurement.
  control::PlatformState reset() {
    loop_.plant->set_state({start_.pose.head<3>(), start_.rotation}, TwistVector::Zero());
    loop_.sensor->reset(0.0, *loop_.plant, measured_);
    delay_->reset(measured_);
    fresh_ = true;
    was_reset_ = true;
    return measured_;
  }

  //! What the controller gets at tick t: a new measurement (the first tick reuses reset()'s)
  //! through the delay line.
  control::PlatformState measure(double t) {
    require_reset();
    if (!fresh_) loop_.sensor->measure(t, *loop_.plant, measured_);
    fresh_ = false;
    return delay_->push(measured_);
  }

  void advance(double t, const VectorX& command) {
    require_reset();
    loop_.actuator->apply(command, input_);
    loop_.plant->advance(t, config_.control_period, config_.substeps, input_, config_.disturbances);
  }

  const sim::Plant& plant() const { return *loop_.plant; }
  int num_cables() const { return loop_.plant->model().num_cables(); }
  double control_period() const { return config_.control_period; }
  int substeps() const {
    return loop_.plant->substeps_for(config_.control_period, config_.substeps);
  }

 private:
  void require_reset() const {
    if (!was_reset_) throw py::value_error("Plant: call reset() before measure() or advance()");
  }

  std::shared_ptr<const model::RobotModel> controllers_robot_;
  sim::SimulationConfig config_;
  trajectory::TrajectorySample start_;
  std::unique_ptr<sim::RobotAsBuilt> as_built_;
  std::unique_ptr<sim::RigidPlant> rigid_;
  sim::IdealActuator ideal_actuator_;
  sim::ExactSensor exact_sensor_;
  sim::Loop loop_;
  std::optional<sim::DelayLine> delay_;
  control::PlatformState measured_;
  VectorX input_;
  bool fresh_ = false, was_reset_ = false;
};

control::PlatformState make_state(const py::handle& pose, const py::handle& twist) {
  return control::make_state(model::PlatformPose::from_vector(to_pose(pose)), to_twist(twist));
}

py::dict diagnostics_dict(const control::ControlDiagnostics& d) {
  py::dict out;
  out["tension_case"] = std::string(tension::to_string(d.tension_case));
  out["wrench_error"] = d.wrench_error_norm;
  out["qp_status"] = std::string(qp::to_string(d.qp_status));
  out["qp_iterations"] = d.qp_iterations;
  out["kkt_residual"] = d.kkt_residual;
  out["clipped"] = d.clipped;
  return out;
}

}  // namespace

void bind_loop(py::module_& m) {
  py::class_<control::PlatformState>(
      m, "State",
      "A measured platform state: pose [x y z roll pitch yaw] (m, rad), twist [ṗ; ω] (m/s, rad/s).")
      .def(py::init([](const py::handle& pose, const py::handle& twist) {
             return make_state(pose, twist);
           }),
           py::arg("pose"), py::arg("twist") = py::make_tuple(0, 0, 0, 0, 0, 0))
      .def_property_readonly(
          "pose", [](const control::PlatformState& s) { return to_numpy(s.pose_vector); })
      .def_property_readonly("twist",
                             [](const control::PlatformState& s) { return to_numpy(s.twist); })
      .def_property_readonly(
          "cable_length_changes",
          [](const control::PlatformState& s) { return to_numpy(s.cable_length_changes); },
          "winch encoders: paid-out length change since the start, m (empty without winches)")
      .def_property_readonly(
          "cable_length_change_rates",
          [](const control::PlatformState& s) { return to_numpy(s.cable_length_change_rates); },
          "their rates, m/s (empty without winches)");

  py::class_<Trajectory>(m, "Trajectory", "The scenario's reference: a jerk-limited line.")
      .def_property_readonly(
          "duration", [](const Trajectory& r) { return r.line->duration(); },
          "s, motion + hold (sample() holds the goal after it)")
      .def(
          "sample",
          [](const Trajectory& r, const py::handle& t) {
            const trajectory::TrajectorySample s = r.line->sample(to_finite(t, "t"));
            py::dict out;
            out["pose"] = to_numpy(s.pose);
            out["velocity"] = to_numpy(s.velocity);
            out["acceleration"] = to_numpy(s.acceleration);
            return out;
          },
          py::arg("t"), "pose (m, rad), velocity [ṗ; ω] and acceleration at time t (s).");
  m.def(
      "make_trajectory", [](const Scenario& s) { return Trajectory{s.data->make_reference()}; },
      py::arg("scenario"), "The scenario's reference trajectory (as it is now).");

  py::class_<Controller>(m, "Controller",
                         "A controller (pid_plus, smc or mpc) on the scenario's robot model.")
      .def_property_readonly("name",
                             [](const Controller& c) { return std::string(c.impl->name()); })
      .def_property_readonly(
          "control_period", [](const Controller& c) { return c.impl->control_period(); }, "T, s")
      .def(
          "reset",
          [](Controller& c, const py::handle& t0, const control::PlatformState& state,
             const Trajectory& reference) {
            const double t = to_finite(t0, "t0");
            c.impl->reset(t, state, *reference.line);
            c.was_reset = true;
          },
          py::arg("t0"), py::arg("state"), py::arg("reference"),
          "Once before the loop, at time t0 (s) with the first measured state.")
      .def(
          "step",
          [](Controller& c, const py::handle& t, const control::PlatformState& state,
             const Trajectory& reference) {
            if (!c.was_reset) throw py::value_error("Controller: call reset() before step()");
            const double time = to_finite(t, "t");
            c.diagnostics = control::ControlDiagnostics{};
            c.impl->step(time, state, *reference.line, c.tensions, c.diagnostics);
            return to_numpy(c.tensions);
          },
          py::arg("t"), py::arg("state"), py::arg("reference"),
          "Tensions (N, shape (m,)) to hold over [t, t + T).")
      .def_property_readonly(
          "diagnostics", [](const Controller& c) { return diagnostics_dict(c.diagnostics); },
          "what the last step did (the diagnostics columns of timeseries.csv)");
  m.def(
      "make_controller",
      [](const Scenario& s, const std::string& name) {
        Controller c;
        c.impl = io::make_controller(*s.data, name);
        c.num_cables = s.data->robot->num_cables();
        c.tensions = VectorX::Zero(c.num_cables);
        return c;
      },
      py::arg("scenario"), py::arg("name"),
      "Builds the named controller from the scenario. Raises InputError when it is not "
      "configured.");

  py::class_<Plant>(m, "Plant",
                    "The robot the controller drives: the ideal rigid robot, or the scenario's\n"
                    "robot as built (actuators, sensing and delay included).")
      .def("reset", &Plant::reset,
           "At rest at the trajectory's start; returns the first measured state.")
      .def(
          "measure", [](Plant& p, const py::handle& t) { return p.measure(to_finite(t, "t")); },
          py::arg("t"), "The state the controller gets at tick time t (s); call once per tick.")
      .def(
          "advance",
          [](Plant& p, const py::handle& t, const py::handle& tensions) {
            const double time = to_finite(t, "t");
            const VectorX command = to_vector(tensions, p.num_cables(), "tensions");
            p.advance(time, command);
          },
          py::arg("t"), py::arg("tensions"), "Holds the tension command (N) over [t, t + T).")
      .def_property_readonly(
          "pose", [](const Plant& p) { return to_numpy(p.plant().pose().to_vector()); },
          "true pose [x y z roll pitch yaw], m and rad")
      .def_property_readonly(
          "twist", [](const Plant& p) { return to_numpy(p.plant().twist()); },
          "true twist [ṗ; ω], m/s and rad/s")
      .def_property_readonly(
          "cable_tensions", [](const Plant& p) { return to_numpy(p.plant().cable_tensions()); },
          "tensions at the platform, N (elastic cables only, else empty)")
      .def_property_readonly("control_period", &Plant::control_period, "T, s")
      .def_property_readonly("substeps", &Plant::substeps, "integration steps per control period");
  m.def(
      "make_plant", [](const Scenario& s) { return std::make_unique<Plant>(*s.data); },
      py::arg("scenario"),
      "The plant of the scenario's loop (what simulate() runs the controller on).");
}

}  // namespace cdpr::python
