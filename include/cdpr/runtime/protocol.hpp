#pragma once
//! The UDP protocol between `cdpr run` (the controller) and a robot (`cdpr robot-sim`, or a real
//! one's drive gateway), version 1 (docs/deployment.md has the byte tables). One datagram per
//! message, every number little-endian: unsigned integers, IEEE-754 binary64 for reals.
//!
//!   measurement  robot → controller, once per control period:  "CDPM" header + state
//!   command      controller → robot, one per measurement:       "CDPC" header + tensions
//!
//! Header (16 bytes): magic[4], version u16, flags u16, cable_count u16, reserved u16 (0),
//! sequence u32. Then a time stamp f64 (s). A measurement carries pose[6] (x y z roll pitch yaw,
//! m, rad), twist[6] ([ṗ; ω_world], m/s, rad/s), encoders[m] (each cable's paid-out length change
//! since the start, m), encoder_rates[m] (m/s) and tensions[m] (load cells, N), always all present;
//! its flags say which are valid. A command echoes the sequence and the time stamp of the
//! measurement it answers and carries tensions[m] (N).
#include <cstddef>
#include <cstdint>
#include <span>

#include "cdpr/core/types.hpp"

namespace cdpr::runtime {

inline constexpr std::uint16_t kProtocolVersion = 1;
inline constexpr int kMaxCables = 64;  //!< the largest m a packet may carry

//! Measurement flags.
inline constexpr std::uint16_t kHasPose = 1u << 0;      //!< pose and twist are valid
inline constexpr std::uint16_t kHasEncoders = 1u << 1;  //!< encoders and encoder_rates are valid
inline constexpr std::uint16_t kHasTensions = 1u << 2;  //!< tensions are valid
inline constexpr std::uint16_t kEndOfRun = 1u << 3;     //!< the robot's last measurement

//! Command flags.
inline constexpr std::uint16_t kHello = 1u << 0;     //!< start request (no tensions to apply)
inline constexpr std::uint16_t kSafeStop = 1u << 1;  //!< the controller is stopping safely
inline constexpr std::uint16_t kGoodbye = 1u << 2;   //!< the controller has ended

struct Measurement {
  std::uint16_t flags = 0;
  int cable_count = 0;
  std::uint32_t sequence = 0;
  double time = 0.0;  //!< s, the robot's clock since its start
  PoseVector pose = PoseVector::Zero();
  TwistVector twist = TwistVector::Zero();
  double encoders[kMaxCables] = {};
  double encoder_rates[kMaxCables] = {};
  double tensions[kMaxCables] = {};
};

struct Command {
  std::uint16_t flags = 0;
  int cable_count = 0;
  std::uint32_t sequence = 0;  //!< of the measurement it answers
  double time = 0.0;           //!< that measurement's time stamp, s
  double tensions[kMaxCables] = {};
};

//! Bytes of each message for m cables.
constexpr std::size_t measurement_size(int m) { return 24 + 96 + 24 * static_cast<std::size_t>(m); }
constexpr std::size_t command_size(int m) { return 24 + 8 * static_cast<std::size_t>(m); }
inline constexpr std::size_t kMaxPacketSize = 24 + 96 + 24 * kMaxCables;

enum class DecodeStatus {
  ok,
  not_ours,     //!< wrong magic or too short for a header: ignore it
  bad_version,  //!< a cdpr packet of another protocol version
  bad_size,     //!< cable count beyond kMaxCables or a length that does not match it
};

//! Encoders: write into `out` (at least the message's size), return the bytes written.
std::size_t encode(const Measurement& message, std::span<std::byte> out);
std::size_t encode(const Command& message, std::span<std::byte> out);
//! Decoders; allocate nothing.
DecodeStatus decode(std::span<const std::byte> in, Measurement& message);
DecodeStatus decode(std::span<const std::byte> in, Command& message);

}  // namespace cdpr::runtime
