#pragma once
//! The contract's QP dump (JSON Lines): one canonical problem per MPC step,
//!   minimise ½ uᵀHu + gᵀu  s.t.  lb ≤ u ≤ ub,  lA ≤ A u ≤ uA
//! (equalities, if any, become rows with lA = uA; absent bounds are written as ±1e30).
#include <cstdio>
#include <string>

#include "cdpr/qp/problem.hpp"
#include "cdpr/qp/result.hpp"
#include "cdpr/sim/tick_observer.hpp"

namespace cdpr::io {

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

}  // namespace cdpr::io
