// The lower tension limits of an imported CASPR model: CASPR's models often give force_min 0,
// which cdpr reads as τmin = 0 — legal, but the min-norm static tensions then put cables at
// exactly 0 N, and an elastic plant starts slack (issue: PID+ and SMC diverge).
#include <algorithm>
#include <cmath>

#include "cdpr/core/error.hpp"
#include "cdpr/io/caspr_import.hpp"

namespace cdpr::io {

std::vector<std::string> caspr_import_warnings(const CasprModel& model,
                                               const std::string& cables_file) {
  std::vector<std::string> out;
  std::size_t unloaded = 0;
  double lowest = 0.0;
  for (const model::CableDescription& c : model.robot.cables)
    if (c.tension_min <= 0.0) {
      lowest = unloaded == 0 ? c.tension_min : std::min(lowest, c.tension_min);
      ++unloaded;
    }
  if (unloaded > 0)
    out.push_back(cables_file + ": cable set \"" + model.cable_set +
                  "\": force_min: " + format_number(lowest) + " N for " + std::to_string(unloaded) +
                  " of " + std::to_string(model.robot.cables.size()) +
                  " cables becomes tension.min: static tensions then put cables at exactly " +
                  format_number(lowest) +
                  " N and an elastic plant (plant.cables) starts slack (did you mean a positive "
                  "minimum? cdpr import caspr --tension-min VALUE)");
  return out;
}

void set_tension_min(CasprModel& model, double tension_min) {
  double smallest_max = INFINITY;
  for (const model::CableDescription& c : model.robot.cables)
    smallest_max = std::min(smallest_max, c.tension_max);
  if (!std::isfinite(tension_min) || tension_min < 0.0 || !(tension_min < smallest_max))
    throw InputError("--tension-min", format_number(tension_min),
                     "a number >= 0 below every cable's force_max (smallest " +
                         format_number(smallest_max) + " N)");
  for (model::CableDescription& c : model.robot.cables) c.tension_min = tension_min;
}

}  // namespace cdpr::io
