#include "cdpr/campaign/results_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cdpr/core/error.hpp"
#include "cdpr/io/campaign_file.hpp"
#include "cdpr/io/csv.hpp"

namespace cdpr::campaign {
namespace fs = std::filesystem;

namespace {

constexpr const char* kTimingHeader = "run,wall_seconds,cpu_seconds,worker";

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_all(int fd, const std::string& text, const std::string& path) {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(path + ": write failed (" + std::strerror(errno) + ")");
    }
    written += static_cast<std::size_t>(n);
  }
}

int open_append(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path.string() + ": cannot open (" + std::strerror(errno) + ")");
  return fd;
}

// Keeps the complete lines of timing.csv (it has no run check: a repeated run after a torn
// runs.csv line just shows twice there, as it did run twice).
std::size_t complete_lines_bytes(const std::string& text) {
  const std::size_t last = text.rfind('\n');
  return last == std::string::npos ? 0 : last + 1;
}

}  // namespace

std::size_t csv_field_count(const std::string& line) {
  std::size_t fields = 1;
  bool quoted = false;
  for (const char ch : line) {
    if (ch == '"')
      quoted = !quoted;
    else if (ch == ',' && !quoted)
      ++fields;
  }
  return fields;
}

ValidPrefix valid_runs_prefix(const std::string& text, const std::string& header,
                              std::size_t fields, std::size_t run_count) {
  ValidPrefix prefix;
  const std::size_t header_end = text.find('\n');
  if (header_end == std::string::npos || text.compare(0, header_end, header) != 0) return prefix;
  std::size_t pos = header_end + 1;
  prefix.bytes = pos;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // torn: killed mid-write
    const std::string line = text.substr(pos, end - pos);
    if (csv_field_count(line) != fields) break;
    std::size_t run = 0;
    const auto [p, ec] = std::from_chars(line.data(), line.data() + line.size(), run);
    if (ec != std::errc() || p == line.data() || *p != ',' || run >= run_count) break;
    prefix.runs.push_back(run);
    pos = end + 1;
    prefix.bytes = pos;
  }
  return prefix;
}

ResultsStore::ResultsStore(const std::string& dir, const io::Campaign& campaign, bool resume)
    : dir_(dir), done_(campaign.run_count(), false) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the output folder (" + ec.message() + ")");
  const fs::path runs = fs::path(dir) / "runs.csv";
  const fs::path timing = fs::path(dir) / "timing.csv";
  const std::string header = runs_csv_header(campaign);
  std::size_t keep_runs = 0, keep_timing = 0;
  if (resume && fs::exists(runs)) {
    const std::string text = read_all(runs);
    const std::size_t header_end = text.find('\n');
    if (!text.empty() &&
        (header_end == std::string::npos || text.compare(0, header_end, header) != 0) &&
        text.size() > header.size())
      throw InputError("--resume", runs.string(),
                       "a runs.csv of this campaign (its header differs: another campaign?)");
    const ValidPrefix prefix =
        valid_runs_prefix(text, header, runs_csv_fields(campaign), campaign.run_count());
    keep_runs = prefix.bytes;
    for (const std::size_t r : prefix.runs)
      if (!done_[r]) done_[r] = true, ++done_count_;
    if (fs::exists(timing)) keep_timing = complete_lines_bytes(read_all(timing));
  }
  // Drop a torn tail (or everything, when not resuming) before appending.
  for (const auto& [path, keep] : {std::pair{runs, keep_runs}, std::pair{timing, keep_timing}}) {
    if (fs::exists(path)) fs::resize_file(path, keep, ec);
    if (ec) throw Error(path.string() + ": cannot truncate (" + ec.message() + ")");
  }
  runs_fd_ = open_append(runs);
  timing_fd_ = open_append(timing);
  if (keep_runs == 0) write_all(runs_fd_, header + "\n", runs.string());
  if (keep_timing == 0) write_all(timing_fd_, std::string(kTimingHeader) + "\n", timing.string());
  ::fdatasync(runs_fd_);
}

ResultsStore::~ResultsStore() {
  if (runs_fd_ >= 0) ::close(runs_fd_);
  if (timing_fd_ >= 0) ::close(timing_fd_);
}

std::string ResultsStore::runs_path() const { return (fs::path(dir_) / "runs.csv").string(); }

void ResultsStore::append(const RunResult& result, const std::string& worker) {
  const std::lock_guard lock(mutex_);
  if (result.run >= done_.size() || done_[result.run]) return;
  // One write() of the whole line, then to disk: a crash leaves it whole or torn, never mixed.
  write_all(runs_fd_, result.row + "\n", runs_path());
  if (::fdatasync(runs_fd_) != 0) throw Error(runs_path() + ": fdatasync failed");
  done_[result.run] = true;
  ++done_count_;
  write_all(timing_fd_,
            std::to_string(result.run) + "," + io::shortest_number(result.wall_seconds) + "," +
                io::shortest_number(result.cpu_seconds) + "," + io::csv_field_one_line(worker) +
                "\n",
            dir_ + "/timing.csv");
}

}  // namespace cdpr::campaign
