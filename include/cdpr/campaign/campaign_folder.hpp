#pragma once
//! What makes a campaign folder trustworthy besides its rows: one writer at a time (a lock) and a
//! record of which campaign wrote it (a manifest), so that `--resume` never mixes two campaigns.
//!
//! - DIR/campaign.lock: held with flock(2) by the process that writes DIR (rank 0 under MPI) for
//!   as long as it writes. The kernel releases it when the process ends, however it ends (kill -9
//!   included), so a stale lock file means nothing; the file itself stays.
//! - DIR/campaign_manifest.txt: `key: value` lines; `identity` is a 64-bit FNV-1a hash of
//!   io::Campaign::identity() (the resolved campaign, its base scenario and the files they name);
//!   the other keys (seed, samples, controllers, runs, vary, ...) are there to say what differs.
#include <functional>
#include <string>

#include "cdpr/io/campaign_file.hpp"

namespace cdpr::campaign {

//! An exclusive, non-blocking flock on DIR/campaign.lock, released by the destructor.
class FolderLock {
 public:
  //! Throws InputError("--out", DIR, ...) when another process holds the lock, cdpr::Error when
  //! the lock file cannot be opened. A file system without flock support (some cluster file
  //! systems) gives an unlocked folder and a call of `warn` with why.
  FolderLock(const std::string& dir, const std::function<void(const std::string&)>& warn);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

//! 64-bit FNV-1a of `text`, as 16 lower-case hex digits.
std::string fnv1a64_hex(const std::string& text);

//! The text of DIR/campaign_manifest.txt for `campaign`.
std::string manifest_text(const io::Campaign& campaign);

//! Compares a manifest read from a folder with this campaign's. Empty when they are the same
//! campaign; otherwise what differs, for a user ("seed: 7 there, 8 here").
std::string manifest_difference(const std::string& there, const std::string& here);

//! Writes `contents` to PATH durably and atomically: a temporary file in the same folder, synced,
//! renamed over PATH, the folder synced. Throws cdpr::Error on failure (PATH is then untouched).
void write_file_durably(const std::string& path, const std::string& contents);

}  // namespace cdpr::campaign
