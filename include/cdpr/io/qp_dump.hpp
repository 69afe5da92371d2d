#pragma once
//! The contract's QP dump (JSON Lines): one canonical problem per MPC step,
//!   minimise ½ uᵀHu + gᵀu  s.t.  lb ≤ u ≤ ub,  lA ≤ A u ≤ uA
//! (equalities, if any, become rows with lA = uA; absent bounds are written as ±1e30).
#include <cstdio>
#include <functional>
#include <string>

#include "cdpr/io/study.hpp"
#include "cdpr/qp/problem.hpp"
#include "cdpr/qp/result.hpp"
#include "cdpr/sim/tick_observer.hpp"

namespace cdpr::io {

//! One dump line (with its '\n') for a problem and the solver's answer, appended to `out`.
void append_qp_dump_line(std::string& out, double t, const qp::Problem& problem,
                         const qp::Result& result);

class QpDumpWriter {
 public:
  //! Opens PATH.tmp-PID; close() renames it to PATH. Throws cdpr::Error on I/O failure.
  explicit QpDumpWriter(std::string path);
  ~QpDumpWriter();  //!< removes the temporary file unless close() succeeded
  QpDumpWriter(const QpDumpWriter&) = delete;
  QpDumpWriter& operator=(const QpDumpWriter&) = delete;

  void write(double t, const qp::Problem& problem, const qp::Result& result);
  void close();
  int lines() const { return lines_; }

 private:
  std::string path_, tmp_path_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  int lines_ = 0;
};

//! Writes the QP of every tick in [from, to] (s) of a controller that solves one (the MPC).
class QpDumpObserver final : public sim::TickObserver {
 public:
  QpDumpObserver(QpDumpWriter& writer, double from, double to)
      : writer_(writer), from_(from), to_(to) {}
  void on_tick(const sim::Tick& tick) override;

 private:
  QpDumpWriter& writer_;
  double from_, to_;
};

//! What `cdpr simulate --dump-qp FILE --dump-from T0 --dump-to T1` asks for.
struct QpDumpRequest {
  std::string path;
  double from = -1e300, to = 1e300;  //!< s, the window of steps dumped
};

//! run_scenario() plus the QP dump of its steps in [from, to], such that the run's timing
//! (control_time_us, the dump's solve_time_us) is that of a run without the dump.
//!
//! Why two passes: a dump line of the paper's MPC is ~650 kB. Formatting and writing it between
//! two steps, even on another thread, made the next controller step 1.3–1.6× slower (the loop's
//! caches and branch predictors displaced, fresh page-cache pages, the loop descheduled while it
//! waits for the writer; docs/performance.md), and keeping the lines for after the loop needs
//! ~4 GB for the paper's 6 s run. So the run is made once as usual, without any dump work (it
//! returns exactly what run_scenario returns), then replayed — the loop is deterministic: the
//! same scenario, seed and controller give the same tensions bit for bit — with the dump
//! observer, only up to `to`. Each dumped line carries the solve time of the first pass. The
//! replay checks every tension against the first pass and throws cdpr::Error if one differs.
//! `on_dump_progress` sees the replay's progress. The writer opens the file first, so a bad path
//! fails before anything runs; the file is complete (renamed into place) when this returns.
RunOutput run_scenario_with_qp_dump(
    const Scenario& scenario, const std::string& controller, const QpDumpRequest& dump,
    const RunOptions& options = {},
    const std::function<void(const sim::SimulationProgress&)>& on_dump_progress = {});

}  // namespace cdpr::io
