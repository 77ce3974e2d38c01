// The fake MID-360's control port against the requests the unmodified Livox-SDK2 sends
// (tests/livox/data/sdk2_handshake_frames.txt): every request of the recorded bring-up is fed to
// the fake's request handler and every field of every reply is checked against the MID-360
// protocol (frame header, DetectionData, 0x0100 ret_code/error_key, 0x0101 key/value lists with
// the lengths of the protocol's key table and the values SDK2 set before). Also: the refusal
// codes, the 0x0102 push, and the point stream re-encoded per pcl_data_type (dual return too).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fake_sensor_control.hpp"
#include "fake_sensor_points.hpp"
#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/control_frame.hpp"
#include "irbl/hal/livox/crc.hpp"
#include "irbl/hal/livox/packet_encoder.hpp"
#include "irbl/hal/livox/packet_parser.hpp"

using namespace irbl;
using namespace irbl::app;
namespace lv = irbl::hal::livox;
using Bytes = std::vector<std::uint8_t>;

namespace {

struct RecordedFrame {
  bool request = false;
  std::string from, to;
  Bytes bytes;
};

std::vector<RecordedFrame> load_frames() {
  std::ifstream in(IRBL_SDK2_FRAMES);
  std::vector<RecordedFrame> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string t, kind, hex;
    RecordedFrame f;
    ls >> t >> kind >> f.from >> f.to >> hex;
    f.request = kind == "REQ";
    for (std::size_t i = 0; i + 1 < hex.size(); i += 2)
      f.bytes.push_back(static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
    out.push_back(std::move(f));
  }
  return out;
}

Bytes hex(const std::string& h) {
  Bytes b;
  for (std::size_t i = 0; i + 1 < h.size(); i += 2) b.push_back(static_cast<std::uint8_t>(std::stoul(h.substr(i, 2), nullptr, 16)));
  return b;
}
Bytes cat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Value lengths of the MID-360 protocol's key table, written out here independently of the fake.
const std::map<std::uint16_t, std::size_t> kProtocolLength = {
    {0x0000, 1},  {0x0001, 1},  {0x0004, 12}, {0x0005, 8},  {0x0006, 8},  {0x0007, 8},  {0x0012, 24}, {0x0015, 20},
    {0x0016, 20}, {0x0017, 1},  {0x0018, 1},  {0x0019, 4},  {0x001A, 1},  {0x001C, 1},  {0x0021, 1},  {0x8000, 16},
    {0x8001, 64}, {0x8002, 4},  {0x8003, 4},  {0x8004, 4},  {0x8005, 6},  {0x8006, 1},  {0x8007, 4},  {0x8008, 4},
    {0x8009, 8},  {0x800A, 8},  {0x800B, 8},  {0x800C, 1},  {0x800E, 2},  {0x8010, 1},  {0x8011, 32}};

FakeSensorIdentity sensor_identity() {
  FakeSensorIdentity id;
  id.sn.fill('\0');
  std::memcpy(id.sn.data(), "TESTSN00000042", 14);
  id.ip = 0xC0A8010C;  // 192.168.1.12, the recorded sensor's address
  id.cmd_port = 56100;
  return id;
}

std::map<std::uint16_t, Bytes> kv_list(const std::uint8_t* p, std::size_t n, std::size_t size,
                                       std::vector<std::uint16_t>* order = nullptr) {
  std::map<std::uint16_t, Bytes> m;
  std::size_t off = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_LE(off + 4, size);
    if (off + 4 > size) break;
    const std::uint16_t k = lv::le::u16(p + off), len = lv::le::u16(p + off + 2);
    EXPECT_LE(off + 4 + len, size);
    m[k] = Bytes(p + off + 4, p + off + 4 + len);
    if (order) order->push_back(k);
    off += 4u + len;
  }
  EXPECT_EQ(off, size) << "bytes after the key/value list";
  return m;
}

// The request's key/value body (0x0100) or key list (0x0101).
std::map<std::uint16_t, Bytes> request_kv(const lv::CommandFrame& f) {
  return kv_list(f.data.data() + 4, lv::le::u16(f.data.data()), f.data.size() - 4);
}
std::vector<std::uint16_t> request_keys(const lv::CommandFrame& f) {
  std::vector<std::uint16_t> k;
  for (std::size_t i = 0; i < lv::le::u16(f.data.data()); ++i) k.push_back(lv::le::u16(f.data.data() + 4 + 2 * i));
  return k;
}

}  // namespace

TEST(FakeSensorControl, ReplaysSdk2BringUpAndAnswersEveryField) {
  const auto frames = load_frames();
  ASSERT_EQ(frames.size(), 69u);
  FakeSensorControl ctl(sensor_identity());
  std::map<std::uint16_t, Bytes> set_by_sdk;  // what SDK2 configured so far, key -> value
  std::map<std::uint16_t, int> requests_per_cmd;
  int fw_type_queries = 0, full_queries = 0;
  std::uint64_t now = 5'000'000'000;
  for (const RecordedFrame& rf : frames) {
    if (!rf.request) continue;
    lv::CommandFrame req;
    ASSERT_EQ(lv::parse_command(rf.bytes, req), lv::CommandStatus::kOk);
    ++requests_per_cmd[req.cmd_id];
    now += 1'000'000;
    std::array<std::uint8_t, lv::kCmdMaxLength> buf{};
    const std::size_t n = ctl.handle(rf.bytes, now, buf);
    ASSERT_GT(n, 0u) << "no reply to cmd " << req.cmd_id << " seq " << req.seq;
    // Frame header: sof, version, length, crc16 and crc32 checked by parse_command.
    lv::CommandFrame ack;
    ASSERT_EQ(lv::parse_command(std::span<const std::uint8_t>(buf.data(), n), ack), lv::CommandStatus::kOk);
    EXPECT_EQ(buf[0], 0xAA);
    EXPECT_EQ(buf[1], 0);
    EXPECT_EQ(lv::le::u16(buf.data() + 2), n);
    EXPECT_EQ(ack.seq, req.seq) << "the ACK echoes seq_num";
    EXPECT_EQ(ack.cmd_id, req.cmd_id);
    EXPECT_EQ(ack.cmd_type, lv::kCmdTypeAck);
    EXPECT_EQ(ack.sender, lv::kSenderLidar);
    for (int i = 12; i < 18; ++i) EXPECT_EQ(buf[static_cast<std::size_t>(i)], 0) << "rsvd";
    const std::uint8_t* d = ack.data.data();

    if (req.cmd_id == lv::kCmdDiscovery) {
      EXPECT_TRUE(req.data.empty());
      EXPECT_EQ(rf.to, "255.255.255.255:56000");
      ASSERT_EQ(ack.data.size(), 24u);  // DetectionData
      EXPECT_EQ(d[0], 0) << "ret_code";
      EXPECT_EQ(d[1], 9) << "dev_type MID-360";
      EXPECT_EQ(std::string(reinterpret_cast<const char*>(d + 2)), "TESTSN00000042");
      EXPECT_EQ(d[2 + 15], 0) << "sn NUL-terminated within 16 bytes";
      EXPECT_EQ(Bytes(d + 18, d + 22), (Bytes{192, 168, 1, 12})) << "lidar_ip";
      EXPECT_EQ(lv::le::u16(d + 22), 56100) << "cmd_port: SDK2 sends its configuration there";
    } else if (req.cmd_id == lv::kCmdParamConfig) {
      EXPECT_EQ(rf.to, "192.168.1.12:56100");
      ASSERT_EQ(ack.data.size(), 3u);
      EXPECT_EQ(d[0], 0) << "ret_code";
      EXPECT_EQ(lv::le::u16(d + 1), 0) << "error_key";
      for (const auto& [k, v] : request_kv(req)) set_by_sdk[k] = v;
    } else if (req.cmd_id == lv::kCmdQuery) {
      EXPECT_EQ(rf.to, "192.168.1.12:56100");
      const auto keys = request_keys(req);
      ASSERT_GE(ack.data.size(), 3u);
      EXPECT_EQ(d[0], 0) << "ret_code";
      ASSERT_EQ(lv::le::u16(d + 1), keys.size()) << "every key SDK2 asks is answered";
      std::vector<std::uint16_t> order;
      const auto values = kv_list(d + 3, keys.size(), ack.data.size() - 3, &order);
      EXPECT_EQ(order, keys) << "answered in the order asked";
      for (const std::uint16_t k : keys) {
        ASSERT_TRUE(kProtocolLength.count(k)) << std::hex << k;
        EXPECT_EQ(values.at(k).size(), kProtocolLength.at(k)) << std::hex << k;
      }
      if (keys == std::vector<std::uint16_t>{0x8010}) {
        ++fw_type_queries;
        // SDK2's QueryFwTypeCallback: first key 0x8010, length 1, non-zero = application firmware.
        EXPECT_EQ(lv::le::u16(d + 3), 0x8010);
        EXPECT_EQ(lv::le::u16(d + 5), 1);
        EXPECT_EQ(d[7], 1);
      } else {
        ++full_queries;
        for (const auto& [k, v] : set_by_sdk) {
          if (k == 0x0021) continue;  // esc mode: SDK2 does not ask it back
          EXPECT_EQ(values.at(k), v) << "key " << std::hex << k << " reads back what SDK2 set";
        }
        EXPECT_EQ(values.at(0x0004), (Bytes{192, 168, 1, 12, 255, 255, 255, 0, 0, 0, 0, 0}));
        EXPECT_EQ(std::string(reinterpret_cast<const char*>(values.at(0x8000).data())), "TESTSN00000042");
        EXPECT_EQ(values.at(0x8006), Bytes{0x01}) << "cur_work_state SAMPLING after 0x001A = 1";
        EXPECT_EQ(lv::le::u64(values.at(0x8009).data()), now) << "local_time_now";
        EXPECT_EQ(values.at(0x8010), Bytes{0x01});
        EXPECT_EQ(values.at(0x800E), (Bytes{0, 0})) << "lidar_diag_status normal";
        EXPECT_EQ(values.at(0x8011), Bytes(32, 0)) << "no diagnostic codes";
      }
    } else {
      ADD_FAILURE() << "SDK2 sent cmd " << req.cmd_id;
    }
  }
  // The bring-up as SDK2 performs it: discovery every second, the firmware-type query (resent 11
  // times against the recorded sensor that refused it), one 0x0100 with the host addresses, the
  // sample's esc mode / work mode / data type, and one query of 30 keys.
  EXPECT_EQ(requests_per_cmd[lv::kCmdDiscovery], 10);
  EXPECT_EQ(fw_type_queries, 12);
  EXPECT_EQ(full_queries, 1);
  EXPECT_EQ(requests_per_cmd[lv::kCmdParamConfig], 4);
  EXPECT_EQ(set_by_sdk.at(0x0005), hex("e001010589db88db")) << "pushes to 224.1.1.5:56201 from 56200";
  EXPECT_EQ(set_by_sdk.at(0x0006), hex("e0010105eddbecdb")) << "points to 224.1.1.5:56301 from 56300";
  EXPECT_EQ(set_by_sdk.at(0x0007), hex("e001010551dc50dc")) << "IMU to 224.1.1.5:56401 from 56400";
  EXPECT_EQ(set_by_sdk.at(0x0000), Bytes{kPclDualReturn});
  // The state the stream follows.
  const FakeSensorParams& p = ctl.params();
  EXPECT_EQ(p.point.ip, 0xE0010105u);
  EXPECT_EQ(p.point.host_port, 56301);
  EXPECT_EQ(p.imu.host_port, 56401);
  EXPECT_EQ(p.push.host_port, 56201);
  EXPECT_EQ(p.pcl_data_type, kPclDualReturn);
  EXPECT_EQ(p.cur_work_state, kStateSampling);
  EXPECT_EQ(p.esc_mode, 1);
  EXPECT_EQ(ctl.counters().refused, 0u);
  EXPECT_EQ(ctl.counters().bad_frames, 0u);
}

// The recorded test sensor's ACKs are not requests: the fake ignores them (no reply).
TEST(FakeSensorControl, IgnoresAcksAndCorruptFrames) {
  FakeSensorControl ctl(sensor_identity());
  std::array<std::uint8_t, lv::kCmdMaxLength> buf{};
  int acks = 0;
  for (const RecordedFrame& rf : load_frames()) {
    if (rf.request) continue;
    ++acks;
    EXPECT_EQ(ctl.handle(rf.bytes, 0, buf), 0u);
  }
  EXPECT_EQ(acks, 42);
  Bytes bad = hex("aa00180002000000000000000000000000000a9200000000");
  bad[4] ^= 1;  // header CRC no longer matches
  EXPECT_EQ(ctl.handle(bad, 0, buf), 0u);
  EXPECT_EQ(ctl.counters().bad_frames, 43u);
  EXPECT_EQ(ctl.counters().discovery, 0u);
}

namespace {
Bytes request(std::uint16_t cmd, const Bytes& body, std::uint32_t seq = 7) {
  lv::CommandFrame f;
  f.seq = seq;
  f.cmd_id = cmd;
  f.data = body;
  Bytes out(lv::kCmdMaxLength);
  out.resize(lv::encode_command(f, out));
  return out;
}
struct Ack {
  std::uint8_t ret = 0xFF;
  std::uint16_t second = 0xFFFF;  // error_key (0x0100) or key_num (0x0101)
  Bytes data;
};
Ack send(FakeSensorControl& ctl, std::uint16_t cmd, const Bytes& body) {
  std::array<std::uint8_t, lv::kCmdMaxLength> buf{};
  const Bytes req = request(cmd, body);
  const std::size_t n = ctl.handle(req, 0, buf);
  lv::CommandFrame f;
  Ack a;
  if (n == 0 || lv::parse_command(std::span<const std::uint8_t>(buf.data(), n), f) != lv::CommandStatus::kOk) return a;
  a.data.assign(f.data.begin(), f.data.end());
  a.ret = f.data.empty() ? 0xFF : f.data[0];
  if (f.data.size() >= 3) a.second = lv::le::u16(f.data.data() + 1);
  return a;
}
}  // namespace

// Refusals carry the protocol's return codes and the failing key, and change nothing.
TEST(FakeSensorControl, RefusalsNameTheKeyAndChangeNothing) {
  FakeSensorControl ctl(sensor_identity());
  // {key_num, rsvd, 0x001A = 1 (valid), <bad item>}
  auto with_bad = [](const Bytes& item) {
    Bytes b = hex("02000000" "1a000100" "01");
    b.insert(b.end(), item.begin(), item.end());
    return b;
  };
  struct Case {
    const char* what;
    Bytes body;
    std::uint8_t ret;
    std::uint16_t key;
  } cases[] = {
      {"unknown key", with_bad(hex("3412" "0100" "00")), 0x20, 0x1234},
      {"read-only key", with_bad(cat(hex("0080" "1000"), Bytes(16, 'x'))), 0x22, 0x8000},
      {"wrong length", with_bad(hex("0000" "0200" "0100")), 0x23, 0x0000},
      {"value out of range", with_bad(hex("0000" "0100" "07")), 0x03, 0x0000},
      {"work mode out of range", with_bad(hex("1a00" "0100" "05")), 0x03, 0x001A},
      {"item runs past the body", with_bad(hex("0000" "0500" "01")), 0x24, 0},
      {"key_num larger than the list", hex("03000000" "1a000100" "01"), 0x24, 0},
      {"bytes after key_num items", hex("01000000" "1a000100" "01" "ff"), 0x24, 0},
      {"no key_num", hex("01"), 0x24, 0},
  };
  for (const Case& c : cases) {
    const Ack a = send(ctl, lv::kCmdParamConfig, c.body);
    EXPECT_EQ(a.ret, c.ret) << c.what;
    EXPECT_EQ(a.second, c.key) << c.what;
    EXPECT_EQ(a.data.size(), 3u) << c.what;
    EXPECT_EQ(ctl.params().cur_work_state, kStateIdle) << c.what << ": the valid key was not applied either";
  }
  EXPECT_EQ(ctl.counters().refused, std::size(cases));
  // The valid request alone is applied.
  const Ack ok = send(ctl, lv::kCmdParamConfig, hex("01000000" "1a000100" "01"));
  EXPECT_EQ(ok.ret, 0);
  EXPECT_EQ(ok.second, 0);
  EXPECT_EQ(ctl.params().cur_work_state, kStateSampling);
  // Queries: a key list shorter than key_num is refused; unknown keys are left out.
  EXPECT_EQ(send(ctl, lv::kCmdQuery, hex("02000000" "1080")).ret, 0x24);
  const Ack q = send(ctl, lv::kCmdQuery, hex("02000000" "3412" "1080"));
  EXPECT_EQ(q.ret, 0);
  EXPECT_EQ(q.second, 1);
  EXPECT_EQ(q.data, hex("00" "0100" "1080" "0100" "01"));
  // Another command: ret_code 1 (failure); reboot is acknowledged.
  EXPECT_EQ(send(ctl, 0x0201, Bytes(16, 0)).ret, 0x01);
  EXPECT_EQ(send(ctl, 0x0200, hex("6400")).ret, 0x00);
}

// 0x0102: a REQ from the sensor with its own sequence, key_num then every key it knows, values
// as 0x0101 gives them.
TEST(FakeSensorControl, PushCarriesEveryKeyWithItsOwnSequence) {
  FakeSensorControl ctl(sensor_identity());
  (void)send(ctl, lv::kCmdParamConfig, hex("02000000" "0500" "0800" "c0a80105" "89db" "88db" "1a000100" "01"));
  for (std::uint32_t i = 0; i < 3; ++i) {
    std::array<std::uint8_t, lv::kCmdMaxLength> buf{};
    const std::size_t n = ctl.push(123456789, buf);
    lv::CommandFrame f;
    ASSERT_EQ(lv::parse_command(std::span<const std::uint8_t>(buf.data(), n), f), lv::CommandStatus::kOk);
    EXPECT_EQ(f.cmd_id, 0x0102);
    EXPECT_EQ(f.cmd_type, lv::kCmdTypeReq);
    EXPECT_EQ(f.sender, lv::kSenderLidar);
    EXPECT_EQ(f.seq, i);
    const std::size_t keys = lv::le::u16(f.data.data());
    EXPECT_EQ(keys, kProtocolLength.size());
    EXPECT_EQ(lv::le::u16(f.data.data() + 2), 0) << "rsvd";
    const auto values = kv_list(f.data.data() + 4, keys, f.data.size() - 4);
    for (const auto& [k, len] : kProtocolLength) {
      ASSERT_TRUE(values.count(k)) << std::hex << k;
      EXPECT_EQ(values.at(k).size(), len) << std::hex << k;
    }
    EXPECT_EQ(values.at(0x0005), hex("c0a8010589db88db"));
    EXPECT_EQ(values.at(0x8006), Bytes{0x01});
    EXPECT_EQ(lv::le::u64(values.at(0x8009).data()), 123456789u);
  }
  EXPECT_EQ(ctl.counters().pushes, 3u);
}

// The point stream in each configured data type: the same shots, per the protocol's layouts.
TEST(FakeSensorPoints, ReencodedPerPclDataType) {
  std::array<lv::CartesianHighRaw, 96> pts{};
  for (std::size_t i = 0; i < pts.size(); ++i)
    pts[i] = {static_cast<std::int32_t>(1000 + 37 * i), static_cast<std::int32_t>(-2000 + 11 * i),
              static_cast<std::int32_t>(i % 7 == 0 ? 0 : 500), static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i & 3)};
  pts[5] = {0, 0, 0, 0, 0};  // a "no return" shot
  lv::EncodeHeader h;
  h.time_interval = 4800;  // 480 us over the packet
  h.udp_cnt = 1000;
  h.frame_cnt = 3;
  h.time_type = 1;
  h.timestamp_ns = 7'000'000'000;
  std::array<std::uint8_t, lv::kMaxPacketSize> src{};
  const std::size_t n = lv::encode_cartesian_high(h, pts, src);
  ASSERT_EQ(n, 1380u);
  const std::span<const std::uint8_t> in(src.data(), n);
  StreamPackets out;

  ASSERT_EQ(reencode_points(in, 1, out), 1);
  EXPECT_EQ(Bytes(out.buf[0].begin(), out.buf[0].begin() + static_cast<std::ptrdiff_t>(out.len[0])), Bytes(in.begin(), in.end()));

  lv::PacketDecoder dec(lv::CrcMode::kRequire);
  lv::ParsedPacket orig, conv;
  ASSERT_EQ(dec.decode(in, orig), lv::ParseStatus::kOk);
  for (const std::uint8_t type : {std::uint8_t{2}, std::uint8_t{3}}) {
    ASSERT_EQ(reencode_points(in, type, out), 1) << int(type);
    lv::PacketDecoder d2(lv::CrcMode::kRequire);
    ASSERT_EQ(d2.decode(std::span<const std::uint8_t>(out.buf[0].data(), out.len[0]), conv), lv::ParseStatus::kOk) << int(type);
    EXPECT_EQ(conv.header.data_type, type);
    EXPECT_EQ(conv.header.udp_cnt, 1000);
    EXPECT_EQ(conv.header.timestamp_ns, h.timestamp_ns);
    ASSERT_EQ(conv.count, orig.count);
    for (std::size_t i = 0; i < orig.count; ++i) {
      // cm rounding: 5 mm; spherical: 1 mm depth and 0.005 deg at up to 4 m, about 0.4 mm.
      const float tol = type == 2 ? 0.0051F : 0.0015F;
      EXPECT_NEAR(conv.points[i].x, orig.points[i].x, tol) << int(type) << " " << i;
      EXPECT_NEAR(conv.points[i].y, orig.points[i].y, tol) << int(type) << " " << i;
      EXPECT_NEAR(conv.points[i].z, orig.points[i].z, tol) << int(type) << " " << i;
      EXPECT_EQ(conv.points[i].reflectivity, orig.points[i].reflectivity);
      EXPECT_EQ(conv.points[i].t_ns, orig.points[i].t_ns);
    }
  }

  // Dual return (0x11): two packets of 48 shots x 28 bytes, both returns = the captured shot.
  ASSERT_EQ(reencode_points(in, kPclDualReturn, out), 2);
  for (std::size_t k = 0; k < 2; ++k) {
    const std::uint8_t* b = out.buf[k].data();
    ASSERT_EQ(out.len[k], 1380u);
    EXPECT_EQ(b[0], 0) << "version";
    EXPECT_EQ(lv::le::u16(b + 1), 1380) << "length";
    EXPECT_EQ(lv::le::u16(b + 3), 2400) << "time_interval: half the packet's";
    EXPECT_EQ(lv::le::u16(b + 5), 48) << "dot_num";
    EXPECT_EQ(lv::le::u16(b + 7), 2000 + k) << "udp_cnt";
    EXPECT_EQ(b[9], 3) << "frame_cnt";
    EXPECT_EQ(b[10], 0x11) << "data_type";
    EXPECT_EQ(b[11], 1) << "time_type";
    EXPECT_EQ(lv::le::u64(b + 28), h.timestamp_ns + k * 240'000) << "timestamp of shot 48k";
    EXPECT_EQ(lv::le::u32(b + 24), lv::crc32(std::span<const std::uint8_t>(b + 28, 1380 - 28))) << "crc32";
    for (std::size_t i = 0; i < 48; ++i) {
      const lv::CartesianHighRaw& s = pts[48 * k + i];
      const std::uint8_t* r = b + 36 + 28 * i;
      for (const std::size_t ret : {std::size_t{0}, std::size_t{14}}) {
        EXPECT_EQ(lv::le::i32(r + ret), s.x);
        EXPECT_EQ(lv::le::i32(r + ret + 4), s.y);
        EXPECT_EQ(lv::le::i32(r + ret + 8), s.z);
        EXPECT_EQ(r[ret + 12], s.reflectivity);
        EXPECT_EQ(r[ret + 13], s.tag);
      }
    }
  }
  // Our parser reads the fake's dual-return packets back: 48 shots x 2 returns, each the source
  // point, at the source point's time (the fake's encoder and the parser are written apart).
  for (std::size_t k = 0; k < 2; ++k) {
    lv::PacketDecoder d2(lv::CrcMode::kRequire);
    ASSERT_EQ(d2.decode(std::span<const std::uint8_t>(out.buf[k].data(), out.len[k]), conv), lv::ParseStatus::kOk);
    ASSERT_EQ(conv.count, 96);
    for (std::size_t i = 0; i < 96; ++i) {
      const lv::Point& o = orig.points[48 * k + i / 2];
      const lv::Point& c = conv.points[i];
      EXPECT_EQ(c.x, o.x);
      EXPECT_EQ(c.y, o.y);
      EXPECT_EQ(c.z, o.z);
      EXPECT_EQ(c.reflectivity, o.reflectivity);
      EXPECT_EQ(c.tag, o.tag);
      EXPECT_EQ(c.t_ns, o.t_ns) << k << " " << i;
    }
  }
  // Not a type-1 packet, or a data type the sensor does not have: nothing to send.
  EXPECT_EQ(reencode_points(std::span<const std::uint8_t>(out.buf[0].data(), out.len[0]), 1, out), 0);
  EXPECT_EQ(reencode_points(in, 7, out), 0);
}
