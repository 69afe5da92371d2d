#pragma once
//! The runs left to do, handed out one at a time (thread-safe): the dynamic load balancing of the
//! local pool and of the MPI manager — runs differ in cost, so no static split.
#include <cstddef>
#include <mutex>
#include <optional>
#include <vector>

namespace cdpr::campaign {

class RunQueue {
 public:
  explicit RunQueue(std::vector<std::size_t> pending) : pending_(std::move(pending)) {}
  std::optional<std::size_t> next() {
    const std::lock_guard lock(mutex_);
    if (next_ == pending_.size()) return std::nullopt;
    return pending_[next_++];
  }
  std::size_t size() const { return pending_.size(); }

 private:
  std::vector<std::size_t> pending_;
  std::size_t next_ = 0;
  std::mutex mutex_;
};

}  // namespace cdpr::campaign
