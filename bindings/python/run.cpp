// simulate(): io::run_scenario, exactly what `cdpr simulate` runs, without the GIL (a thread pool
// of runs uses every core) and stoppable by Ctrl-C.
#include <pybind11/stl.h>

#include <chrono>

#include "bindings.hpp"
#include "cdpr/io/preflight_policy.hpp"
#include "cdpr/io/results.hpp"
#include "cdpr/io/study.hpp"

namespace cdpr::python {

namespace {

//! Thrown out of the loop when Python has a pending signal (its exception is already set).
struct Interrupted {};

//! Every 20 ms of wall time, takes the GIL and lets Python run its signal handlers: Ctrl-C
//! (KeyboardInterrupt) unwinds the run. Asked at every tick and, inside a long control period
//! (millions of sub-steps), by the plant every sim::kSubstepsPerPoll sub-steps: one clock read
//! per poll. Only the main thread sees signals; elsewhere this is a cheap no-op check.
class SignalObserver final : public sim::TickObserver, public sim::SubstepPoll {
 public:
  void on_tick(const sim::Tick&) override { check(); }
  void poll() override { check(); }

 private:
  using Clock = std::chrono::steady_clock;

  void check() {
    const Clock::time_point now = Clock::now();
    if (now < next_check_) return;
    next_check_ = now + std::chrono::milliseconds(20);
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw Interrupted{};
  }

  Clock::time_point next_check_ = Clock::now() + std::chrono::milliseconds(20);
};

}  // namespace

void bind_run(py::module_& m) {
  m.def(
      "run_scenario",
      [](const Scenario& s, const std::string& controller) {
        const io::Scenario scenario = *s.data;  // edits from another thread cannot race the run
        std::string metrics, timeseries;
        try {
          py::gil_scoped_release release;
          SignalObserver signals;
          io::RunOptions options;
          options.observers.push_back(&signals);
          options.substep_poll = &signals;
          const io::RunOutput run = io::run_scenario(scenario, controller, options);
          metrics = io::metrics_json(run.metrics, run.result, run.controller);
          timeseries = io::timeseries_csv(run.result.record);
        } catch (const Interrupted&) {
          throw py::error_already_set();
        }
        return py::make_tuple(metrics, timeseries);
      },
      py::arg("scenario"), py::arg("controller"),
      "Runs the scenario with the named controller; returns the texts of metrics.json and\n"
      "timeseries.csv (cdpr.simulate() turns them into a Run).");
  m.def(
      "preflight",
      [](const Scenario& s) {
        io::PreflightDecision decision;
        {
          py::gil_scoped_release release;
          decision = io::preflight_scenario(*s.data);
        }
        py::dict out;
        out["refused"] = decision.refused;
        out["refusal"] = decision.refusal;
        out["warnings"] = decision.warnings;
        out["summary"] = decision.report.summary();
        return out;
      },
      py::arg("scenario"),
      "The pre-flight check every entry point runs (io::preflight_scenario): a dict with refused\n"
      "(bool), refusal and warnings (lines 'pre-flight: ...' without the file name) and summary.");
  m.def(
      "controller_names",
      [] {
        std::vector<std::string> names;
        for (const io::ControllerEntry& e : io::controller_registry()) names.emplace_back(e.name);
        return names;
      },
      "Every controller cdpr knows, in the paper's order.");
}

}  // namespace cdpr::python
