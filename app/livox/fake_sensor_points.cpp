#include "fake_sensor_points.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "fake_sensor_control.hpp"
#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/crc.hpp"
#include "irbl/hal/livox/packet_encoder.hpp"

namespace irbl::app {

namespace lv = hal::livox;

namespace {
std::int16_t to_cm(std::int32_t mm) {
  const double cm = std::round(static_cast<double>(mm) / 10.0);
  return static_cast<std::int16_t>(std::clamp(cm, -32768.0, 32767.0));
}
lv::SphericalRaw to_spherical(std::int32_t x, std::int32_t y, std::int32_t z, std::uint8_t refl, std::uint8_t tag) {
  const double fx = x, fy = y, fz = z;
  const double d = std::sqrt(fx * fx + fy * fy + fz * fz);
  lv::SphericalRaw s{};
  s.reflectivity = refl;
  s.tag = tag;
  if (d <= 0) return s;  // (0, 0, 0): no return
  constexpr double kCentiDeg = 18000.0 / 3.14159265358979323846;
  double phi = std::atan2(fy, fx) * kCentiDeg;
  if (phi < 0) phi += 36000.0;
  s.depth = static_cast<std::uint32_t>(std::min(std::round(d), 4294967295.0));
  s.theta = static_cast<std::uint16_t>(std::clamp(std::round(std::acos(std::clamp(fz / d, -1.0, 1.0)) * kCentiDeg), 0.0, 18000.0));
  s.phi = static_cast<std::uint16_t>(std::round(phi) >= 36000.0 ? 0.0 : std::round(phi));
  return s;
}
}  // namespace

int reencode_points(std::span<const std::uint8_t> packet, std::uint8_t pcl_data_type, StreamPackets& out) {
  out.count = 0;
  if (packet.size() < lv::kHeaderSize) return 0;
  const std::uint8_t* b = packet.data();
  const std::uint16_t n = lv::le::u16(b + lv::kOffDotNum);
  if (b[lv::kOffDataType] != static_cast<std::uint8_t>(lv::DataType::kCartesianHigh) || n == 0 ||
      n > lv::kPointsPerPacket || packet.size() != lv::kHeaderSize + n * lv::kCartesianHighSize)
    return 0;
  lv::EncodeHeader h;
  h.time_interval = lv::le::u16(b + lv::kOffTimeInterval);
  h.udp_cnt = lv::le::u16(b + lv::kOffUdpCnt);
  h.frame_cnt = b[lv::kOffFrameCnt];
  h.time_type = b[lv::kOffTimeType];
  h.timestamp_ns = lv::le::u64(b + lv::kOffTimestamp);
  h.write_crc = lv::le::u32(b + lv::kOffCrc32) != 0;
  const std::uint8_t* d = b + lv::kHeaderSize;
  auto at = [&](std::size_t i, std::size_t off) { return lv::le::i32(d + i * lv::kCartesianHighSize + off); };
  auto byte = [&](std::size_t i, std::size_t off) { return d[i * lv::kCartesianHighSize + off]; };

  switch (pcl_data_type) {
    case 1:
      std::memcpy(out.buf[0].data(), b, packet.size());
      out.len[0] = packet.size();
      return out.count = 1;
    case 2: {
      std::array<lv::CartesianLowRaw, lv::kPointsPerPacket> p{};
      for (std::size_t i = 0; i < n; ++i) p[i] = {to_cm(at(i, 0)), to_cm(at(i, 4)), to_cm(at(i, 8)), byte(i, 12), byte(i, 13)};
      out.len[0] = lv::encode_cartesian_low(h, std::span(p.data(), n), out.buf[0]);
      return out.count = out.len[0] > 0 ? 1 : 0;
    }
    case 3: {
      std::array<lv::SphericalRaw, lv::kPointsPerPacket> p{};
      for (std::size_t i = 0; i < n; ++i) p[i] = to_spherical(at(i, 0), at(i, 4), at(i, 8), byte(i, 12), byte(i, 13));
      out.len[0] = lv::encode_spherical(h, std::span(p.data(), n), out.buf[0]);
      return out.count = out.len[0] > 0 ? 1 : 0;
    }
    case kPclDualReturn:
      break;
    default:
      return 0;
  }
  // Dual return: shots [0, 48) and [48, n) in two packets; point i of the source is at
  // t = timestamp + i * time_interval / n, so each half keeps that spacing.
  const std::size_t halves = n > kDualReturnPerPacket ? 2 : 1;
  for (std::size_t k = 0; k < halves; ++k) {
    const std::size_t first = k * kDualReturnPerPacket;
    const std::size_t m = std::min<std::size_t>(kDualReturnPerPacket, n - first);
    std::uint8_t* o = out.buf[k].data();
    const std::size_t len = lv::kHeaderSize + m * kDualReturnSize;
    std::memcpy(o, b, lv::kHeaderSize);
    lv::le::put16(o + lv::kOffLength, static_cast<std::uint16_t>(len));
    // time_interval is last minus first over n points: m of them span m / n of it (0.1 us units).
    lv::le::put16(o + lv::kOffTimeInterval, static_cast<std::uint16_t>(h.time_interval * m / n));
    lv::le::put16(o + lv::kOffDotNum, static_cast<std::uint16_t>(m));
    lv::le::put16(o + lv::kOffUdpCnt, static_cast<std::uint16_t>(2 * h.udp_cnt + k));
    o[lv::kOffDataType] = kPclDualReturn;
    lv::le::put64(o + lv::kOffTimestamp,
                  h.timestamp_ns + static_cast<std::uint64_t>(h.time_interval) * static_cast<std::uint64_t>(lv::kTimeIntervalUnitNs) * first / n);
    for (std::size_t i = 0; i < m; ++i) {
      const std::uint8_t* src = d + (first + i) * lv::kCartesianHighSize;
      std::uint8_t* dst = o + lv::kHeaderSize + i * kDualReturnSize;
      std::memcpy(dst, src, lv::kCartesianHighSize);       // return 1
      std::memcpy(dst + 14, src, lv::kCartesianHighSize);  // return 2
    }
    lv::le::put32(o + lv::kOffCrc32, h.write_crc ? lv::crc32(std::span<const std::uint8_t>(o + lv::kOffTimestamp, len - lv::kOffTimestamp)) : 0u);
    out.len[k] = len;
  }
  return out.count = static_cast<int>(halves);
}

}  // namespace irbl::app
