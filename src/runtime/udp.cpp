#include "cdpr/runtime/udp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

#include "cdpr/core/error.hpp"

namespace cdpr::runtime {

sockaddr_in parse_udp_address(const std::string& url, const std::string& field) {
  const std::string expected =
      "udp://HOST:PORT with a numeric IPv4 HOST, e.g. udp://127.0.0.1:47000";
  const std::string scheme = "udp://";
  if (url.rfind(scheme, 0) != 0) throw InputError(field, url, expected);
  const std::string rest = url.substr(scheme.size());
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string::npos) throw InputError(field, url, expected);
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) throw InputError(field, url, expected);
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(field, url, expected);
  const int p = std::stoi(port);
  if (p > 65535) throw InputError(field, url, expected);
  a.sin_port = htons(static_cast<std::uint16_t>(p));
  return a;
}

std::string to_string(const sockaddr_in& address) {
  char host[INET_ADDRSTRLEN] = {0};
  ::inet_ntop(AF_INET, &address.sin_addr, host, sizeof host);
  return std::string("udp://") + host + ":" + std::to_string(ntohs(address.sin_port));
}

UdpSocket::UdpSocket() {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw Error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

void UdpSocket::bind(const sockaddr_in& address) {
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0)
    throw Error(to_string(address) + ": cannot listen there (" + std::strerror(errno) + ")");
}

sockaddr_in UdpSocket::local_address() const {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n);
  return a;
}

bool UdpSocket::send_to(std::span<const std::byte> datagram, const sockaddr_in& to) {
  const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), 0,
                             reinterpret_cast<const sockaddr*>(&to), sizeof to);
  return n == static_cast<ssize_t>(datagram.size());
}

std::size_t UdpSocket::receive(std::span<std::byte> buffer, sockaddr_in* from) {
  for (;;) {
    sockaddr_in source{};
    socklen_t n = sizeof source;
    const ssize_t got = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC,
                                   reinterpret_cast<sockaddr*>(&source), &n);
    if (got < 0) {
      if (errno == EINTR) continue;
      return 0;  // EAGAIN (nothing waiting) or an ICMP error of an earlier send: nothing to read
    }
    if (from != nullptr) *from = source;
    // A datagram longer than the buffer is not one of ours: its reported length says so.
    return static_cast<std::size_t>(got);
  }
}

bool UdpSocket::wait_readable_until(long long deadline_ns) {
  for (;;) {
    const long long left = deadline_ns - monotonic_ns();
    if (left <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    timespec timeout{static_cast<time_t>(left / 1000000000LL),
                     static_cast<long>(left % 1000000000LL)};
    const int r = ::ppoll(&p, 1, &timeout, nullptr);
    if (r > 0) return true;
    if (r == 0) return false;
    if (errno != EINTR) return false;
    if (stop_requested()) return false;
  }
}

long long monotonic_ns() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<long long>(now.tv_sec) * 1000000000LL + now.tv_nsec;
}

void sleep_until_ns(long long deadline_ns) {
  const timespec at{static_cast<time_t>(deadline_ns / 1000000000LL),
                    static_cast<long>(deadline_ns % 1000000000LL)};
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
    if (stop_requested()) return;
  }
}

RealtimeSetup request_realtime(int priority) {
  RealtimeSetup setup;
  sched_param param{};
  param.sched_priority = priority;
  if (::sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
    setup.fifo = true;
  } else {
    setup.message = std::string("SCHED_FIFO not granted (") + std::strerror(errno) +
                    "): running at normal priority";
  }
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    setup.memory_locked = true;
  } else {
    if (!setup.message.empty()) setup.message += "; ";
    setup.message +=
        std::string("mlockall not granted (") + std::strerror(errno) + "): memory may be paged";
  }
  return setup;
}

namespace {
std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int signal) { g_stop_signal.store(signal); }
}  // namespace

bool stop_requested() { return g_stop_signal.load() != 0; }
int stop_signal() { return g_stop_signal.load(); }

void install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking wait returns EINTR and sees the request
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

}  // namespace cdpr::runtime
