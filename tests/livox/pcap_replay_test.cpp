// Replay of the committed synthetic capture (hil/captures/forest_flight.pcap): every point of the
// ground truth (written by the synthesiser, cross-checked by hil/captures/check_capture.py with
// Python's struct/zlib) comes out of the parser + assembler; the same capture replayed twice gives
// identical frames; pacing follows capture time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "irbl/hal/livox/point_checksum.hpp"
#include "irbl/hal/replay/livox_pcap_replay.hpp"
#include "irbl/hal/replay/pcap_file.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

using namespace irbl::hal;
using irbl::hal::livox::PointChecksum;

namespace {
const std::string kCapture = std::string(IRBL_HIL_CAPTURES) + "/forest_flight.pcap";
const std::string kTruth = std::string(IRBL_HIL_CAPTURES) + "/forest_flight.truth.json";

nlohmann::json truth() {
  std::ifstream in(kTruth);
  return nlohmann::json::parse(in);
}

struct ReplayDigest {
  PointChecksum points;
  std::uint64_t frames = 0;
  std::uint64_t frame_hash = 14695981039346656037ull;  // FNV-1a over stamps, counts and points
  std::uint64_t imu = 0;
};

void mix(std::uint64_t& h, const void* p, std::size_t n) {
  const auto* b = static_cast<const std::uint8_t*>(p);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
}

ReplayDigest replay_all(replay::LivoxPcapReplay& r) {
  ReplayDigest d;
  auto drain = [&]() {
    while (const LidarFrame* f = r.acquire_next_frame()) {
      ++d.frames;
      mix(d.frame_hash, &f->stamp_ns, sizeof f->stamp_ns);
      mix(d.frame_hash, &f->count, sizeof f->count);
      mix(d.frame_hash, f->points, f->count * sizeof(LidarPoint));
      for (std::uint32_t i = 0; i < f->count; ++i) d.points.add_metres(f->points[i].x, f->points[i].y, f->points[i].z);
      r.release_frame(f);
    }
    ImuSample s;
    while (r.poll(s)) ++d.imu;
  };
  while (r.pump_frame()) drain();
  drain();
  return d;
}
}  // namespace

TEST(LivoxPcapReplay, EveryPointOfTheGroundTruthArrives) {
  const nlohmann::json t = truth();
  replay::LivoxPcapReplay r;
  replay::LivoxReplayConfig cfg;
  cfg.path = kCapture;
  ASSERT_TRUE(replay::parse_ipv4(t["sensor_ip"].get<std::string>().c_str(), cfg.sensor_ip));
  cfg.crc = livox::CrcMode::kRequire;
  std::string err;
  ASSERT_TRUE(r.open(cfg, &err)) << err;
  const ReplayDigest d = replay_all(r);
  EXPECT_EQ(d.points.count, t["points"].get<std::uint64_t>());
  EXPECT_EQ(d.points.sum_x_mm, t["sum_x_mm"].get<std::int64_t>());
  EXPECT_EQ(d.points.sum_y_mm, t["sum_y_mm"].get<std::int64_t>());
  EXPECT_EQ(d.points.sum_z_mm, t["sum_z_mm"].get<std::int64_t>());
  char fnv[24];
  std::snprintf(fnv, sizeof fnv, "0x%016llx", static_cast<unsigned long long>(d.points.fnv1a));
  EXPECT_EQ(std::string(fnv), t["fnv1a"].get<std::string>());
  EXPECT_EQ(d.frames, t["windows"].size());
  EXPECT_EQ(d.imu, t["imu_packets"].get<std::uint64_t>());
  EXPECT_EQ(r.decoder().rejected(), 0u);
  EXPECT_EQ(r.decoder().gaps, 0u);
  EXPECT_EQ(r.decoder().accepted, t["point_packets"].get<std::uint64_t>() + t["imu_packets"].get<std::uint64_t>());
  EXPECT_EQ(r.assembler().points_late + r.assembler().points_no_buffer + r.assembler().points_frame_full, 0u);
  EXPECT_EQ(r.assembler().points_no_return, t["rays"].get<std::uint64_t>() - t["points"].get<std::uint64_t>());
  // Capture time: the clock ends at the last record; frames are stamped on it.
  EXPECT_EQ(r.clock().now_ns(), t["last_record_ns"].get<std::int64_t>());
  EXPECT_GE(r.last_frame_ns(), t["first_record_ns"].get<std::int64_t>());
}

TEST(LivoxPcapReplay, SameCaptureTwiceGivesIdenticalFrames) {
  replay::LivoxPcapReplay r;
  replay::LivoxReplayConfig cfg;
  cfg.path = kCapture;
  cfg.deskew = true;
  std::string err;
  ASSERT_TRUE(r.open(cfg, &err)) << err;
  const ReplayDigest a = replay_all(r);
  ASSERT_TRUE(r.restart(&err)) << err;
  const ReplayDigest b = replay_all(r);
  EXPECT_GT(a.frames, 10u);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.frame_hash, b.frame_hash);
  EXPECT_EQ(a.points, b.points);
}

TEST(LivoxPcapReplay, ForeignSensorAndPortsAreCounted) {
  replay::LivoxPcapReplay r;
  replay::LivoxReplayConfig cfg;
  cfg.path = kCapture;
  ASSERT_TRUE(replay::parse_ipv4("192.168.1.99", cfg.sensor_ip));
  std::string err;
  ASSERT_TRUE(r.open(cfg, &err)) << err;
  const ReplayDigest d = replay_all(r);
  EXPECT_EQ(d.frames, 0u);
  EXPECT_EQ(r.counters().foreign_sensor, r.counters().records);
  cfg.sensor_ip = 0;
  cfg.point_port = 1;
  cfg.imu_port = 2;
  ASSERT_TRUE(r.open(cfg, &err)) << err;
  (void)replay_all(r);
  EXPECT_EQ(r.counters().other_port, r.counters().records);
}

TEST(LivoxPcapReplay, PacedPumpFollowsCaptureTime) {
  const nlohmann::json t = truth();
  replay::LivoxPcapReplay r;
  replay::LivoxReplayConfig cfg;
  cfg.path = kCapture;
  std::string err;
  ASSERT_TRUE(r.open(cfg, &err)) << err;
  const std::int64_t t0 = t["first_record_ns"].get<std::int64_t>();
  ASSERT_TRUE(r.pump_paced(250'000'000, 2.0));  // 0.25 s of wall time at 2x = 0.5 s of capture
  EXPECT_GE(r.clock().now_ns(), t0 + 500'000'000);
  EXPECT_LT(r.clock().now_ns(), t0 + 501'000'000);  // at most one packet past the target
  EXPECT_FALSE(r.pump_paced(10'000'000'000, 1.0));  // the rest of the capture, then the end
  EXPECT_TRUE(r.finished());
}

TEST(LivoxPcapReplay, MissingFileIsATypedError) {
  replay::LivoxPcapReplay r;
  replay::LivoxReplayConfig cfg;
  cfg.path = "/nonexistent/x.pcap";
  std::string err;
  EXPECT_FALSE(r.open(cfg, &err));
  EXPECT_NE(err.find("cannot read"), std::string::npos);
}

TEST(PcapReader, MemoryCaptureReadsLikeTheFile) {
  // open_memory (what the fuzz target uses) gives the same records as open(), rewind included.
  std::ifstream in(kCapture, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  replay::PcapReader file, memory;
  ASSERT_TRUE(file.open(kCapture));
  ASSERT_TRUE(memory.open_memory(bytes));
  std::int64_t ta = 0, tb = 0;
  std::span<const std::uint8_t> a, b;
  std::size_t records = 0;
  while (file.next(ta, a)) {
    ASSERT_TRUE(memory.next(tb, b)) << records;
    ASSERT_EQ(ta, tb);
    ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end()));
    ++records;
  }
  EXPECT_FALSE(memory.next(tb, b));
  EXPECT_GT(records, 10u);
  ASSERT_TRUE(memory.rewind());
  ASSERT_TRUE(memory.next(tb, b));
  std::string err;
  EXPECT_FALSE(memory.open_memory({}, &err));
  EXPECT_NE(err.find("empty capture"), std::string::npos) << err;
  EXPECT_FALSE(memory.open_memory(std::span(bytes).first(10), &err));  // shorter than the file header
}

TEST(PcapReader, TimeStampsAreUnsignedSecondsAndASecondFraction) {
  // libpcap reads the record seconds as int32: 2^31 s (year 2038) came out negative, and a
  // fraction of a second of 2^31 ns was taken as it was (the fuzzer found both). Built here with
  // the pcap layout: nanosecond magic, version 2.4, snaplen, Ethernet; then 16-byte record headers.
  std::vector<std::uint8_t> b;
  auto u32 = [&b](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  u32(0xA1B23C4D);
  u32(0x00040002);
  u32(0);
  u32(0);
  u32(65535);
  u32(1);
  const std::uint8_t frame[14] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 0x08, 0x00};
  for (const std::uint32_t fraction : {7u, 0x80000000u}) {
    u32(0x80000000u);  // seconds
    u32(fraction);
    u32(sizeof frame);
    u32(sizeof frame);
    b.insert(b.end(), frame, frame + sizeof frame);
  }
  replay::PcapReader r;
  ASSERT_TRUE(r.open_memory(b));
  std::int64_t stamp = 0;
  std::span<const std::uint8_t> f;
  ASSERT_TRUE(r.next(stamp, f));
  EXPECT_EQ(stamp, (std::int64_t{1} << 31) * 1'000'000'000 + 7);
  EXPECT_FALSE(r.next(stamp, f));
  EXPECT_NE(r.error().find("corrupt record time stamp"), std::string::npos) << r.error();
}

TEST(UdpFrame, BuildParseRoundTripAndRejects) {
  replay::UdpEndpoints ep;
  ep.src_ip = 0x0A000001;
  ep.dst_ip = 0x0A000002;
  ep.src_port = 56300;
  ep.dst_port = 56301;
  ep.src_mac = {2, 0, 0, 0, 0, 1};
  const std::uint8_t payload[5] = {1, 2, 3, 4, 5};
  std::uint8_t buf[100];
  const std::size_t n = replay::build_udp_frame(ep, 7, payload, buf);
  ASSERT_EQ(n, 42u + 5u);
  replay::UdpEndpoints back;
  std::span<const std::uint8_t> pl;
  ASSERT_EQ(replay::parse_udp_frame(std::span<const std::uint8_t>(buf, n), back, pl), replay::FrameStatus::kOk);
  EXPECT_EQ(back.src_ip, ep.src_ip);
  EXPECT_EQ(back.dst_port, 56301);
  ASSERT_EQ(pl.size(), 5u);
  EXPECT_EQ(std::memcmp(pl.data(), payload, 5), 0);
  buf[14 + 8] ^= 1;  // TTL byte: IP header checksum no longer matches
  EXPECT_EQ(replay::parse_udp_frame(std::span<const std::uint8_t>(buf, n), back, pl), replay::FrameStatus::kBadIpChecksum);
  buf[14 + 8] ^= 1;
  EXPECT_EQ(replay::parse_udp_frame(std::span<const std::uint8_t>(buf, 30), back, pl), replay::FrameStatus::kTruncated);
  buf[12] = 0x86;  // IPv6 ethertype
  EXPECT_EQ(replay::parse_udp_frame(std::span<const std::uint8_t>(buf, n), back, pl), replay::FrameStatus::kNotIpv4);
  std::uint32_t ip = 0;
  EXPECT_TRUE(replay::parse_ipv4("192.168.1.12", ip));
  EXPECT_EQ(ip, 0xC0A8010Cu);
  EXPECT_FALSE(replay::parse_ipv4("192.168.1", ip));
  EXPECT_FALSE(replay::parse_ipv4("192.168.1.256", ip));
}
