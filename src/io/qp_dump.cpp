#include "cdpr/io/qp_dump.hpp"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>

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

void QpDumpWriter::write(double t, const qp::Problem& p, const qp::Result& r) {
  const Eigen::Index n = p.num_variables(), mr = p.num_rows(), me = p.num_equalities();
  const Eigen::Index m = mr + me;
  buffer_.clear();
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

}  // namespace cdpr::io
