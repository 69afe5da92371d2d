#include "cdpr/campaign/campaign_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>

#include "cdpr/core/error.hpp"
#include "posix_write.hpp"

namespace cdpr::campaign {
namespace fs = std::filesystem;

namespace {

using detail::write_all;

constexpr const char* kManifestFormat = "1";

std::map<std::string, std::string> manifest_fields(const std::string& text) {
  std::map<std::string, std::string> fields;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t colon = line.find(": ");
    if (colon != std::string::npos) fields[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return fields;
}

}  // namespace

FolderLock::FolderLock(const std::string& dir,
                       const std::function<void(const std::string&)>& warn) {
  const std::string path = (fs::path(dir) / "campaign.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  const int error = errno;
  if (error == EWOULDBLOCK) {
    ::close(fd_);
    fd_ = -1;
    throw InputError("--out", dir,
                     "a folder no other campaign is writing (another cdpr campaign holds " + path +
                         " now: wait for it to end, or use another --out; shards write one "
                         "folder each)");
  }
  // ENOLCK, EINVAL, EOPNOTSUPP: a file system without flock (e.g. Lustre without -o flock).
  if (warn)
    warn(path + ": cannot lock the folder (" + std::strerror(error) +
         "): nothing stops a second campaign from writing it at the same time");
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

std::string fnv1a64_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const unsigned char ch : text) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string manifest_text(const io::Campaign& campaign) {
  std::string controllers, vary;
  for (const std::string& c : campaign.controllers)
    controllers += (controllers.empty() ? "" : " ") + c;
  for (const io::VaryRule& r : campaign.vary) vary += (vary.empty() ? "" : " ") + r.path;
  return std::string(
             "# Which campaign wrote this folder: cdpr campaign --resume refuses any other.\n"
             "format: ") +
         kManifestFormat + "\nidentity: fnv1a64:" + fnv1a64_hex(campaign.identity()) +
         "\ncampaign: " + fs::absolute(campaign.path).lexically_normal().string() +
         "\nscenario: " + fs::absolute(campaign.scenario_path).lexically_normal().string() +
         "\ncontrollers: " + controllers + "\nseed: " + std::to_string(campaign.seed) +
         "\nsamples: " + std::to_string(campaign.samples) + "\nvary: " + vary +
         "\nruns: " + std::to_string(campaign.run_count()) + "\n";
}

std::string manifest_difference(const std::string& there, const std::string& here) {
  const auto a = manifest_fields(there), b = manifest_fields(here);
  const auto get = [](const std::map<std::string, std::string>& m, const std::string& key) {
    const auto it = m.find(key);
    return it == m.end() ? std::string("nothing") : it->second;
  };
  if (get(a, "format") != get(b, "format"))
    return "manifest format " + get(a, "format") + " there, " + get(b, "format") + " here";
  if (get(a, "identity") == get(b, "identity")) return {};
  for (const char* key : {"seed", "samples", "controllers", "vary", "runs"})
    if (get(a, key) != get(b, key))
      return std::string(key) + ": " + get(a, key) + " there, " + get(b, key) + " here";
  return "the same settings but another base scenario, vary values or robot/trajectory file (" +
         get(a, "scenario") + " there)";
}

void write_file_durably(const std::string& path, const std::string& contents) {
  const fs::path target(path);
  const std::string tmp = path + ".writing";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(tmp + ": cannot open (" + std::strerror(errno) + ")");
  try {
    write_all(fd, contents, tmp);
    if (::fdatasync(fd) != 0)
      throw Error(tmp + ": fdatasync failed (" + std::strerror(errno) + ")");
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    throw Error(path + ": cannot replace (" + std::strerror(error) + ")");
  }
  // The rename itself is on disk only once the folder is.
  const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace cdpr::campaign
