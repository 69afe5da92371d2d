#pragma once
//! The closed loop of the paper's disturbance scenario (sim/paper_setup.hpp) and what the PID+
//! and SMC tests check of it: the tension limits hold, the error stays small, and the gust at
//! t = 2 s shows in the error and is rejected by the end of the hold. In a short-loop build
//! (support/short_loops.hpp) the run ends at 2.6 s, after the gust, and the end is not checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "cdpr/sim/record.hpp"
#include "cdpr/sim/simulation.hpp"
#include "sim/paper_setup.hpp"
#include "support/short_loops.hpp"

namespace cdpr::test {

struct PaperGustRun {
  sim::SimulationResult result;
  sim::Metrics metrics;
  double before = 0.0;  //!< largest e_trans (m) over 1.5–2.0 s, just before the gust
  double peak = 0.0;    //!< largest e_trans (m) over 2.0–2.6 s, the gust and its recovery
  double last = 0.0;    //!< e_trans (m) at the end of the hold
};

//! Runs `controller` on the paper scenario and checks the response; `label` names it in failures
//! and in the one line of metrics it prints.
inline PaperGustRun expect_tracks_and_rejects_the_paper_gust(const model::RobotModel& model,
                                                             control::Controller& controller,
                                                             const std::string& label) {
  SCOPED_TRACE(label);
  const trajectory::LineTrajectory reference(paper_trajectory());
  sim::SimulationConfig config = paper_simulation();
  if (kShortLoops) config.duration = 2.6;
  PaperGustRun run;
  run.result = sim::simulate(model, reference, controller, config);
  EXPECT_EQ(run.result.status, sim::SimulationStatus::completed) << run.result.message;
  const sim::Record& r = run.result.record;
  if (r.error_translation.size() < 2600) {
    ADD_FAILURE() << "the run stopped at " << run.result.stop_time << " s, before 2.6 s";
    return run;
  }
  run.metrics = sim::compute_metrics(r, config.control_period);
  const auto at = [&](double t) {
    return static_cast<std::ptrdiff_t>(std::llround(t / config.control_period));
  };
  const auto e = r.error_translation.begin();
  run.before = *std::max_element(e + at(1.5), e + at(2.0));
  run.peak = *std::max_element(e + at(2.0), e + at(2.6));
  run.last = r.error_translation.back();

  const sim::Metrics& m = run.metrics;
  EXPECT_GE(m.min_tension, 100.0);
  EXPECT_LE(m.max_tension, 14000.0);
  EXPECT_LT(m.max_translation_error, 5e-3);
  EXPECT_GT(run.peak, 2.0 * run.before);  // the gust is visible...
  if (!kShortLoops) {
    EXPECT_LT(run.last, 0.2 * run.peak);  // ...and rejected
  }
  EXPECT_LT(m.max_rotation_error, 5e-3);
  std::cout << label << " metrics: max_e " << m.max_translation_error << " rms_e "
            << m.rms_translation_error << " max_rot " << m.max_rotation_error << " rms_rot "
            << m.rms_rotation_error << " max_tau " << m.max_tension << " min_tau " << m.min_tension
            << " max_rate " << m.max_tension_rate << " max_rms_rate " << m.max_rms_tension_rate
            << " energy " << m.energy << " time_us median " << m.control_time_us.median << " p99 "
            << m.control_time_us.p99 << " max " << m.control_time_us.max << " | before "
            << run.before << " peak " << run.peak << " last " << run.last << " duration "
            << run.result.stop_time << "\n";
  return run;
}

}  // namespace cdpr::test
