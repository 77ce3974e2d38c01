#include "irbl/hal/livox/packet_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/crc.hpp"

namespace irbl::hal::livox {

namespace {

// Writes the header (A2 offsets); crc32 is filled by finish() once the data is in place.
std::size_t begin(const EncodeHeader& h, DataType type, std::size_t n, std::size_t psize, std::span<std::uint8_t> out) {
  const std::size_t len = kHeaderSize + n * psize;
  if (out.size() < len) return 0;
  std::uint8_t* b = out.data();
  b[kOffVersion] = kPacketVersion;
  le::put16(b + kOffLength, static_cast<std::uint16_t>(len));
  le::put16(b + kOffTimeInterval, h.time_interval);
  le::put16(b + kOffDotNum, static_cast<std::uint16_t>(type == DataType::kImu ? 1 : n));
  le::put16(b + kOffUdpCnt, h.udp_cnt);
  b[kOffFrameCnt] = h.frame_cnt;
  b[kOffDataType] = static_cast<std::uint8_t>(type);
  b[kOffTimeType] = h.time_type;
  std::fill(b + kOffReserved, b + kOffCrc32, std::uint8_t{0});
  le::put32(b + kOffCrc32, 0);
  le::put64(b + kOffTimestamp, h.timestamp_ns);
  return len;
}

std::size_t finish(const EncodeHeader& h, std::span<std::uint8_t> out, std::size_t len) {
  if (h.write_crc) le::put32(out.data() + kOffCrc32, crc32(out.subspan(kOffTimestamp, len - kOffTimestamp)));
  return len;
}

void put_cartesian_high(std::uint8_t* d, const CartesianHighRaw& p) {
  le::put32(d, static_cast<std::uint32_t>(p.x));
  le::put32(d + 4, static_cast<std::uint32_t>(p.y));
  le::put32(d + 8, static_cast<std::uint32_t>(p.z));
  d[12] = p.reflectivity;
  d[13] = p.tag;
}

}  // namespace

std::size_t encode_cartesian_high(const EncodeHeader& h, std::span<const CartesianHighRaw> pts, std::span<std::uint8_t> out) {
  if (pts.empty() || pts.size() > kPointsPerPacket) return 0;
  const std::size_t len = begin(h, DataType::kCartesianHigh, pts.size(), kCartesianHighSize, out);
  if (len == 0) return 0;
  std::uint8_t* d = out.data() + kHeaderSize;
  for (const CartesianHighRaw& p : pts) {
    put_cartesian_high(d, p);
    d += kCartesianHighSize;
  }
  return finish(h, out, len);
}

std::size_t encode_dual_return(const EncodeHeader& h, std::span<const DualReturnRaw> shots, std::span<std::uint8_t> out) {
  if (shots.empty() || shots.size() > kDualReturnShotsPerPacket) return 0;
  const std::size_t len = begin(h, DataType::kDualReturn, shots.size(), kDualReturnSize, out);
  if (len == 0) return 0;
  std::uint8_t* d = out.data() + kHeaderSize;
  for (const DualReturnRaw& s : shots) {
    put_cartesian_high(d, s.first);
    put_cartesian_high(d + kCartesianHighSize, s.second);
    d += kDualReturnSize;
  }
  return finish(h, out, len);
}

std::size_t encode_cartesian_low(const EncodeHeader& h, std::span<const CartesianLowRaw> pts, std::span<std::uint8_t> out) {
  if (pts.empty() || pts.size() > kPointsPerPacket) return 0;
  const std::size_t len = begin(h, DataType::kCartesianLow, pts.size(), kCartesianLowSize, out);
  if (len == 0) return 0;
  std::uint8_t* d = out.data() + kHeaderSize;
  for (const CartesianLowRaw& p : pts) {
    le::put16(d, static_cast<std::uint16_t>(p.x));
    le::put16(d + 2, static_cast<std::uint16_t>(p.y));
    le::put16(d + 4, static_cast<std::uint16_t>(p.z));
    d[6] = p.reflectivity;
    d[7] = p.tag;
    d += kCartesianLowSize;
  }
  return finish(h, out, len);
}

std::size_t encode_spherical(const EncodeHeader& h, std::span<const SphericalRaw> pts, std::span<std::uint8_t> out) {
  if (pts.empty() || pts.size() > kPointsPerPacket) return 0;
  const std::size_t len = begin(h, DataType::kSpherical, pts.size(), kSphericalSize, out);
  if (len == 0) return 0;
  std::uint8_t* d = out.data() + kHeaderSize;
  for (const SphericalRaw& p : pts) {
    le::put32(d, p.depth);
    le::put16(d + 4, p.theta);
    le::put16(d + 6, p.phi);
    d[8] = p.reflectivity;
    d[9] = p.tag;
    d += kSphericalSize;
  }
  return finish(h, out, len);
}

std::size_t encode_imu(const EncodeHeader& h, const ImuRaw& imu, std::span<std::uint8_t> out) {
  const std::size_t len = begin(h, DataType::kImu, 1, kImuRecordSize, out);
  if (len == 0) return 0;
  std::uint8_t* d = out.data() + kHeaderSize;
  for (std::size_t k = 0; k < 3; ++k) {
    le::putf32(d + 4 * k, imu.gyro[k]);
    le::putf32(d + 12 + 4 * k, imu.accel_g[k]);
  }
  return finish(h, out, len);
}

CartesianHighRaw to_cartesian_high(double x, double y, double z, std::uint8_t reflectivity, std::uint8_t tag) {
  const auto mm = [](double v) {
    constexpr double lo = std::numeric_limits<std::int32_t>::min();
    constexpr double hi = std::numeric_limits<std::int32_t>::max();
    if (!std::isfinite(v)) return std::int32_t{0};
    return static_cast<std::int32_t>(std::clamp(std::round(v * 1000.0), lo, hi));
  };
  return {mm(x), mm(y), mm(z), reflectivity, tag};
}

}  // namespace irbl::hal::livox
