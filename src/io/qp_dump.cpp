#include "cdpr/io/qp_dump.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <vector>

#include "cdpr/core/error.hpp"

namespace cdpr::io {
namespace {

constexpr double kDumpInfinity = 1e30;

void put(std::string& out, double v) {
  if (!std::isfinite(v) || std::abs(v) >= qp::kInfinity) v = v > 0 ? kDumpInfinity : -kDumpInfinity;
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

template <class F>
void put_array(std::string& out, const char* key, Eigen::Index count, F&& value) {
  out += '"';
  out += key;
  out += "\":[";
  for (Eigen::Index i = 0; i < count; ++i) {
    if (i) out += ',';
    put(out, value(i));
  }
  out += "],";
}

}  // namespace

QpDumpWriter::QpDumpWriter(std::string path) : path_(std::move(path)) {
  tmp_path_ = path_ + ".tmp-" + std::to_string(::getpid());
  file_ = std::fopen(tmp_path_.c_str(), "wb");
  if (file_ == nullptr) throw Error(path_ + ": cannot open the QP dump for writing");
}

QpDumpWriter::~QpDumpWriter() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(tmp_path_.c_str());
  }
}

void append_qp_dump_line(std::string& buffer_, double t, const qp::Problem& p,
                         const qp::Result& r) {
  const Eigen::Index n = p.num_variables(), mr = p.num_rows(), me = p.num_equalities();
  const Eigen::Index m = mr + me;
  buffer_ += "{\"t\":";
  put(buffer_, t);
  buffer_ += ",\"n\":" + std::to_string(n) + ",\"m\":" + std::to_string(m) + ",";
  put_array(buffer_, "H", n * n, [&](Eigen::Index k) { return p.H(k / n, k % n); });
  put_array(buffer_, "g", n, [&](Eigen::Index i) { return p.g[i]; });
  put_array(buffer_, "lb", n, [&](Eigen::Index i) { return p.lb[i]; });
  put_array(buffer_, "ub", n, [&](Eigen::Index i) { return p.ub[i]; });
  put_array(buffer_, "A", m * n, [&](Eigen::Index k) {
    const Eigen::Index row = k / n, col = k % n;
    return row < mr ? p.A(row, col) : p.Aeq(row - mr, col);
  });
  put_array(buffer_, "lA", m, [&](Eigen::Index i) { return i < mr ? p.lA[i] : p.beq[i - mr]; });
  put_array(buffer_, "uA", m, [&](Eigen::Index i) { return i < mr ? p.uA[i] : p.beq[i - mr]; });
  put_array(buffer_, "x", r.x.size(), [&](Eigen::Index i) { return r.x[i]; });
  buffer_ += "\"status\":\"";
  buffer_ += qp::to_string(r.status);
  buffer_ += "\",\"iterations\":" + std::to_string(r.iterations) + ",\"solve_time_us\":";
  put(buffer_, r.solve_time_us);
  buffer_ += "}\n";
}

void QpDumpWriter::write(double t, const qp::Problem& p, const qp::Result& r) {
  buffer_.clear();
  append_qp_dump_line(buffer_, t, p, r);
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    throw Error(path_ + ": write failed");
  ++lines_;
}

void QpDumpWriter::close() {
  if (file_ == nullptr) return;
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  std::error_code ec;
  if (ok) std::filesystem::rename(tmp_path_, path_, ec);
  if (!ok || ec) {
    std::remove(tmp_path_.c_str());
    throw Error(path_ + ": cannot finish the QP dump");
  }
}

void QpDumpObserver::on_tick(const sim::Tick& tick) {
  const qp::Problem* problem = tick.controller->last_qp_problem();
  const qp::Result* result = tick.controller->last_qp_result();
  if (problem == nullptr || result == nullptr) return;
  if (tick.time >= from_ - 1e-12 && tick.time <= to_ + 1e-12)
    writer_.write(tick.time, *problem, *result);
}

namespace {

//! First pass: the solve time of every step, by tick index (reads one number per tick).
class SolveTimeRecorder final : public sim::TickObserver {
 public:
  explicit SolveTimeRecorder(std::size_t expected) { solve_time_us.reserve(expected); }
  void on_tick(const sim::Tick& tick) override {
    const qp::Result* result = tick.controller->last_qp_result();
    solve_time_us.push_back(result != nullptr ? result->solve_time_us : 0.0);
  }
  std::vector<double> solve_time_us;
};

//! Second pass: checks that the replay applies the first pass's tensions, and dumps the window
//! with the first pass's solve times.
class ReplayDumpObserver final : public sim::TickObserver {
 public:
  ReplayDumpObserver(QpDumpWriter& writer, const QpDumpRequest& request, const sim::Record& timed,
                     const std::vector<double>& solve_time_us)
      : writer_(writer), request_(request), timed_(timed), solve_time_us_(solve_time_us) {}

  void on_tick(const sim::Tick& tick) override {
    const auto k = static_cast<std::size_t>(tick.index);
    if (k >= timed_.size() || *tick.command != timed_.tensions[k])
      throw Error(request_.path + ": the QP dump's replay of the run differs from the run at t = " +
                  format_number(tick.time) +
                  " s (the controller is not deterministic); the dump was not written");
    const qp::Problem* problem = tick.controller->last_qp_problem();
    const qp::Result* result = tick.controller->last_qp_result();
    if (problem == nullptr || result == nullptr) return;
    if (tick.time < request_.from - 1e-12 || tick.time > request_.to + 1e-12) return;
    result_ = *result;
    if (k < solve_time_us_.size()) result_.solve_time_us = solve_time_us_[k];
    writer_.write(tick.time, *problem, result_);
  }

 private:
  QpDumpWriter& writer_;
  const QpDumpRequest& request_;
  const sim::Record& timed_;
  const std::vector<double>& solve_time_us_;
  qp::Result result_;
};

}  // namespace

RunOutput run_scenario_with_qp_dump(
    const Scenario& scenario, const std::string& controller, const QpDumpRequest& dump,
    const RunOptions& options,
    const std::function<void(const sim::SimulationProgress&)>& on_dump_progress) {
  QpDumpWriter writer(dump.path);  // a bad path fails before anything runs
  const sim::SimulationConfig& config = scenario.simulation;
  const double duration =
      config.duration < 0.0 ? scenario.make_reference()->duration() : config.duration;
  SolveTimeRecorder solve_times(
      static_cast<std::size_t>(std::llround(duration / config.control_period)) + 1);
  RunOptions timed_options = options;
  timed_options.observers.push_back(&solve_times);
  RunOutput run = run_scenario(scenario, controller, timed_options);

  // The replay stops after the window: nothing later is dumped.
  Scenario replay = scenario;
  if (dump.to < duration) replay.simulation.duration = std::max(dump.to, 0.0);
  ReplayDumpObserver dumper(writer, dump, run.result.record, solve_times.solve_time_us);
  RunOptions replay_options;
  replay_options.on_progress = on_dump_progress;
  replay_options.observers.push_back(&dumper);
  (void)run_scenario(replay, controller, replay_options);
  writer.close();
  return run;
}

}  // namespace cdpr::io
