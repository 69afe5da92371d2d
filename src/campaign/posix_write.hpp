#pragma once
// One whole write(2) of a text, retried on EINTR and short writes (private to campaign: the folder
// manifest and the results store both append lines that must never be torn by a signal).
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "cdpr/core/error.hpp"

namespace cdpr::campaign::detail {

inline void write_all(int fd, const std::string& text, const std::string& path) {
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

}  // namespace cdpr::campaign::detail
