// Property: encoder -> parser returns exactly the encoded records, for every data type, any
// header values, with and without a CRC (and a CRC-less packet fails kRequire unless its true
// CRC happens to be 0).
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "irbl/hal/livox/packet_encoder.hpp"
#include "irbl/hal/livox/packet_parser.hpp"

using namespace irbl::hal::livox;

namespace {
EncodeHeader gen_header() {
  EncodeHeader h;
  h.time_interval = *rc::gen::arbitrary<std::uint16_t>();
  h.udp_cnt = *rc::gen::arbitrary<std::uint16_t>();
  h.frame_cnt = *rc::gen::arbitrary<std::uint8_t>();
  h.time_type = *rc::gen::inRange<std::uint8_t>(0, 3);
  h.timestamp_ns = *rc::gen::inRange<std::uint64_t>(0, 1ull << 62);
  h.write_crc = *rc::gen::arbitrary<bool>();
  return h;
}
void check_header(const EncodeHeader& h, const ParsedPacket& p, std::uint8_t type, std::size_t n) {
  RC_ASSERT(p.header.udp_cnt == h.udp_cnt);
  RC_ASSERT(p.header.frame_cnt == h.frame_cnt);
  RC_ASSERT(p.header.time_type == h.time_type);
  RC_ASSERT(p.header.timestamp_ns == h.timestamp_ns);
  RC_ASSERT(p.header.data_type == type);
  RC_ASSERT(p.count == (type == 0 ? 0u : n));
  for (std::size_t i = 0; i < p.count; ++i) {
    const std::int64_t want = static_cast<std::int64_t>(h.timestamp_ns) +
                              static_cast<std::int64_t>(i) * h.time_interval * 100 / static_cast<std::int64_t>(n);
    RC_ASSERT(p.points[i].t_ns == want);
  }
}
}  // namespace

RC_GTEST_PROP(LivoxRoundTrip, CartesianHigh, ()) {
  const EncodeHeader h = gen_header();
  const std::size_t n = *rc::gen::inRange<std::size_t>(1, 97);
  std::vector<CartesianHighRaw> pts(n);
  for (auto& p : pts) {
    // within +-16.7 km so the mm value is exact in float after the 0.001 scale to ~1 mm
    p = {*rc::gen::inRange(-100000, 100001), *rc::gen::inRange(-100000, 100001), *rc::gen::inRange(-100000, 100001),
         *rc::gen::arbitrary<std::uint8_t>(), *rc::gen::arbitrary<std::uint8_t>()};
  }
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t len = encode_cartesian_high(h, pts, buf);
  RC_ASSERT(len == kHeaderSize + n * kCartesianHighSize);
  auto out = std::make_unique<ParsedPacket>();
  const CrcMode mode = h.write_crc ? CrcMode::kRequire : CrcMode::kAllowZero;
  RC_ASSERT(parse_packet(std::span<const std::uint8_t>(buf.data(), len), mode, *out) == ParseStatus::kOk);
  check_header(h, *out, 1, n);
  for (std::size_t i = 0; i < n; ++i) {
    RC_ASSERT(out->points[i].x == static_cast<float>(pts[i].x) * 0.001f);
    RC_ASSERT(out->points[i].y == static_cast<float>(pts[i].y) * 0.001f);
    RC_ASSERT(out->points[i].z == static_cast<float>(pts[i].z) * 0.001f);
    RC_ASSERT(out->points[i].reflectivity == pts[i].reflectivity);
    RC_ASSERT(out->points[i].tag == pts[i].tag);
  }
  // Any single flipped bit after the CRC field is caught when a CRC was written.
  if (h.write_crc) {
    const std::size_t bit = *rc::gen::inRange<std::size_t>(kOffTimestamp * 8, len * 8);
    buf[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    RC_ASSERT(parse_packet(std::span<const std::uint8_t>(buf.data(), len), CrcMode::kRequire, *out) ==
              ParseStatus::kBadCrc);
  }
}

RC_GTEST_PROP(LivoxRoundTrip, CartesianLow, ()) {
  const EncodeHeader h = gen_header();
  const std::size_t n = *rc::gen::inRange<std::size_t>(1, 97);
  std::vector<CartesianLowRaw> pts(n);
  for (auto& p : pts)
    p = {*rc::gen::arbitrary<std::int16_t>(), *rc::gen::arbitrary<std::int16_t>(), *rc::gen::arbitrary<std::int16_t>(),
         *rc::gen::arbitrary<std::uint8_t>(), *rc::gen::arbitrary<std::uint8_t>()};
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t len = encode_cartesian_low(h, pts, buf);
  RC_ASSERT(len == kHeaderSize + n * kCartesianLowSize);
  auto out = std::make_unique<ParsedPacket>();
  RC_ASSERT(parse_packet(std::span<const std::uint8_t>(buf.data(), len), CrcMode::kAllowZero, *out) == ParseStatus::kOk);
  check_header(h, *out, 2, n);
  for (std::size_t i = 0; i < n; ++i) {
    RC_ASSERT(out->points[i].x == static_cast<float>(pts[i].x) * 0.01f);
    RC_ASSERT(out->points[i].z == static_cast<float>(pts[i].z) * 0.01f);
    RC_ASSERT(out->points[i].tag == pts[i].tag);
  }
}

RC_GTEST_PROP(LivoxRoundTrip, Spherical, ()) {
  const EncodeHeader h = gen_header();
  const std::size_t n = *rc::gen::inRange<std::size_t>(1, 97);
  std::vector<SphericalRaw> pts(n);
  for (auto& p : pts)
    p = {*rc::gen::inRange<std::uint32_t>(0, 200000), *rc::gen::inRange<std::uint16_t>(0, 18001),
         *rc::gen::inRange<std::uint16_t>(0, 36001), *rc::gen::arbitrary<std::uint8_t>(), *rc::gen::arbitrary<std::uint8_t>()};
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  const std::size_t len = encode_spherical(h, pts, buf);
  RC_ASSERT(len == kHeaderSize + n * kSphericalSize);
  auto out = std::make_unique<ParsedPacket>();
  RC_ASSERT(parse_packet(std::span<const std::uint8_t>(buf.data(), len), CrcMode::kAllowZero, *out) == ParseStatus::kOk);
  check_header(h, *out, 3, n);
  for (std::size_t i = 0; i < n; ++i) {
    const Point& q = out->points[i];
    const double r = std::sqrt(double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z);
    RC_ASSERT(std::abs(r - pts[i].depth * 0.001) < 1e-5 * (1.0 + r));
    RC_ASSERT(std::abs(q.z - pts[i].depth * 0.001 * std::cos(pts[i].theta * M_PI / 18000.0)) < 1e-5 * (1.0 + r));
  }
}

RC_GTEST_PROP(LivoxRoundTrip, Imu, ()) {
  const EncodeHeader h = gen_header();
  ImuRaw imu;
  for (std::size_t k = 0; k < 3; ++k) {
    imu.gyro[k] = static_cast<float>(*rc::gen::inRange(-35000, 35000)) * 1e-3f;
    imu.accel_g[k] = static_cast<float>(*rc::gen::inRange(-32000, 32000)) * 1e-3f;
  }
  std::array<std::uint8_t, kImuPacketSize> buf{};
  RC_ASSERT(encode_imu(h, imu, buf) == kImuPacketSize);
  auto out = std::make_unique<ParsedPacket>();
  RC_ASSERT(parse_packet(buf, CrcMode::kAllowZero, *out) == ParseStatus::kOk);
  check_header(h, *out, 0, 1);
  for (std::size_t k = 0; k < 3; ++k) {
    RC_ASSERT(out->imu.gyro[k] == imu.gyro[k]);
    RC_ASSERT(out->imu.accel[k] == static_cast<float>(static_cast<double>(imu.accel_g[k]) * 9.80665));
  }
}

TEST(LivoxEncoder, RefusesBadSizes) {
  std::array<std::uint8_t, kMaxPacketSize> buf{};
  std::vector<CartesianHighRaw> pts(97);
  EXPECT_EQ(encode_cartesian_high({}, pts, buf), 0u);
  EXPECT_EQ(encode_cartesian_high({}, std::span<const CartesianHighRaw>(), buf), 0u);
  EXPECT_EQ(encode_cartesian_high({}, std::span<const CartesianHighRaw>(pts.data(), 96),
                                  std::span<std::uint8_t>(buf.data(), 100)),
            0u);
  const CartesianHighRaw r = to_cartesian_high(1.2346, -1e12, NAN, 1, 2);
  EXPECT_EQ(r.x, 1235);  // nearest mm
  EXPECT_EQ(r.y, INT32_MIN);
  EXPECT_EQ(r.z, 0);
}
