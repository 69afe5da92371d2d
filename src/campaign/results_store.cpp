#include "cdpr/campaign/results_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>
#include <tuple>
#include <utility>

#include "cdpr/core/error.hpp"
#include "posix_write.hpp"
#include "cdpr/io/campaign_file.hpp"
#include "cdpr/io/csv.hpp"

namespace cdpr::campaign {
namespace fs = std::filesystem;

namespace {

using detail::write_all;

constexpr const char* kTimingHeader = "run,wall_seconds,cpu_seconds,worker";

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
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

ResultsStore::ResultsStore(const std::string& dir, const io::Campaign& campaign, bool resume,
                           const std::function<void(const std::string&)>& warn)
    : dir_(dir), done_(campaign.run_count(), false) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir + ": cannot create the output folder (" + ec.message() + ")");
  // Before anything is read or truncated: a second writer would interleave or wipe rows.
  lock_ = std::make_unique<FolderLock>(dir, warn);
  const fs::path runs = fs::path(dir) / "runs.csv";
  const fs::path timing = fs::path(dir) / "timing.csv";
  const fs::path manifest = fs::path(dir) / "campaign_manifest.txt";
  fs::remove(fs::path(dir) / "runs.csv.writing", ec);  // a sort killed half-way
  const std::string header = runs_csv_header(campaign);
  const std::string this_manifest = manifest_text(campaign);
  std::size_t keep_runs = 0, keep_timing = 0;
  bool manifest_matches = false;
  if (resume && fs::exists(manifest)) {
    const std::string difference = manifest_difference(read_all(manifest), this_manifest);
    if (!difference.empty())
      throw InputError("--resume", "the folder of another campaign (" + difference + ")",
                       "a folder this campaign (" + campaign.path +
                           ") wrote; without --resume it starts over, or use another --out",
                       manifest.string());
    manifest_matches = true;
  }
  if (resume && fs::exists(runs)) {
    const std::string text = read_all(runs);
    // Rows nothing vouches for: a folder of cdpr before manifests, or not of `cdpr campaign`.
    if (!manifest_matches && text.find('\n') != std::string::npos &&
        text.find('\n') + 1 < text.size())
      throw InputError("--resume", runs.string() + " without " + manifest.filename().string(),
                       "a folder this campaign wrote (nothing says which campaign wrote these "
                       "rows); without --resume it starts over, or use another --out",
                       dir);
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
  try {
    runs_fd_ = open_append(runs);
    timing_fd_ = open_append(timing);
    // Drop a torn tail (or everything, when not resuming) before appending, on disk before the
    // manifest changes: a crash in between leaves an empty folder under the old manifest, never
    // old rows under the new one.
    for (const auto& [fd, keep, path] :
         {std::tuple{runs_fd_, keep_runs, runs}, std::tuple{timing_fd_, keep_timing, timing}}) {
      if (::ftruncate(fd, static_cast<off_t>(keep)) != 0 || ::fdatasync(fd) != 0)
        throw Error(path.string() + ": cannot truncate (" + std::strerror(errno) + ")");
    }
    if (!manifest_matches) write_file_durably(manifest.string(), this_manifest);
    if (keep_runs == 0) write_all(runs_fd_, header + "\n", runs.string());
    if (keep_timing == 0) write_all(timing_fd_, std::string(kTimingHeader) + "\n", timing.string());
    ::fdatasync(runs_fd_);
    ::fdatasync(timing_fd_);
  } catch (...) {  // no destructor runs for a constructor that throws
    if (runs_fd_ >= 0) ::close(runs_fd_);
    if (timing_fd_ >= 0) ::close(timing_fd_);
    throw;
  }
}

ResultsStore::~ResultsStore() {
  if (runs_fd_ >= 0) ::close(runs_fd_);
  if (timing_fd_ >= 0) ::close(timing_fd_);
}

std::string ResultsStore::runs_path() const { return (fs::path(dir_) / "runs.csv").string(); }

void ResultsStore::append(const RunResult& result, const std::string& worker) {
  const std::lock_guard lock(mutex_);
  if (result.run >= done_.size() || done_[result.run]) return;
  // One write() of each whole line, then to disk: a crash leaves it whole or torn, never mixed.
  // The timing line first: once a run has its row it has its timing line (a crash between the
  // two leaves a timing line of a run that is redone, shown twice there).
  const std::string timing_path = dir_ + "/timing.csv";
  write_all(timing_fd_,
            std::to_string(result.run) + "," + io::shortest_number(result.wall_seconds) + "," +
                io::shortest_number(result.cpu_seconds) + "," + io::csv_field_one_line(worker) + "\n",
            timing_path);
  if (::fdatasync(timing_fd_) != 0) throw Error(timing_path + ": fdatasync failed");
  write_all(runs_fd_, result.row + "\n", runs_path());
  if (::fdatasync(runs_fd_) != 0) throw Error(runs_path() + ": fdatasync failed");
  done_[result.run] = true;
  ++done_count_;
}

void ResultsStore::finish() {
  const std::lock_guard lock(mutex_);
  if (runs_fd_ >= 0) ::close(runs_fd_);
  runs_fd_ = -1;
  const std::string path = runs_path();
  const std::string text = read_all(path);
  // Every line was validated (kept on resume) or written here: "run,...\n" after the header.
  const std::size_t header_end = text.find('\n');
  if (header_end == std::string::npos) return;
  std::vector<std::pair<std::size_t, std::string_view>> rows;
  rows.reserve(done_count_);
  for (std::size_t pos = header_end + 1; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::size_t run = 0;
    std::from_chars(text.data() + pos, text.data() + end, run);
    rows.emplace_back(run, std::string_view(text).substr(pos, end - pos));
    pos = end + 1;
  }
  const auto by_run = [](const auto& a, const auto& b) { return a.first < b.first; };
  if (std::is_sorted(rows.begin(), rows.end(), by_run)) return;  // e.g. --jobs 1: unchanged
  std::stable_sort(rows.begin(), rows.end(), by_run);
  std::string sorted;
  sorted.reserve(text.size());
  sorted.append(text, 0, header_end + 1);
  for (const auto& [run, line] : rows) (sorted += line) += '\n';
  write_file_durably(path, sorted);
}

}  // namespace cdpr::campaign
