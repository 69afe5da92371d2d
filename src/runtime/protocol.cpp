#include "cdpr/runtime/protocol.hpp"

#include <bit>
#include <cstring>

namespace cdpr::runtime {

namespace {

constexpr std::byte kMeasurementMagic[4] = {std::byte{'C'}, std::byte{'D'}, std::byte{'P'},
                                            std::byte{'M'}};
constexpr std::byte kCommandMagic[4] = {std::byte{'C'}, std::byte{'D'}, std::byte{'P'},
                                        std::byte{'C'}};

//! Little-endian writes and reads, independent of the host's byte order.
class Writer {
 public:
  explicit Writer(std::span<std::byte> out) : out_(out) {}
  void bytes(const std::byte (&b)[4]) {
    std::memcpy(out_.data() + at_, b, 4);
    at_ += 4;
  }
  void u16(std::uint16_t v) { unsigned_le(v, 2); }
  void u32(std::uint32_t v) { unsigned_le(v, 4); }
  void f64(double v) { unsigned_le(std::bit_cast<std::uint64_t>(v), 8); }
  std::size_t written() const { return at_; }

 private:
  void unsigned_le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_[at_++] = static_cast<std::byte>((v >> (8 * i)) & 0xffu);
  }
  std::span<std::byte> out_;
  std::size_t at_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::byte> in) : in_(in) {}
  bool magic_is(const std::byte (&b)[4]) {
    const bool same = std::memcmp(in_.data() + at_, b, 4) == 0;
    at_ += 4;
    return same;
  }
  std::uint16_t u16() { return static_cast<std::uint16_t>(unsigned_le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(unsigned_le(4)); }
  double f64() { return std::bit_cast<double>(unsigned_le(8)); }

 private:
  std::uint64_t unsigned_le(int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(in_[at_++]) << (8 * i);
    return v;
  }
  std::span<const std::byte> in_;
  std::size_t at_ = 0;
};

void write_header(Writer& w, const std::byte (&magic)[4], std::uint16_t flags, int m,
                  std::uint32_t sequence, double time) {
  w.bytes(magic);
  w.u16(kProtocolVersion);
  w.u16(flags);
  w.u16(static_cast<std::uint16_t>(m));
  w.u16(0);
  w.u32(sequence);
  w.f64(time);
}

//! Reads the header; `size_of(m)` is the message's length for m cables.
template <class SizeOf>
DecodeStatus read_header(Reader& r, std::span<const std::byte> in, const std::byte (&magic)[4],
                         SizeOf size_of, std::uint16_t& flags, int& m, std::uint32_t& sequence,
                         double& time) {
  if (in.size() < 24 || !r.magic_is(magic)) return DecodeStatus::not_ours;
  if (r.u16() != kProtocolVersion) return DecodeStatus::bad_version;
  flags = r.u16();
  m = r.u16();
  (void)r.u16();
  if (m > kMaxCables || in.size() != size_of(m)) return DecodeStatus::bad_size;
  sequence = r.u32();
  time = r.f64();
  return DecodeStatus::ok;
}

}  // namespace

std::size_t encode(const Measurement& message, std::span<std::byte> out) {
  const int m = message.cable_count;
  Writer w(out.first(measurement_size(m)));
  write_header(w, kMeasurementMagic, message.flags, m, message.sequence, message.time);
  for (int i = 0; i < 6; ++i) w.f64(message.pose(i));
  for (int i = 0; i < 6; ++i) w.f64(message.twist(i));
  for (int i = 0; i < m; ++i) w.f64(message.encoders[i]);
  for (int i = 0; i < m; ++i) w.f64(message.encoder_rates[i]);
  for (int i = 0; i < m; ++i) w.f64(message.tensions[i]);
  return w.written();
}

std::size_t encode(const Command& message, std::span<std::byte> out) {
  const int m = message.cable_count;
  Writer w(out.first(command_size(m)));
  write_header(w, kCommandMagic, message.flags, m, message.sequence, message.time);
  for (int i = 0; i < m; ++i) w.f64(message.tensions[i]);
  return w.written();
}

DecodeStatus decode(std::span<const std::byte> in, Measurement& message) {
  Reader r(in);
  const DecodeStatus s = read_header(r, in, kMeasurementMagic, measurement_size, message.flags,
                                     message.cable_count, message.sequence, message.time);
  if (s != DecodeStatus::ok) return s;
  const int m = message.cable_count;
  for (int i = 0; i < 6; ++i) message.pose(i) = r.f64();
  for (int i = 0; i < 6; ++i) message.twist(i) = r.f64();
  for (int i = 0; i < m; ++i) message.encoders[i] = r.f64();
  for (int i = 0; i < m; ++i) message.encoder_rates[i] = r.f64();
  for (int i = 0; i < m; ++i) message.tensions[i] = r.f64();
  return DecodeStatus::ok;
}

DecodeStatus decode(std::span<const std::byte> in, Command& message) {
  Reader r(in);
  const DecodeStatus s = read_header(r, in, kCommandMagic, command_size, message.flags,
                                     message.cable_count, message.sequence, message.time);
  if (s != DecodeStatus::ok) return s;
  for (int i = 0; i < message.cable_count; ++i) message.tensions[i] = r.f64();
  return DecodeStatus::ok;
}

}  // namespace cdpr::runtime
