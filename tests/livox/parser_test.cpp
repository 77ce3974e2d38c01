// Parser against hand-built packets (tests/livox/packet_bytes.hpp, from the A2/A3 tables) whose
// CRCs were computed independently with Python's zlib.crc32 over bytes [28, length).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "alloc_guard.hpp"
#include "irbl/hal/livox/frame_assembler.hpp"
#include "irbl/hal/livox/packet_parser.hpp"
#include "packet_bytes.hpp"

using namespace irbl::hal::livox;
using livox_test::Bytes;

namespace {

// Type 1, two points, ts 1 s, time_interval 1000 (100 us), udp_cnt 7.
// python: zlib.crc32(hdr[28:] + data) == 0xf9bdebef
std::vector<std::uint8_t> type1_packet(std::uint32_t crc = 0xf9bdebefu) {
  Bytes d;
  d.i32(1000), d.i32(-2000), d.i32(3000), d.u8(10), d.u8(1);
  d.i32(-1), d.i32(0), d.i32(123456), d.u8(255), d.u8(0x30);
  Bytes p = livox_test::header(static_cast<std::uint16_t>(36 + d.b.size()), 1000, 2, 7, 1, 0, crc, 1'000'000'000);
  p.b.insert(p.b.end(), d.b.begin(), d.b.end());
  return p.b;
}

// Type 2, one point (150, -250, 5) x 10 mm, time_type 1, ts 5 ns. python crc32 == 0x944e49ef
std::vector<std::uint8_t> type2_packet() {
  Bytes d;
  d.i16(150), d.i16(-250), d.i16(5), d.u8(20), d.u8(2);
  Bytes p = livox_test::header(static_cast<std::uint16_t>(36 + d.b.size()), 0, 1, 0, 2, 1, 0x944e49efu, 5);
  p.b.insert(p.b.end(), d.b.begin(), d.b.end());
  return p.b;
}

std::vector<std::uint8_t> type3_packet(std::uint32_t depth, std::uint16_t theta, std::uint16_t phi) {
  Bytes d;
  d.u32(depth), d.u16(theta), d.u16(phi), d.u8(77), d.u8(0x05);
  Bytes p = livox_test::header(static_cast<std::uint16_t>(36 + d.b.size()), 0, 1, 0, 3, 0, 0, 0);
  p.b.insert(p.b.end(), d.b.begin(), d.b.end());
  return p.b;
}

// Type 0x11 (dual return), LivoxLidarDoubleEchoRawPoint per shot: x1, y1, z1 int32 mm, refl1,
// tag1, then x2, y2, z2, refl2, tag2 (28 bytes). Two shots, the second with no second return;
// time_interval 1000 (100 us), udp_cnt 4, ts 2 s. python: zlib.crc32(hdr[28:] + data) == 0xa7bb5cb4
std::vector<std::uint8_t> dual_packet(std::uint16_t shots = 2, std::uint32_t crc = 0xa7bb5cb4u) {
  Bytes d;
  d.i32(1000), d.i32(-2000), d.i32(3000), d.u8(10), d.u8(1);
  d.i32(1100), d.i32(-2100), d.i32(3150), d.u8(11), d.u8(2);
  d.i32(-5), d.i32(7), d.i32(123456), d.u8(255), d.u8(0x30);
  d.i32(0), d.i32(0), d.i32(0), d.u8(0), d.u8(0);
  for (std::uint16_t k = 2; k < shots; ++k)
    for (int r = 0; r < 2; ++r) d.i32(k), d.i32(r), d.i32(1), d.u8(0), d.u8(0);
  Bytes p = livox_test::header(static_cast<std::uint16_t>(36 + d.b.size()), 1000, shots, 4, 0x11, 0, crc, 2'000'000'000);
  p.b.insert(p.b.end(), d.b.begin(), d.b.end());
  return p.b;
}

std::vector<std::uint8_t> imu_packet(std::uint16_t udp) {
  Bytes d;
  d.f32(0.1f), d.f32(-0.2f), d.f32(0.3f), d.f32(0.0f), d.f32(0.5f), d.f32(-1.0f);
  Bytes p = livox_test::header(60, 0, 1, udp, 0, 0, 0, 42);
  p.b.insert(p.b.end(), d.b.begin(), d.b.end());
  return p.b;
}

ParseStatus parse(const std::vector<std::uint8_t>& b, CrcMode m, ParsedPacket& out) { return parse_packet(b, m, out); }

// An IMU packet with its own udp_cnt and timestamp (crc32 left 0: decode with kAllowZero).
std::vector<std::uint8_t> imu_at(std::uint16_t udp, std::uint64_t ts) {
  Bytes d;
  for (int k = 0; k < 6; ++k) d.f32(0.0f);
  Bytes p = livox_test::header(60, 0, 1, udp, 0, 0, 0, ts);
  p.b.insert(p.b.end(), d.b.begin(), d.b.end());
  return p.b;
}

}  // namespace

TEST(LivoxParser, CartesianHighKnownContentsAndCrc) {
  auto out = std::make_unique<ParsedPacket>();
  const auto pkt = type1_packet();
  ASSERT_EQ(pkt.size(), 36u + 2 * 14);
  ASSERT_EQ(parse(pkt, CrcMode::kRequire, *out), ParseStatus::kOk);
  EXPECT_EQ(out->crc, CrcOutcome::kVerified);
  EXPECT_EQ(out->header.udp_cnt, 7);
  ASSERT_EQ(out->count, 2);
  EXPECT_FLOAT_EQ(out->points[0].x, 1.0f);
  EXPECT_FLOAT_EQ(out->points[0].y, -2.0f);
  EXPECT_FLOAT_EQ(out->points[0].z, 3.0f);
  EXPECT_EQ(out->points[0].reflectivity, 10);
  EXPECT_EQ(out->points[0].tag, 1);
  EXPECT_FLOAT_EQ(out->points[1].x, -0.001f);
  EXPECT_FLOAT_EQ(out->points[1].z, 123.456f);
  EXPECT_EQ(out->points[1].reflectivity, 255);
  EXPECT_EQ(out->points[1].tag, 0x30);
  // t_i = ts + i * 1000 * 100 ns / 2
  EXPECT_EQ(out->points[0].t_ns, 1'000'000'000);
  EXPECT_EQ(out->points[1].t_ns, 1'000'050'000);
}

TEST(LivoxParser, CartesianLowKnownContents) {
  auto out = std::make_unique<ParsedPacket>();
  ASSERT_EQ(parse(type2_packet(), CrcMode::kRequire, *out), ParseStatus::kOk);
  ASSERT_EQ(out->count, 1);
  EXPECT_FLOAT_EQ(out->points[0].x, 1.5f);
  EXPECT_FLOAT_EQ(out->points[0].y, -2.5f);
  EXPECT_FLOAT_EQ(out->points[0].z, 0.05f);
  EXPECT_EQ(out->points[0].reflectivity, 20);
  EXPECT_EQ(out->header.time_type, 1);
  EXPECT_EQ(out->points[0].t_ns, 5);
}

TEST(LivoxParser, SphericalAnalyticDirections) {
  auto out = std::make_unique<ParsedPacket>();
  // zenith 90 deg, azimuth 90 deg, 2 m -> (0, 2, 0)
  ASSERT_EQ(parse(type3_packet(2000, 9000, 9000), CrcMode::kIgnore, *out), ParseStatus::kOk);
  EXPECT_NEAR(out->points[0].x, 0.0, 1e-6);
  EXPECT_NEAR(out->points[0].y, 2.0, 1e-6);
  EXPECT_NEAR(out->points[0].z, 0.0, 1e-6);
  EXPECT_EQ(out->points[0].reflectivity, 77);
  EXPECT_EQ(out->points[0].tag, 5);
  // zenith 0 -> straight up
  ASSERT_EQ(parse(type3_packet(1500, 0, 12345), CrcMode::kIgnore, *out), ParseStatus::kOk);
  EXPECT_NEAR(out->points[0].z, 1.5, 1e-6);
  // zenith 60, azimuth 180: (-r sin60, 0, r cos60)
  ASSERT_EQ(parse(type3_packet(10000, 6000, 18000), CrcMode::kIgnore, *out), ParseStatus::kOk);
  EXPECT_NEAR(out->points[0].x, -10.0 * std::sqrt(3.0) / 2.0, 1e-5);
  EXPECT_NEAR(out->points[0].y, 0.0, 1e-5);
  EXPECT_NEAR(out->points[0].z, 5.0, 1e-5);
}

TEST(LivoxParser, DualReturnKnownContentsAndCrc) {
  auto out = std::make_unique<ParsedPacket>();
  const auto pkt = dual_packet();
  ASSERT_EQ(pkt.size(), 36u + 2 * 28u);
  ASSERT_EQ(parse(pkt, CrcMode::kRequire, *out), ParseStatus::kOk);
  EXPECT_EQ(out->crc, CrcOutcome::kVerified);
  EXPECT_EQ(out->header.data_type, 0x11);
  EXPECT_EQ(out->header.dot_num, 2);
  EXPECT_FALSE(out->is_imu());
  ASSERT_EQ(out->count, 4);  // shot 0 first, shot 0 second, shot 1 first, shot 1 second
  const Point& a = out->points[0];
  EXPECT_FLOAT_EQ(a.x, 1.0f);
  EXPECT_FLOAT_EQ(a.y, -2.0f);
  EXPECT_FLOAT_EQ(a.z, 3.0f);
  EXPECT_EQ(a.reflectivity, 10);
  EXPECT_EQ(a.tag, 1);
  const Point& b = out->points[1];
  EXPECT_FLOAT_EQ(b.x, 1.1f);
  EXPECT_FLOAT_EQ(b.y, -2.1f);
  EXPECT_FLOAT_EQ(b.z, 3.15f);
  EXPECT_EQ(b.reflectivity, 11);
  EXPECT_EQ(b.tag, 2);
  EXPECT_FLOAT_EQ(out->points[2].x, -0.005f);
  EXPECT_FLOAT_EQ(out->points[2].z, 123.456f);
  EXPECT_EQ(out->points[2].reflectivity, 255);
  EXPECT_EQ(out->points[2].tag, 0x30);
  EXPECT_EQ(out->points[3].x, 0.0f);
  // Both returns of a shot at the shot's time: shot i at ts + i * 100 us / 2.
  EXPECT_EQ(out->points[0].t_ns, 2'000'000'000);
  EXPECT_EQ(out->points[1].t_ns, 2'000'000'000);
  EXPECT_EQ(out->points[2].t_ns, 2'000'050'000);
  EXPECT_EQ(out->points[3].t_ns, 2'000'050'000);
  EXPECT_EQ(parse(dual_packet(2, 0xa7bb5cb5u), CrcMode::kRequire, *out), ParseStatus::kBadCrc);

  // The assembler takes the three returns and skips shot 1's empty second one.
  auto fa = std::make_unique<FrameAssembler>();
  ASSERT_EQ(parse(pkt, CrcMode::kRequire, *out), ParseStatus::kOk);
  fa->add_packet(*out);
  fa->flush();
  const irbl::hal::LidarFrame* f = fa->acquire_next_frame();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->count, 3u);
  EXPECT_EQ(fa->counters().points_no_return, 1u);
  EXPECT_EQ(f->points[1].dt_ns, f->points[0].dt_ns);
  fa->release_frame(f);

  // 48 shots (1380 bytes, 96 returns) is the most a packet carries; 49 is a typed reject.
  ASSERT_EQ(parse(dual_packet(48), CrcMode::kIgnore, *out), ParseStatus::kOk);
  EXPECT_EQ(dual_packet(48).size(), kMaxPacketSize);
  EXPECT_EQ(out->count, 96);
  EXPECT_EQ(out->points[95].t_ns, 2'000'000'000 + 47 * 100'000 / 48);
  EXPECT_EQ(parse(dual_packet(49), CrcMode::kIgnore, *out), ParseStatus::kBadDotNum);
}

TEST(LivoxParser, ImuRecordUnits) {
  auto out = std::make_unique<ParsedPacket>();
  ASSERT_EQ(parse(imu_packet(0), CrcMode::kAllowZero, *out), ParseStatus::kOk);
  EXPECT_EQ(out->crc, CrcOutcome::kZeroAccepted);
  ASSERT_TRUE(out->is_imu());
  EXPECT_EQ(out->count, 0);
  EXPECT_EQ(out->imu.t_ns, 42);
  EXPECT_FLOAT_EQ(out->imu.gyro[0], 0.1f);
  EXPECT_FLOAT_EQ(out->imu.gyro[1], -0.2f);
  EXPECT_FLOAT_EQ(out->imu.gyro[2], 0.3f);
  EXPECT_FLOAT_EQ(out->imu.accel[1], static_cast<float>(0.5 * 9.80665));
  EXPECT_FLOAT_EQ(out->imu.accel[2], static_cast<float>(-9.80665));
}

TEST(LivoxParser, CrcModes) {
  auto out = std::make_unique<ParsedPacket>();
  auto bad = type1_packet(0xf9bdebefu ^ 1u);
  EXPECT_EQ(parse(bad, CrcMode::kRequire, *out), ParseStatus::kBadCrc);
  EXPECT_EQ(parse(bad, CrcMode::kAllowZero, *out), ParseStatus::kBadCrc);
  EXPECT_EQ(parse(bad, CrcMode::kIgnore, *out), ParseStatus::kOk);
  auto zero = type1_packet(0);
  EXPECT_EQ(parse(zero, CrcMode::kRequire, *out), ParseStatus::kBadCrc);
  EXPECT_EQ(parse(zero, CrcMode::kAllowZero, *out), ParseStatus::kOk);
  // A flipped data bit under a valid-looking CRC is caught.
  auto flipped = type1_packet();
  flipped[40] ^= 0x10;
  EXPECT_EQ(parse(flipped, CrcMode::kRequire, *out), ParseStatus::kBadCrc);
}

TEST(LivoxParser, TruncatedOversizedAndGarbageAreTypedRejects) {
  auto out = std::make_unique<ParsedPacket>();
  const auto good = type1_packet();
  for (std::size_t n = 0; n < good.size(); ++n) {
    std::vector<std::uint8_t> t(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    EXPECT_EQ(parse(t, CrcMode::kRequire, *out), ParseStatus::kBadLength) << n;
  }
  auto big = good;
  big.push_back(0);
  EXPECT_EQ(parse(big, CrcMode::kRequire, *out), ParseStatus::kBadLength);
  auto ver = good;
  ver[0] = 1;
  EXPECT_EQ(parse(ver, CrcMode::kRequire, *out), ParseStatus::kBadVersion);
  auto type = good;
  type[10] = 0x12;  // no such data type (A3: 0..3 and 0x11)
  EXPECT_EQ(parse(type, CrcMode::kIgnore, *out), ParseStatus::kUnknownType);
  type[10] = 0x11;  // dual return: 28 bytes a shot, so 28 data bytes are one shot, not two
  EXPECT_EQ(parse(type, CrcMode::kIgnore, *out), ParseStatus::kBadDotNum);
  auto dot = good;
  dot[5] = 3;  // dot_num 3 but 2 points of data
  EXPECT_EQ(parse(dot, CrcMode::kRequire, *out), ParseStatus::kBadDotNum);
  dot[5] = 0;
  EXPECT_EQ(parse(dot, CrcMode::kRequire, *out), ParseStatus::kBadDotNum);
  auto imu = imu_packet(0);
  imu[5] = 2;
  EXPECT_EQ(parse(imu, CrcMode::kIgnore, *out), ParseStatus::kBadDotNum);
  // Garbage: a pseudo-random stream cut into datagrams never parses and never crashes.
  std::uint32_t x = 99;
  for (int k = 0; k < 2000; ++k) {
    std::vector<std::uint8_t> g(static_cast<std::size_t>(k % 1500));
    for (auto& b : g) b = static_cast<std::uint8_t>((x = x * 1664525u + 1013904223u) >> 24);
    EXPECT_NE(parse(g, CrcMode::kRequire, *out), ParseStatus::kOk);
  }
}

TEST(LivoxParser, DecoderCountsEveryRejectAndTheSequence) {
  auto out = std::make_unique<ParsedPacket>();
  PacketDecoder dec(CrcMode::kAllowZero);
  auto with_cnt = [](std::uint16_t c) {
    auto p = imu_packet(c);
    return p;
  };
  EXPECT_EQ(dec.decode(with_cnt(10), *out), ParseStatus::kOk);
  EXPECT_EQ(dec.decode(with_cnt(11), *out), ParseStatus::kOk);
  EXPECT_EQ(dec.decode(with_cnt(11), *out), ParseStatus::kOutOfOrder);  // duplicate
  EXPECT_EQ(dec.decode(with_cnt(9), *out), ParseStatus::kOutOfOrder);   // stale
  EXPECT_EQ(dec.decode(with_cnt(15), *out), ParseStatus::kOk);          // 12,13,14 lost
  EXPECT_EQ(dec.decode(with_cnt(0), *out), ParseStatus::kOk);           // frame restart
  EXPECT_EQ(dec.decode(with_cnt(1), *out), ParseStatus::kOk);
  // The point stream has its own counter: udp_cnt 7 is fine after IMU 1.
  EXPECT_EQ(dec.decode(type1_packet(), *out), ParseStatus::kOk);
  auto bad = type1_packet(1);
  EXPECT_EQ(dec.decode(bad, *out), ParseStatus::kBadCrc);
  std::vector<std::uint8_t> shortp(10, 0);
  EXPECT_EQ(dec.decode(shortp, *out), ParseStatus::kBadLength);
  auto v = type1_packet();
  v[0] = 3;
  EXPECT_EQ(dec.decode(v, *out), ParseStatus::kBadVersion);
  v = type1_packet();
  v[10] = 9;
  EXPECT_EQ(dec.decode(v, *out), ParseStatus::kUnknownType);
  v = type1_packet();
  v[5] = 1;
  EXPECT_EQ(dec.decode(v, *out), ParseStatus::kBadDotNum);

  const ParserCounters& c = dec.counters();
  EXPECT_EQ(c.datagrams, 13u);
  EXPECT_EQ(c.accepted, 6u);
  EXPECT_EQ(c.out_of_order, 2u);
  EXPECT_EQ(c.gaps, 1u);
  EXPECT_EQ(c.lost_packets, 3u);
  EXPECT_EQ(c.restarts, 1u);
  EXPECT_EQ(c.bad_crc, 1u);
  EXPECT_EQ(c.bad_length, 1u);
  EXPECT_EQ(c.bad_version, 1u);
  EXPECT_EQ(c.unknown_type, 1u);
  EXPECT_EQ(c.bad_dot_num, 1u);
  EXPECT_EQ(c.zero_crc, 5u);  // the five accepted IMU packets carry crc32 = 0
  EXPECT_EQ(c.imu_records, 5u);
  EXPECT_EQ(c.points, 2u);
  EXPECT_EQ(c.accepted + c.rejected(), c.datagrams);
}

// udp_cnt starts again at every frame (A2): when a frame's first packets are lost, the next one
// has a lower udp_cnt but a newer timestamp, and starts the new frame; a lower udp_cnt with a
// timestamp not newer is a stale or duplicated packet; a clock more than 1 s back is a restart.
TEST(LivoxParser, FrameRestartWithItsFirstPacketsLost) {
  auto out = std::make_unique<ParsedPacket>();
  PacketDecoder dec(CrcMode::kAllowZero);
  const std::uint64_t t0 = 10'000'000'000, dt = 5'000'000;
  EXPECT_EQ(dec.decode(imu_at(206, t0), *out), ParseStatus::kOk);
  EXPECT_EQ(dec.decode(imu_at(207, t0 + dt), *out), ParseStatus::kOk);
  EXPECT_EQ(dec.decode(imu_at(3, t0 + 5 * dt), *out), ParseStatus::kOk);  // 0, 1, 2 of the next frame lost
  EXPECT_EQ(dec.counters().restarts, 1u);
  EXPECT_EQ(dec.counters().gaps, 1u);
  EXPECT_EQ(dec.counters().lost_packets, 3u);
  EXPECT_EQ(dec.decode(imu_at(4, t0 + 6 * dt), *out), ParseStatus::kOk);  // and the frame goes on
  EXPECT_EQ(dec.decode(imu_at(2, t0 + 6 * dt), *out), ParseStatus::kOutOfOrder) << "late, not newer";
  EXPECT_EQ(dec.decode(imu_at(4, t0 + 6 * dt), *out), ParseStatus::kOutOfOrder) << "a duplicate";
  EXPECT_EQ(dec.decode(imu_at(1, t0 - 2'000'000'000), *out), ParseStatus::kOk) << "the sensor's clock restarted";
  EXPECT_EQ(dec.counters().restarts, 2u);
  EXPECT_EQ(dec.counters().out_of_order, 2u);
  EXPECT_EQ(dec.counters().accepted, 5u);
}

TEST(LivoxParser, TimestampsBeyondAnyClockAreTypedRejects) {
  // A2's timestamp is a uint64 of ns; from kMaxTimestampNs (2^62 ns, 146 years) on, the per-point
  // times and the assembler's windows would overflow int64 (found by the fuzz smoke under UBSan).
  auto with_ts = [](std::vector<std::uint8_t> v, std::uint64_t ts) {
    for (std::size_t k = 0; k < 8; ++k) v[28 + k] = static_cast<std::uint8_t>(ts >> (8 * k));
    return v;
  };
  auto out = std::make_unique<ParsedPacket>();
  // The largest one taken: point 1 of 2 is half the 100 us interval later (A2), and the assembler
  // frames it without overflow (this test runs under UBSan, recover off, in the dev preset).
  const auto last_ok = with_ts(type1_packet(0), kMaxTimestampNs - 1);
  ASSERT_EQ(parse(last_ok, CrcMode::kIgnore, *out), ParseStatus::kOk);
  EXPECT_EQ(out->points[1].t_ns, static_cast<std::int64_t>(kMaxTimestampNs - 1) + 50'000);
  auto assembler = std::make_unique<FrameAssembler>();
  assembler->add_packet(*out);
  assembler->add_packet(*out);
  EXPECT_EQ(assembler->counters().points_late, 0u);
  for (const std::uint64_t ts : {kMaxTimestampNs, std::uint64_t{1} << 63, ~std::uint64_t{0}}) {
    EXPECT_EQ(parse(with_ts(type1_packet(0), ts), CrcMode::kIgnore, *out), ParseStatus::kBadTimestamp) << ts;
  }
  // The decoder counts it, and a reject counts as one.
  PacketDecoder dec(CrcMode::kIgnore);
  EXPECT_EQ(dec.decode(with_ts(type1_packet(0), ~std::uint64_t{0}), *out), ParseStatus::kBadTimestamp);
  EXPECT_EQ(dec.counters().bad_timestamp, 1u);
  EXPECT_EQ(dec.counters().rejected(), 1u);
  EXPECT_STREQ(to_string(ParseStatus::kBadTimestamp), "bad_timestamp");
}

TEST(LivoxParser, ParseDoesNotAllocate) {
  auto out = std::make_unique<ParsedPacket>();
  const auto pkt = type1_packet();
  PacketDecoder dec;
  irbl::test::AllocGuard guard;
  for (int i = 0; i < 100; ++i) (void)parse_packet(pkt, CrcMode::kRequire, *out);
  (void)dec.decode(pkt, *out);
  EXPECT_EQ(guard.allocations(), 0u);
}
