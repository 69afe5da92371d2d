#pragma once
//! A UDP socket for the protocol (runtime/protocol.hpp), IPv4, and the clock the loops pace on.
#include <netinet/in.h>

#include <cstddef>
#include <span>
#include <string>

namespace cdpr::runtime {

//! "udp://HOST:PORT" with a numeric IPv4 HOST. Throws InputError (field `field`) otherwise.
sockaddr_in parse_udp_address(const std::string& url, const std::string& field);
std::string to_string(const sockaddr_in& address);  //!< back to "udp://HOST:PORT"

class UdpSocket {
 public:
  UdpSocket();  //!< a non-blocking IPv4 datagram socket; throws cdpr::Error
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  void bind(const sockaddr_in& address);  //!< throws cdpr::Error (e.g. the port is taken)
  sockaddr_in local_address() const;

  //! Sends one datagram; false when the system refused it (no receiver: ECONNREFUSED, a full
  //! buffer). Allocates nothing.
  bool send_to(std::span<const std::byte> datagram, const sockaddr_in& to);
  //! Receives one datagram if one is waiting (else returns 0 at once); `from` may be null.
  std::size_t receive(std::span<std::byte> buffer, sockaddr_in* from);
  //! Waits until a datagram is readable or the monotonic clock reaches `deadline_ns`; true when
  //! readable.
  bool wait_readable_until(long long deadline_ns);

 private:
  int fd_ = -1;
};

//! CLOCK_MONOTONIC in ns.
long long monotonic_ns();
//! Sleeps until CLOCK_MONOTONIC reaches `deadline_ns` (absolute, so periods do not drift).
void sleep_until_ns(long long deadline_ns);

//! What the process got of the real-time set-up.
struct RealtimeSetup {
  bool fifo = false;           //!< SCHED_FIFO granted
  bool memory_locked = false;  //!< mlockall granted
  std::string message;         //!< what was refused and why (empty when both were granted)
};
//! Tries SCHED_FIFO at `priority` and mlockall(MCL_CURRENT | MCL_FUTURE); never fails.
RealtimeSetup request_realtime(int priority = 80);

//! Set by SIGINT/SIGTERM once install_stop_signals() ran: the loops poll it.
bool stop_requested();
int stop_signal();  //!< the signal that set it (0 when none)
void install_stop_signals();

}  // namespace cdpr::runtime
