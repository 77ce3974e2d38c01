#include "irbl/dronecan/messages.hpp"

#include "irbl/dronecan/bit_stream.hpp"
#include "irbl/dronecan/float16.hpp"

namespace irbl::dronecan {

const char* to_string(CodecError e) {
  switch (e) {
    case CodecError::kOk: return "ok";
    case CodecError::kBufferTooSmall: return "buffer too small";
    case CodecError::kValueOutOfRange: return "value out of range";
    case CodecError::kTooShort: return "payload too short";
    case CodecError::kTooLong: return "payload too long";
    case CodecError::kBadArrayLength: return "bad array length";
  }
  return "?";
}

namespace {
constexpr std::size_t bytes_for_bits(std::size_t bits) { return (bits + 7) / 8; }
}  // namespace

// --- RawCommand: int14[<=20] cmd; TAO on classic CAN (sec. B "Serialization rules") -------------
CodecError encode_raw_command(const RawCommand& m, std::span<std::uint8_t> out, std::size_t& size, bool tao) {
  if (m.count > kRawCommandMaxCmds) return CodecError::kValueOutOfRange;
  for (std::size_t i = 0; i < m.count; ++i)
    if (m.cmd[i] < kRawCommandMin || m.cmd[i] > kRawCommandMax) return CodecError::kValueOutOfRange;
  const std::size_t bits = (tao ? 0 : kRawCommandLengthBits) + kRawCommandBits * m.count;
  const std::size_t need = bytes_for_bits(bits);
  if (out.size() < need) return CodecError::kBufferTooSmall;
  BitWriter w(out.first(need));
  if (!tao) (void)w.write(m.count, kRawCommandLengthBits);
  for (std::size_t i = 0; i < m.count; ++i) (void)w.write_signed(m.cmd[i], kRawCommandBits);
  size = need;
  return CodecError::kOk;
}

CodecError decode_raw_command(std::span<const std::uint8_t> payload, RawCommand& m, bool tao) {
  BitReader r(payload);
  std::size_t n = 0;
  if (tao) {
    // The count is inferred from the length: floor(8 len / 14) (padding < 8 bits < 14).
    if (payload.size() > bytes_for_bits(kRawCommandBits * kRawCommandMaxCmds)) return CodecError::kTooLong;
    n = payload.size() * 8 / kRawCommandBits;
  } else {
    if (payload.size() > kRawCommandMaxSize) return CodecError::kTooLong;
    std::uint64_t len = 0;
    if (!r.read(kRawCommandLengthBits, len)) return CodecError::kTooShort;
    if (len > kRawCommandMaxCmds) return CodecError::kBadArrayLength;
    n = static_cast<std::size_t>(len);
    const std::size_t need = bytes_for_bits(kRawCommandLengthBits + kRawCommandBits * n);
    if (payload.size() < need) return CodecError::kTooShort;
    if (payload.size() > need) return CodecError::kTooLong;
  }
  RawCommand out;
  out.count = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t v = 0;
    (void)r.read_signed(kRawCommandBits, v);
    out.cmd[i] = static_cast<std::int16_t>(v);
  }
  m = out;
  return CodecError::kOk;
}

// --- Status: bit offsets 0-31 error_count, 32-47 voltage, 48-63 current, 64-79 temperature,
// 80-97 rpm (int18), 98-104 power_rating_pct (uint7), 105-109 esc_index (uint5) (sec. B1/B2) -------
CodecError encode_esc_status(const EscStatus& m, std::span<std::uint8_t> out, std::size_t& size) {
  if (m.rpm < -(1 << 17) || m.rpm > (1 << 17) - 1 || m.power_rating_pct > 127 || m.esc_index > 31)
    return CodecError::kValueOutOfRange;
  if (out.size() < kEscStatusSize) return CodecError::kBufferTooSmall;
  BitWriter w(out.first(kEscStatusSize));
  (void)w.write(m.error_count, 32);
  (void)w.write(float_to_half(m.voltage), 16);
  (void)w.write(float_to_half(m.current), 16);
  (void)w.write(float_to_half(m.temperature), 16);
  (void)w.write_signed(m.rpm, 18);
  (void)w.write(m.power_rating_pct, 7);
  (void)w.write(m.esc_index, 5);
  size = w.bytes();
  return CodecError::kOk;
}

CodecError decode_esc_status(std::span<const std::uint8_t> payload, EscStatus& m) {
  if (payload.size() < kEscStatusSize) return CodecError::kTooShort;
  if (payload.size() > kEscStatusSize) return CodecError::kTooLong;
  BitReader r(payload);
  std::uint64_t u = 0;
  std::int64_t s = 0;
  EscStatus o;
  (void)r.read(32, u); o.error_count = static_cast<std::uint32_t>(u);
  (void)r.read(16, u); o.voltage = half_to_float(static_cast<std::uint16_t>(u));
  (void)r.read(16, u); o.current = half_to_float(static_cast<std::uint16_t>(u));
  (void)r.read(16, u); o.temperature = half_to_float(static_cast<std::uint16_t>(u));
  (void)r.read_signed(18, s); o.rpm = static_cast<std::int32_t>(s);
  (void)r.read(7, u); o.power_rating_pct = static_cast<std::uint8_t>(u);
  (void)r.read(5, u); o.esc_index = static_cast<std::uint8_t>(u);
  m = o;
  return CodecError::kOk;
}

// --- NodeStatus: uint32 uptime_sec, uint2 health, uint3 mode, uint3 sub_mode, uint16 vendor -------
CodecError encode_node_status(const NodeStatus& m, std::span<std::uint8_t> out, std::size_t& size) {
  const auto health = static_cast<unsigned>(m.health);
  const auto mode = static_cast<unsigned>(m.mode);
  if (health > 3 || mode > 7 || m.sub_mode > 7) return CodecError::kValueOutOfRange;
  if (out.size() < kNodeStatusSize) return CodecError::kBufferTooSmall;
  BitWriter w(out.first(kNodeStatusSize));
  (void)w.write(m.uptime_sec, 32);
  (void)w.write(health, 2);
  (void)w.write(mode, 3);
  (void)w.write(m.sub_mode, 3);
  (void)w.write(m.vendor_specific_status_code, 16);
  size = w.bytes();
  return CodecError::kOk;
}

CodecError decode_node_status(std::span<const std::uint8_t> payload, NodeStatus& m) {
  if (payload.size() < kNodeStatusSize) return CodecError::kTooShort;
  if (payload.size() > kNodeStatusSize) return CodecError::kTooLong;
  BitReader r(payload);
  std::uint64_t u = 0;
  NodeStatus o;
  (void)r.read(32, u); o.uptime_sec = static_cast<std::uint32_t>(u);
  (void)r.read(2, u); o.health = static_cast<NodeHealth>(u);
  (void)r.read(3, u); o.mode = static_cast<NodeMode>(u);
  (void)r.read(3, u); o.sub_mode = static_cast<std::uint8_t>(u);
  (void)r.read(16, u); o.vendor_specific_status_code = static_cast<std::uint16_t>(u);
  m = o;
  return CodecError::kOk;
}

std::int16_t throttle_to_raw(float throttle) {
  if (!(throttle > 0.0F)) return 0;  // NaN, zero and negatives: stop
  if (throttle >= 1.0F) return static_cast<std::int16_t>(kRawCommandMax);
  return static_cast<std::int16_t>(throttle * static_cast<float>(kRawCommandMax) + 0.5F);
}

}  // namespace irbl::dronecan
