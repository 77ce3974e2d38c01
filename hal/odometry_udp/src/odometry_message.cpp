#include "irbl/hal/odometry_udp/odometry_message.hpp"

#include <bit>
#include <cmath>

namespace irbl::hal::odometry_udp {
namespace {

struct Writer {
  std::uint8_t* p;
  void u8(std::uint8_t v) { *p++ = v; }
  void u16(std::uint16_t v) {
    for (int i = 0; i < 2; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
};

struct Reader {
  const std::uint8_t* p;
  std::uint8_t u8() { return *p++; }
  std::uint16_t u16() {
    std::uint16_t v = 0;
    for (int i = 0; i < 2; ++i) v = static_cast<std::uint16_t>(v | (static_cast<std::uint16_t>(*p++) << (8 * i)));
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(*p++) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(*p++) << (8 * i);
    return v;
  }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
};

// Diagonal entries of a 6x6 upper triangle stored row by row: row r starts at r*6 - r*(r-1)/2.
constexpr std::array<std::size_t, 6> kDiagonal{0, 6, 11, 15, 18, 20};

}  // namespace

const char* to_string(DecodeError e) {
  switch (e) {
    case DecodeError::kOk: return "ok";
    case DecodeError::kTruncated: return "truncated";
    case DecodeError::kBadMagic: return "bad magic";
    case DecodeError::kBadVersion: return "bad version";
    case DecodeError::kBadLength: return "bad length";
    case DecodeError::kBadFlags: return "bad flags";
    case DecodeError::kBadCrc: return "bad crc";
    case DecodeError::kNotFinite: return "not finite";
    case DecodeError::kBadQuaternion: return "bad quaternion";
    case DecodeError::kBadCovariance: return "bad covariance";
  }
  return "unknown";
}

std::uint32_t crc32(std::span<const std::uint8_t> data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::uint8_t b : data) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

namespace {
void write_message(const OdometryMessage& m, std::uint8_t flags, std::size_t length, std::uint8_t* out) {
  Writer w{out};
  w.u32(kMagic);
  w.u8(kVersion);
  w.u8(static_cast<std::uint8_t>(flags | (m.covariance_valid ? kFlagCovariance : 0)));
  w.u16(static_cast<std::uint16_t>(length));
  w.u32(m.sequence);
  w.u64(static_cast<std::uint64_t>(m.stamp_ns));
  for (double v : m.position) w.f64(v);
  for (float v : m.velocity) w.f32(v);
  for (float v : m.attitude) w.f32(v);
  for (float v : m.angular_rate) w.f32(v);
  for (float v : m.covariance) w.f32(v);
  w.u32(crc32(std::span<const std::uint8_t>(out, kCrcOffset)));
}
}  // namespace

void encode(const OdometryMessage& m, std::span<std::uint8_t, kMessageSize> out) {
  write_message(m, 0, kMessageSize, out.data());
}

void encode_unsealed(const OdometryMessage& m, std::uint64_t counter, std::span<std::uint8_t, kSignedMessageSize> out) {
  write_message(m, kFlagSigned, kSignedMessageSize, out.data());
  Writer w{out.data() + kCounterOffset};
  w.u64(counter);
  for (std::size_t i = 0; i < kTagSize; ++i) w.u8(0);
}

DecodeError decode(std::span<const std::uint8_t> d, OdometryMessage& out, Framing* framing) {
  if (d.size() < kHeaderSize) return DecodeError::kTruncated;
  Reader r{d.data()};
  if (r.u32() != kMagic) return DecodeError::kBadMagic;
  if (r.u8() != kVersion) return DecodeError::kBadVersion;
  const std::uint8_t flags = r.u8();
  const std::uint16_t length = r.u16();
  const bool is_signed = (flags & kFlagSigned) != 0;
  const std::size_t size = is_signed ? kSignedMessageSize : kMessageSize;
  if (length != size) return DecodeError::kBadLength;
  if (d.size() < size) return DecodeError::kTruncated;
  if (d.size() > size) return DecodeError::kBadLength;
  Reader crc_at{d.data() + kCrcOffset};
  if (crc32(d.first(kCrcOffset)) != crc_at.u32()) return DecodeError::kBadCrc;
  if ((flags & ~(kFlagCovariance | kFlagSigned)) != 0) return DecodeError::kBadFlags;
  OdometryMessage m;
  m.covariance_valid = (flags & kFlagCovariance) != 0;
  m.sequence = r.u32();
  m.stamp_ns = static_cast<std::int64_t>(r.u64());
  bool finite = true;
  for (double& v : m.position) finite = std::isfinite(v = r.f64()) && finite;
  for (float& v : m.velocity) finite = std::isfinite(v = r.f32()) && finite;
  for (float& v : m.attitude) finite = std::isfinite(v = r.f32()) && finite;
  for (float& v : m.angular_rate) finite = std::isfinite(v = r.f32()) && finite;
  for (float& v : m.covariance) finite = std::isfinite(v = r.f32()) && finite;  // zeros when not valid
  if (!finite) return DecodeError::kNotFinite;
  const double n2 = static_cast<double>(m.attitude[0]) * m.attitude[0] + static_cast<double>(m.attitude[1]) * m.attitude[1] +
                    static_cast<double>(m.attitude[2]) * m.attitude[2] + static_cast<double>(m.attitude[3]) * m.attitude[3];
  if (std::abs(std::sqrt(n2) - 1.0) > 1e-3) return DecodeError::kBadQuaternion;
  if (m.covariance_valid) {
    for (std::size_t i : kDiagonal) {
      if (m.covariance[i] < 0.0f) return DecodeError::kBadCovariance;
    }
  }
  out = m;
  if (framing != nullptr) {
    framing->is_signed = is_signed;
    framing->counter = is_signed ? Reader{d.data() + kCounterOffset}.u64() : 0;
  }
  return DecodeError::kOk;
}

}  // namespace irbl::hal::odometry_udp
