// cdpr.catenary: one sagging cable (model::solve_catenary), so a user can check the plant's cable
// model by hand. The bindings only check and convert.
#include "cdpr/model/catenary.hpp"

#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "convert.hpp"

namespace cdpr::python {

void bind_catenary(py::module_& m) {
  m.def(
      "catenary",
      [](const py::handle& anchor, const py::handle& attachment, double unstrained_length,
         double mass_per_length, double stiffness, double gravity) {
        const VectorX a = to_vector(anchor, 3, "anchor");
        const VectorX b = to_vector(attachment, 3, "attachment");
        if (!(gravity >= 0.0) || !std::isfinite(gravity))
          throw py::value_error("gravity must be finite and >= 0 (m/s^2)");
        if (!(stiffness > 0.0))
          throw py::value_error("stiffness must be > 0 (EA, N; inf: inextensible)");
        if (!(mass_per_length >= 0.0) || !std::isfinite(mass_per_length))
          throw py::value_error("mass_per_length must be finite and >= 0 (kg/m)");
        const model::CatenaryCable cable{mass_per_length * gravity, stiffness};
        const model::CatenarySolution s =
            model::solve_catenary(a, b, unstrained_length, cable);  // ArgumentError: ValueError
        if (s.status == model::CatenaryStatus::too_short)
          throw py::value_error(
              "an inextensible cable shorter than its chord has no shape (unstrained_length < "
              "|attachment - anchor|)");
        py::dict out;
        out["force_on_attachment"] = to_numpy(s.force_on_attachment);
        out["force_on_anchor"] = to_numpy(s.force_on_anchor);
        out["tension_attachment"] = s.tension_attachment;
        out["tension_anchor"] = s.tension_anchor;
        out["sag"] = model::catenary_sag(a, b, unstrained_length, cable, s.forces);
        out["horizontal_force"] = s.forces.horizontal;
        out["status"] = std::string(model::to_string(s.status));
        out["iterations"] = s.iterations;
        return out;
      },
      py::arg("anchor"), py::arg("attachment"), py::arg("unstrained_length"),
      py::arg("mass_per_length"), py::arg("stiffness"), py::arg("gravity") = 9.81,
      "One sagging cable, Irvine's elastic catenary from anchor to attachment (m, world frame, "
      "z up): unstrained_length (m), mass_per_length (kg/m), stiffness EA (N; inf: "
      "inextensible), gravity (m/s^2). Returns force_on_attachment, force_on_anchor (N, what "
      "the cable pulls each end with), tension_attachment, tension_anchor (N), sag (m, the "
      "largest distance from the chord), horizontal_force (N), status, iterations.");
}

}  // namespace cdpr::python
