// The UDP protocol's byte layout (docs/deployment.md) against bytes written out by hand, and the
// decoders' refusals.
#include "cdpr/runtime/protocol.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <vector>

namespace cdpr::runtime {
namespace {

std::vector<std::byte> bytes(std::initializer_list<int> values) {
  std::vector<std::byte> out;
  for (int v : values) out.push_back(static_cast<std::byte>(v));
  return out;
}

TEST(Protocol, CommandBytesAreTheDocumentedLittleEndianLayout) {
  Command c;
  c.flags = kSafeStop;
  c.cable_count = 2;
  c.sequence = 0x01020304u;
  c.time = 1.0;          // 0x3FF0000000000000
  c.tensions[0] = -2.0;  // 0xC000000000000000
  c.tensions[1] = 0.5;   // 0x3FE0000000000000
  std::array<std::byte, kMaxPacketSize> buffer{};
  ASSERT_EQ(encode(c, buffer), command_size(2));
  ASSERT_EQ(command_size(2), 40u);
  const std::vector<std::byte> expected =
      bytes({'C', 'D', 'P', 'C', 1, 0, 2,    0,    2, 0, 0, 0, 4, 3, 2, 1,  // header
             0,   0,   0,   0,   0, 0, 0xF0, 0x3F,                          // time
             0,   0,   0,   0,   0, 0, 0,    0xC0,                          // tensions[0]
             0,   0,   0,   0,   0, 0, 0xE0, 0x3F});                        // tensions[1]
  EXPECT_EQ(std::memcmp(buffer.data(), expected.data(), expected.size()), 0);
}

TEST(Protocol, MeasurementRoundTripsEveryField) {
  Measurement m;
  m.flags = kHasPose | kHasEncoders | kHasTensions | kEndOfRun;
  m.cable_count = 8;
  m.sequence = 4000000000u;
  m.time = 3.25;
  for (int i = 0; i < 6; ++i) m.pose(i) = 0.1 * (i + 1), m.twist(i) = -0.01 * (i + 1);
  for (int i = 0; i < 8; ++i) {
    m.encoders[i] = 1e-3 * i;
    m.encoder_rates[i] = -2e-3 * i;
    m.tensions[i] = 1000.0 + i;
  }
  std::array<std::byte, kMaxPacketSize> buffer{};
  const std::size_t n = encode(m, buffer);
  ASSERT_EQ(n, measurement_size(8));
  ASSERT_EQ(n, 24u + 96u + 3u * 64u);
  Measurement back;
  ASSERT_EQ(decode(std::span<const std::byte>(buffer.data(), n), back), DecodeStatus::ok);
  EXPECT_EQ(back.flags, m.flags);
  EXPECT_EQ(back.cable_count, 8);
  EXPECT_EQ(back.sequence, m.sequence);
  EXPECT_EQ(back.time, m.time);
  EXPECT_EQ(back.pose, m.pose);
  EXPECT_EQ(back.twist, m.twist);
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(back.encoders[i], m.encoders[i]);
    EXPECT_EQ(back.encoder_rates[i], m.encoder_rates[i]);
    EXPECT_EQ(back.tensions[i], m.tensions[i]);
  }
  // The pose starts at byte 24, x first.
  double x = 0.0;
  std::memcpy(&x, buffer.data() + 24, 8);  // this host is little-endian (x86-64)
  EXPECT_EQ(x, 0.1);
}

TEST(Protocol, DecodersRefuseWhatIsNotAVersionOneMessage) {
  Command c;
  c.cable_count = 3;
  std::array<std::byte, kMaxPacketSize> buffer{};
  const std::size_t n = encode(c, buffer);
  Command back;
  Measurement other;
  // A command is not a measurement.
  EXPECT_EQ(decode(std::span<const std::byte>(buffer.data(), n), other), DecodeStatus::not_ours);
  EXPECT_EQ(decode(std::span<const std::byte>(buffer.data(), 10), back), DecodeStatus::not_ours);
  EXPECT_EQ(decode(std::span<const std::byte>(buffer.data(), n - 1), back), DecodeStatus::bad_size);
  buffer[4] = std::byte{2};  // version 2
  EXPECT_EQ(decode(std::span<const std::byte>(buffer.data(), n), back), DecodeStatus::bad_version);
  buffer[4] = std::byte{1};
  buffer[8] = std::byte{kMaxCables + 1};  // too many cables
  EXPECT_EQ(decode(std::span<const std::byte>(buffer.data(), n), back), DecodeStatus::bad_size);
}

}  // namespace
}  // namespace cdpr::runtime
