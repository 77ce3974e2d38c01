// Live path on loopback: the fake sensor (app/livox) answers the control client's discovery and
// parameter commands, then streams the committed capture; the live receiver (recvmmsg, sensor-IP
// filter, parser, assembler) must deliver every point of the capture's ground truth. Also: no
// sensor -> typed kNoAnswer within the timeout; a foreign source is counted and dropped; datagrams
// and control replies from the sensor's address but not its point/IMU/command port are counted and
// dropped.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "fake_sensor.hpp"
#include "irbl/hal/linux/livox_control_client.hpp"
#include "irbl/hal/linux/livox_receiver.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/control_frame.hpp"
#include "irbl/hal/livox/packet_encoder.hpp"
#include "irbl/hal/livox/point_checksum.hpp"

using namespace irbl;
using namespace irbl::hal::linux_backend;
namespace livox = irbl::hal::livox;

namespace {
constexpr std::uint32_t kLo = 0x7F000001;  // 127.0.0.1
// Ports away from the real ones (A1) so a real sensor on this machine is not disturbed.
ControlPorts test_ports() { return ControlPorts{46000, 46001, 46100, 46101}; }
}  // namespace

TEST(LivoxControlClient, NoSensorIsATypedNoAnswer) {
  LivoxControlClient c;
  std::string msg;
  ASSERT_EQ(c.open(kLo, ControlPorts{46200, 46201, 46202, 46203}, &msg), ControlError::kOk) << msg;
  DiscoveredSensor s;
  // Each call returns at its timeout; a hang would be caught by the test's ctest timeout.
  EXPECT_EQ(c.discover(kLo, 200, s, &msg), ControlError::kNoAnswer);
  EXPECT_NE(msg.find("no discovery ACK"), std::string::npos) << msg;
  EXPECT_EQ(c.start_sampling(kLo, 100, &msg), ControlError::kNoAnswer);
}

TEST(LivoxLiveLoopback, ControlThenEveryPointOfTheCaptureArrives) {
  std::ifstream in(std::string(IRBL_HIL_CAPTURES) + "/forest_flight.truth.json");
  const nlohmann::json truth = nlohmann::json::parse(in);

  app::FakeSensorConfig fc;
  fc.ip = kLo;
  fc.ports = test_ports();
  fc.pcap = std::string(IRBL_HIL_CAPTURES) + "/forest_flight.pcap";
  fc.speed = 2.0;
  fc.src_point_port = 46300;
  fc.src_imu_port = 46400;
  fc.push_period_ms = 0;
  app::FakeSensor fake;
  std::string err;
  ASSERT_TRUE(fake.open(fc, &err)) << err;
  fake.start();

  MonotonicClock clock;
  LivoxReceiver rx;
  LivoxReceiverConfig rc;
  rc.host_ip = kLo;
  rc.point_port = 46301;
  rc.imu_port = 46401;
  rc.sensor_ip = kLo;
  rc.sensor_point_port = fc.src_point_port;
  rc.sensor_imu_port = fc.src_imu_port;
  rc.crc = livox::CrcMode::kRequire;
  rc.track_clock_steps = false;  // a replay at twice real time: its clock runs at half ours
  ASSERT_TRUE(rx.open(rc, clock, &err)) << err;
  rx.start();

  LivoxControlClient cc;
  ASSERT_EQ(cc.open(kLo, test_ports(), &err), ControlError::kOk) << err;
  DiscoveredSensor found;
  ASSERT_EQ(cc.discover(kLo, 2000, found, &err), ControlError::kOk) << err;
  EXPECT_EQ(found.ip, kLo);
  EXPECT_EQ(found.ret_code, 0);
  EXPECT_EQ(found.dev_type, 9);
  EXPECT_EQ(found.sn, fc.sn);
  EXPECT_EQ(found.lidar_ip, kLo);
  EXPECT_EQ(found.cmd_port, fc.ports.lidar_cmd);
  ASSERT_EQ(cc.set_host(found.ip, kLo, rc.point_port, rc.imu_port, 1000, &err), ControlError::kOk) << err;
  EXPECT_FALSE(fake.stats().sampling.load());
  ASSERT_EQ(cc.start_sampling(found.ip, 1000, &err), ControlError::kOk) << err;
  EXPECT_TRUE(fake.stats().sampling.load());

  livox::PointChecksum got;
  std::uint64_t imu = 0;
  auto drain = [&]() {
    while (const hal::LidarFrame* f = rx.acquire_next_frame()) {
      for (std::uint32_t i = 0; i < f->count; ++i) got.add_metres(f->points[i].x, f->points[i].y, f->points[i].z);
      rx.release_frame(f);
    }
    hal::ImuSample s;
    while (rx.poll(s)) ++imu;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fake.stats().done_streaming && std::chrono::steady_clock::now() < deadline) {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // last datagrams in flight
  rx.stop();
  drain();
  fake.stop();
  ASSERT_TRUE(fake.stats().done_streaming.load());
  const std::uint64_t sent = fake.stats().sent.load();
  EXPECT_EQ(sent, truth["point_packets"].get<std::uint64_t>() + truth["imu_packets"].get<std::uint64_t>());
  EXPECT_EQ(rx.counters().datagrams.load(), sent) << "datagrams lost on loopback";
  EXPECT_EQ(got.count, truth["points"].get<std::uint64_t>());
  EXPECT_EQ(got.sum_x_mm, truth["sum_x_mm"].get<std::int64_t>());
  EXPECT_EQ(got.sum_y_mm, truth["sum_y_mm"].get<std::int64_t>());
  EXPECT_EQ(got.sum_z_mm, truth["sum_z_mm"].get<std::int64_t>());
  EXPECT_EQ(imu, truth["imu_packets"].get<std::uint64_t>());
  EXPECT_EQ(rx.decoder().bad_crc + rx.decoder().out_of_order + rx.decoder().gaps, 0u);
  EXPECT_EQ(rx.counters().wrong_port.load(), 0u);
  EXPECT_GT(rx.counters().batches.load(), 0u);
  EXPECT_NE(rx.counters().last_kernel_stamp_ns.load(), 0);  // SO_TIMESTAMPNS delivered stamps
  EXPECT_GT(rx.last_frame_ns(), 0);
}

TEST(LivoxLiveLoopback, ForeignSourceIsCountedAndDropped) {
  MonotonicClock clock;
  LivoxReceiver rx;
  LivoxReceiverConfig rc;
  rc.host_ip = kLo;
  rc.point_port = 46501;
  rc.imu_port = 46502;
  rc.sensor_ip = 0x7F000002;  // expects 127.0.0.2; we send from 127.0.0.1
  std::string err;
  ASSERT_TRUE(rx.open(rc, clock, &err)) << err;
  std::array<std::uint8_t, livox::kMaxPacketSize> pkt{};
  const livox::CartesianHighRaw p[1] = {{1000, 0, 0, 1, 0}};
  const std::size_t n = livox::encode_cartesian_high({}, p, pkt);
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(rc.point_port);
  to.sin_addr.s_addr = htonl(kLo);
  for (int i = 0; i < 5; ++i) ASSERT_EQ(::sendto(fd, pkt.data(), n, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), static_cast<ssize_t>(n));
  std::uint8_t big[3000] = {};
  ASSERT_EQ(::sendto(fd, big, sizeof big, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), static_cast<ssize_t>(sizeof big));
  ::close(fd);
  int got = 0;
  for (int k = 0; k < 50 && got < 6; ++k) got += rx.poll_once(20);
  EXPECT_EQ(got, 6);
  EXPECT_EQ(rx.counters().foreign_sensor.load(), 6u);
  EXPECT_EQ(rx.decoder().datagrams, 0u);
  // Same datagrams from the right source (any source port): accepted; the oversized one is
  // truncated, not parsed.
  LivoxReceiver rx2;
  rc.sensor_ip = kLo;
  rc.sensor_point_port = 0;
  rc.sensor_imu_port = 0;
  rc.point_port = 46503;
  rc.imu_port = 46504;
  ASSERT_TRUE(rx2.open(rc, clock, &err)) << err;
  const int fd2 = ::socket(AF_INET, SOCK_DGRAM, 0);
  to.sin_port = htons(rc.point_port);
  ASSERT_EQ(::sendto(fd2, pkt.data(), n, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), static_cast<ssize_t>(n));
  ASSERT_EQ(::sendto(fd2, big, sizeof big, 0, reinterpret_cast<sockaddr*>(&to), sizeof to), static_cast<ssize_t>(sizeof big));
  ::close(fd2);
  got = 0;
  for (int k = 0; k < 50 && got < 2; ++k) got += rx2.poll_once(20);
  EXPECT_EQ(rx2.decoder().accepted, 1u);
  EXPECT_EQ(rx2.counters().truncated.load(), 1u);
}

namespace {
int udp_from(std::uint16_t port) {  // a sender bound to 127.0.0.1:port (0 = an ephemeral port)
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  const int one = 1;
  (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(kLo);
  EXPECT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  return fd;
}
void send_lo(int fd, std::uint16_t port, std::span<const std::uint8_t> b) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(kLo);
  ASSERT_EQ(::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to), static_cast<ssize_t>(b.size()));
}
}  // namespace

// The receiver takes points only from the sensor's point port and IMU only from its IMU port
// (SDK2 does the same with 56300 / 56400); anything else from the sensor's address is wrong_port.
TEST(LivoxReceiver, SourcePortsAreChecked) {
  MonotonicClock clock;
  LivoxReceiver rx;
  LivoxReceiverConfig rc;
  rc.host_ip = kLo;
  rc.point_port = 46601;
  rc.imu_port = 46602;
  rc.sensor_ip = kLo;
  rc.sensor_point_port = 46610;
  rc.sensor_imu_port = 46611;
  std::string err;
  ASSERT_TRUE(rx.open(rc, clock, &err)) << err;
  std::array<std::uint8_t, livox::kMaxPacketSize> pts{};
  const livox::CartesianHighRaw p[1] = {{1000, 0, 0, 1, 0}};
  livox::EncodeHeader meta;
  const std::size_t np = livox::encode_cartesian_high(meta, p, pts);
  std::array<std::uint8_t, livox::kImuPacketSize> imu{};
  const std::size_t ni = livox::encode_imu(meta, livox::ImuRaw{{0, 0, 0.1F}, {0, 0, 1.0F}}, imu);
  ASSERT_GT(np, 0u);
  ASSERT_GT(ni, 0u);

  const int from_point = udp_from(rc.sensor_point_port), from_imu = udp_from(rc.sensor_imu_port), stray = udp_from(0);
  send_lo(stray, rc.point_port, std::span(pts.data(), np));           // wrong port: ephemeral
  send_lo(from_imu, rc.point_port, std::span(pts.data(), np));        // wrong port: the IMU port
  send_lo(stray, rc.imu_port, std::span(imu.data(), ni));             // wrong port: ephemeral
  send_lo(from_point, rc.imu_port, std::span(imu.data(), ni));        // wrong port: the point port
  send_lo(from_point, rc.point_port, std::span(pts.data(), np));      // right
  send_lo(from_imu, rc.imu_port, std::span(imu.data(), ni));          // right
  for (int fd : {from_point, from_imu, stray}) ::close(fd);
  int got = 0;
  for (int k = 0; k < 50 && got < 6; ++k) got += rx.poll_once(20);
  EXPECT_EQ(got, 6);
  EXPECT_EQ(rx.counters().datagrams.load(), 6u);
  EXPECT_EQ(rx.counters().wrong_port.load(), 4u);
  EXPECT_EQ(rx.counters().foreign_sensor.load(), 0u);
  EXPECT_EQ(rx.decoder().datagrams, 2u);  // only the two from the right ports reach the parser
  EXPECT_EQ(rx.decoder().accepted, 2u);
  EXPECT_EQ(rx.decoder().imu_records, 1u);
  EXPECT_EQ(rx.decoder().points, 1u);
}

// The control client takes an ACK only from the sensor's command port: the same valid ACK from
// another port of the sensor's address is dropped and counted, and the request times out.
TEST(LivoxControlClient, AckFromAnotherPortIsDropped) {
  const ControlPorts ports{46700, 46701, 46702, 46703};
  for (const bool right_port : {false, true}) {
    LivoxControlClient c;
    std::string msg;
    ASSERT_EQ(c.open(kLo, ports, &msg), ControlError::kOk) << msg;
    const int sensor_cmd = udp_from(ports.lidar_cmd), other = udp_from(0);
    std::thread answer([&] {
      std::array<std::uint8_t, 1500> rx{}, tx{};
      pollfd pf{sensor_cmd, POLLIN, 0};
      if (::poll(&pf, 1, 2000) <= 0) return;
      const ssize_t r = ::recv(sensor_cmd, rx.data(), rx.size(), 0);
      livox::CommandFrame req;
      if (r <= 0 || livox::parse_command(std::span<const std::uint8_t>(rx.data(), static_cast<std::size_t>(r)), req) !=
                        livox::CommandStatus::kOk)
        return;
      const std::uint8_t ok[3] = {0, 0, 0};
      livox::CommandFrame ack;
      ack.seq = req.seq;
      ack.cmd_id = req.cmd_id;
      ack.cmd_type = livox::kCmdTypeAck;
      ack.sender = livox::kSenderLidar;
      ack.data = ok;
      const std::size_t n = livox::encode_command(ack, tx);
      send_lo(right_port ? sensor_cmd : other, ports.host_cmd, std::span(tx.data(), n));
    });
    const ControlError e = c.start_sampling(kLo, 300, &msg);
    answer.join();
    ::close(sensor_cmd);
    ::close(other);
    if (right_port) {
      EXPECT_EQ(e, ControlError::kOk) << msg;
      EXPECT_EQ(c.wrong_port_replies(), 0u);
    } else {
      EXPECT_EQ(e, ControlError::kBadReply) << msg;
      EXPECT_EQ(c.wrong_port_replies(), 1u);
      EXPECT_EQ(c.bad_replies(), 0u);
    }
  }
}

TEST(LivoxReceiver, BindFailureIsReported) {
  MonotonicClock clock;
  LivoxReceiver rx;
  LivoxReceiverConfig rc;
  rc.host_ip = 0x0A0B0C0D;  // 10.11.12.13: not an address of this machine
  std::string err;
  EXPECT_FALSE(rx.open(rc, clock, &err));
  EXPECT_NE(err.find("bind 10.11.12.13"), std::string::npos) << err;
}

namespace {
using Bytes = std::vector<std::uint8_t>;
Bytes from_hex(const std::string& h) {
  Bytes b;
  for (std::size_t i = 0; i + 1 < h.size(); i += 2) b.push_back(static_cast<std::uint8_t>(std::stoul(h.substr(i, 2), nullptr, 16)));
  return b;
}
// One datagram on fd within timeout_ms (empty on timeout).
Bytes recv_frame(int fd, int timeout_ms, sockaddr_in* from = nullptr) {
  pollfd pf{fd, POLLIN, 0};
  if (::poll(&pf, 1, timeout_ms) <= 0) return {};
  Bytes b(2048);
  sockaddr_in f{};
  socklen_t fl = sizeof f;
  const ssize_t r = ::recvfrom(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&f), &fl);
  b.resize(r > 0 ? static_cast<std::size_t>(r) : 0);
  if (from) *from = f;
  return b;
}
Bytes frame(std::uint32_t seq, std::uint16_t cmd, std::uint8_t type, std::uint8_t sender, const Bytes& data) {
  livox::CommandFrame f;
  f.seq = seq;
  f.cmd_id = cmd;
  f.cmd_type = type;
  f.sender = sender;
  f.data = data;
  Bytes out(livox::kCmdMaxLength);
  out.resize(livox::encode_command(f, out));
  return out;
}
}  // namespace

// The sensor's side played against our client with Livox-SDK2's recorded frames
// (tests/livox/data/sdk2_handshake_frames.txt): the recorded test sensor's complete discovery ACK,
// the ACK layout of 0x0100, a push arriving on the command port; and our requests checked byte for
// byte against what SDK2 sends for the same settings.
TEST(LivoxControlClient, AgainstTheSensorSideOfTheSdk2Exchange) {
  // Recorded: 192.168.1.12:56000 -> 192.168.1.5:56000, DetectionData with sn SHIM0000000001.
  const Bytes detection = from_hex(
      "aa0030000000000000000101000000000000ebccc945b3b200095348494d303030303030303030310000c0a8010c24db");
  // Recorded SDK2 requests: 0x0100 {0x0006, 0x0007} items and 0x0100 {0x001a = 1}.
  const Bytes sdk_point_item = from_hex("06000800e0010105eddbecdb"), sdk_imu_item = from_hex("07000800e001010551dc50dc");
  const Bytes sdk_work_mode = from_hex("aa002100120000000001000000000000000061636fd5e7ad010000001a00010001");
  livox::CommandFrame sdk_wm;
  ASSERT_EQ(livox::parse_command(sdk_work_mode, sdk_wm), livox::CommandStatus::kOk);

  const ControlPorts ports{46800, 46802, 46801, 46803};
  const int s_disc = udp_from(ports.discovery), s_cmd = udp_from(ports.lidar_cmd);
  std::atomic<int> step{0};
  std::string sensor_error;
  std::thread sensor([&] {
    sockaddr_in host{};
    Bytes req = recv_frame(s_disc, 2000, &host);
    livox::CommandFrame f;
    if (livox::parse_command(req, f) != livox::CommandStatus::kOk || f.cmd_id != 0 || f.cmd_type != 0 || f.sender != 0 ||
        !f.data.empty() || req.size() != 24) {
      sensor_error = "discovery request differs from SDK2's";
      return;
    }
    (void)::sendto(s_disc, detection.data(), detection.size(), 0, reinterpret_cast<sockaddr*>(&host), sizeof host);
    step = 1;
    req = recv_frame(s_cmd, 2000, &host);  // set_host
    if (livox::parse_command(req, f) != livox::CommandStatus::kOk || f.cmd_id != 0x0100) {
      sensor_error = "no 0x0100 after discovery";
      return;
    }
    const Bytes body(f.data.begin(), f.data.end());
    Bytes want = from_hex("02000000");
    want.insert(want.end(), sdk_point_item.begin(), sdk_point_item.end());
    want.insert(want.end(), sdk_imu_item.begin(), sdk_imu_item.end());
    if (body != want) {
      sensor_error = "0x0100 host addresses differ from SDK2's layout";
      return;
    }
    // A push (REQ from the LiDAR) on the command port first: not the ACK, the client keeps waiting.
    const Bytes push = frame(0, 0x0102, 0, 1, from_hex("00000000"));
    (void)::sendto(s_cmd, push.data(), push.size(), 0, reinterpret_cast<sockaddr*>(&host), sizeof host);
    const Bytes ack = frame(f.seq, 0x0100, 1, 1, from_hex("000000"));  // ret_code 0, error_key 0
    (void)::sendto(s_cmd, ack.data(), ack.size(), 0, reinterpret_cast<sockaddr*>(&host), sizeof host);
    step = 2;
    req = recv_frame(s_cmd, 2000, &host);  // start_sampling
    if (livox::parse_command(req, f) != livox::CommandStatus::kOk || f.cmd_id != 0x0100 ||
        Bytes(f.data.begin(), f.data.end()) != Bytes(sdk_wm.data.begin(), sdk_wm.data.end())) {
      sensor_error = "0x0100 work mode differs from SDK2's";
      return;
    }
    const Bytes refuse = frame(f.seq, 0x0100, 1, 1, from_hex("011a00"));  // ret_code 1, error_key 0x001A
    (void)::sendto(s_cmd, refuse.data(), refuse.size(), 0, reinterpret_cast<sockaddr*>(&host), sizeof host);
    step = 3;
  });

  LivoxControlClient c;
  std::string msg;
  ASSERT_EQ(c.open(kLo, ports, &msg), ControlError::kOk) << msg;
  DiscoveredSensor found;
  EXPECT_EQ(c.discover(kLo, 2000, found, &msg), ControlError::kOk) << msg;
  EXPECT_EQ(found.ip, kLo);
  EXPECT_EQ(found.ret_code, 0);
  EXPECT_EQ(found.dev_type, 9);
  EXPECT_EQ(found.sn, "SHIM0000000001");
  EXPECT_EQ(found.lidar_ip, 0xC0A8010Cu);
  EXPECT_EQ(found.cmd_port, 56100);
  EXPECT_EQ(c.set_host(kLo, 0xE0010105, 56301, 56401, 1000, &msg), ControlError::kOk) << msg;
  EXPECT_EQ(c.bad_replies(), 1u) << "the push on the command port";
  EXPECT_EQ(c.start_sampling(kLo, 1000, &msg), ControlError::kRefused);
  EXPECT_NE(msg.find("ret_code 1"), std::string::npos) << msg;
  sensor.join();
  ::close(s_disc);
  ::close(s_cmd);
  EXPECT_EQ(step.load(), 3) << sensor_error;
  EXPECT_TRUE(sensor_error.empty()) << sensor_error;
}

// The sensor clock steps 2 s ahead (a PTP re-sync) in the middle of an IMU stream at 200 Hz: two
// samples are stamped off their arrival and dropped, the third re-anchors the offset, and the IMU
// stamps the attitude group and the failsafe see go on on our clock, never 2 s in the future.
TEST(LivoxReceiver, SensorClockStepOnTheImuStreamIsReanchored) {
  struct TestClock final : hal::Clock {
    std::int64_t t = 10'000'000'000;
    [[nodiscard]] std::int64_t now_ns() const override { return t; }
  } clock;
  LivoxReceiver rx;
  LivoxReceiverConfig rc;
  rc.host_ip = kLo;
  rc.point_port = 46701;
  rc.imu_port = 46702;
  rc.sensor_ip = kLo;
  rc.sensor_point_port = 0;
  rc.sensor_imu_port = 0;
  std::string err;
  ASSERT_TRUE(rx.open(rc, clock, &err)) << err;
  const int fd = udp_from(0);
  std::vector<std::int64_t> stamps;
  constexpr std::int64_t kPeriod = 5'000'000;
  for (int i = 0; i < 40; ++i) {
    livox::EncodeHeader h;
    h.udp_cnt = static_cast<std::uint16_t>(i);
    h.timestamp_ns = static_cast<std::uint64_t>(77'000'000'000 + i * kPeriod + (i >= 20 ? 2'000'000'000 : 0));
    std::array<std::uint8_t, livox::kMaxPacketSize> pkt{};
    const std::size_t n = livox::encode_imu(h, livox::ImuRaw{{0.0F, 0.0F, 0.0F}, {0.0F, 0.0F, 1.0F}}, pkt);
    clock.t = 10'000'000'000 + i * kPeriod;  // it arrives as it is stamped
    send_lo(fd, rc.imu_port, std::span<const std::uint8_t>(pkt.data(), n));
    for (int k = 0; k < 50 && rx.poll_once(20) == 0; ++k) {
    }
    hal::ImuSample s;
    while (rx.poll(s)) stamps.push_back(s.stamp_ns);
  }
  ::close(fd);
  std::vector<std::int64_t> want;
  for (int i = 0; i < 40; ++i) {
    if (i != 20 && i != 21) want.push_back(10'000'000'000 + i * kPeriod);
  }
  EXPECT_EQ(stamps, want);
  EXPECT_EQ(rx.assembler().time_steps, 1u);
  EXPECT_EQ(rx.assembler().last_time_step_ns, 2'000'000'000);
  EXPECT_EQ(rx.assembler().packets_time_suspect, 2u);
}

// The fake as SDK2 configures it (0x0100 as in the recorded bring-up, on loopback): points in
// dual-return packets to the configured point address, IMU to the IMU address, pushes to the push
// address from the push port.
TEST(LivoxLiveLoopback, FakeStreamsWhatTheHostConfigured) {
  std::ifstream in(std::string(IRBL_HIL_CAPTURES) + "/forest_flight.truth.json");
  const nlohmann::json truth = nlohmann::json::parse(in);
  app::FakeSensorConfig fc;
  fc.ip = kLo;
  fc.ports = ControlPorts{46900, 46901, 46910, 46911};
  fc.pcap = std::string(IRBL_HIL_CAPTURES) + "/forest_flight.pcap";
  fc.speed = 1.0;
  fc.src_point_port = 46920;
  fc.src_imu_port = 46921;
  fc.src_push_port = 46922;
  fc.push_period_ms = 100;
  app::FakeSensor fake;
  std::string err;
  ASSERT_TRUE(fake.open(fc, &err)) << err;
  const int host_cmd = udp_from(46911), pts = udp_from(46931), imu = udp_from(46932), push = udp_from(46933);
  const int big = 16 << 20;
  for (int fd : {pts, imu})
    if (::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &big, sizeof big) != 0)
      (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
  fake.start();
  // {0x0000 = 0x11, 0x0005/6/7 = 127.0.0.1 and our ports, 0x001A = 1}
  const Bytes body = from_hex("05000000" "00000100" "11"
                              "05000800" "7f000001" "55b7" "4ab7"  // pushes to 46933 from 46922
                              "06000800" "7f000001" "53b7" "48b7"  // points to 46931 from 46920
                              "07000800" "7f000001" "54b7" "49b7"  // IMU to 46932 from 46921
                              "1a000100" "01");
  const Bytes req = frame(42, 0x0100, 0, 0, body);
  send_lo(host_cmd, fc.ports.lidar_cmd, req);
  livox::CommandFrame ack;
  const Bytes ack_bytes = recv_frame(host_cmd, 2000);
  ASSERT_EQ(livox::parse_command(ack_bytes, ack), livox::CommandStatus::kOk);
  EXPECT_EQ(ack.seq, 42u);
  EXPECT_EQ(Bytes(ack.data.begin(), ack.data.end()), from_hex("000000"));

  std::uint64_t point_datagrams = 0, imu_datagrams = 0, pushes = 0, bad = 0, points = 0;
  auto drain = [&](int wait_ms) {
    pollfd pf[3] = {{pts, POLLIN, 0}, {imu, POLLIN, 0}, {push, POLLIN, 0}};
    if (::poll(pf, 3, wait_ms) <= 0) return;
    for (;;) {
      std::uint8_t b[2048];
      sockaddr_in from{};
      socklen_t fl = sizeof from;
      ssize_t r = ::recvfrom(pts, b, sizeof b, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &fl);
      if (r <= 0) break;
      ++point_datagrams;
      if (r != 1380 || b[10] != 0x11 || livox::le::u16(b + 5) != 48 || ntohs(from.sin_port) != fc.src_point_port) ++bad;
      for (std::size_t i = 0; i < 48; ++i)  // count shots with a return, as the capture's truth does
        if (livox::le::i32(b + 36 + 28 * i) != 0 || livox::le::i32(b + 40 + 28 * i) != 0 || livox::le::i32(b + 44 + 28 * i) != 0)
          ++points;
    }
    for (std::uint8_t b[2048]; ::recv(imu, b, sizeof b, MSG_DONTWAIT) > 0;) ++imu_datagrams;
    for (std::uint8_t b[2048]; ::recv(push, b, sizeof b, MSG_DONTWAIT) > 0;) {
      livox::CommandFrame f;
      if (livox::parse_command(std::span<const std::uint8_t>(b, 1400).first(livox::le::u16(b + 2)), f) ==
              livox::CommandStatus::kOk && f.cmd_id == 0x0102 && f.cmd_type == 0 && f.sender == 1)
        ++pushes;
    }
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fake.stats().done_streaming && std::chrono::steady_clock::now() < deadline) drain(5);
  for (int i = 0; i < 20; ++i) drain(10);  // the last datagrams in flight
  fake.stop();
  for (int fd : {host_cmd, pts, imu, push}) ::close(fd);
  EXPECT_EQ(point_datagrams, 2 * truth["point_packets"].get<std::uint64_t>());
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(points, truth["points"].get<std::uint64_t>());
  EXPECT_EQ(imu_datagrams, truth["imu_packets"].get<std::uint64_t>());
  EXPECT_GE(pushes, 5u);
  const app::FakeSensorParams p = fake.params();
  EXPECT_EQ(p.pcl_data_type, 0x11);
  EXPECT_EQ(p.point.host_port, 46931);
}

// Discovery as SDK2 does it: the request is repeated every period until the sensor answers, so a
// sensor still booting (here silent for 1.2 s) is found; broadcast from the bound host address.
namespace {
struct LateSensorDiscovery {
  DiscoveredSensor found;
  ControlError rc = ControlError::kNoAnswer;
  std::string err;
  std::uint64_t answered = 0;
  std::string sn_expected;
};

LateSensorDiscovery discover_late_sensor(std::uint16_t base_port) {
  app::FakeSensorConfig fc;
  fc.ip = kLo;
  fc.ports = ControlPorts{base_port, static_cast<std::uint16_t>(base_port + 1),
                          static_cast<std::uint16_t>(base_port + 2), static_cast<std::uint16_t>(base_port + 3)};
  fc.push_period_ms = 0;
  fc.boot_delay_ms = 1200;
  LateSensorDiscovery r;
  app::FakeSensor fake;
  if (!fake.open(fc, &r.err)) return r;
  fake.start();
  LivoxControlClient c;
  if (c.open(kLo, fc.ports, &r.err) == ControlError::kOk) {
    r.rc = c.discover(0xFFFFFFFF, 5000, r.found, &r.err, kLo, 300);
  }
  fake.stop();
  r.answered = fake.stats().discovery.load();
  r.sn_expected = fc.sn;
  return r;
}
}  // namespace

TEST(LivoxControlClient, DiscoveryRepeatsUntilALateSensorAnswers) {
  const LateSensorDiscovery r = discover_late_sensor(47000);
  ASSERT_EQ(r.rc, ControlError::kOk) << r.err;
  EXPECT_EQ(r.found.ip, kLo);
  EXPECT_EQ(r.found.sn, r.sn_expected);
  EXPECT_GE(r.found.requests, 2) << "the first request went unanswered, so it was repeated";
  EXPECT_GE(r.found.waited_ms, 900) << "no answer before the sensor booted";
  EXPECT_EQ(r.answered, 1u) << "the fake answered the first request after its boot";
}

// The cadence on the wall clock: requests at 0, 300, 600, 900 ms go unanswered, the one after the
// 1.2 s boot is answered (timing label: bounds that a loaded host may break).
TEST(LivoxControlClientTiming, DiscoveryRequestsEveryPeriod) {
  const LateSensorDiscovery r = discover_late_sensor(47040);
  ASSERT_EQ(r.rc, ControlError::kOk) << r.err;
  EXPECT_GE(r.found.requests, 4);
  EXPECT_LE(r.found.requests, 7);
  EXPECT_LT(r.found.waited_ms, 3000);
}

// A discovery ACK counts only from port 56000 (here the test's discovery port) of the sensor
// asked for; others are counted and the client keeps waiting.
TEST(LivoxControlClient, DiscoveryAckFromAnotherPortOrSensorIsNotTaken) {
  const ControlPorts ports{47100, 47101, 47102, 47103};
  LivoxControlClient c;
  std::string msg;
  ASSERT_EQ(c.open(kLo, ports, &msg), ControlError::kOk) << msg;
  const int sensor = udp_from(ports.discovery), other = udp_from(0);
  std::thread answer([&] {
    sockaddr_in host{};
    const Bytes req = recv_frame(sensor, 2000, &host);
    livox::CommandFrame f;
    if (livox::parse_command(req, f) != livox::CommandStatus::kOk) return;
    Bytes det(24, 0);
    det[1] = 9;
    std::memcpy(det.data() + 2, "X", 1);
    const Bytes ack = frame(f.seq, 0, 1, 1, det);
    (void)::sendto(other, ack.data(), ack.size(), 0, reinterpret_cast<sockaddr*>(&host), sizeof host);   // wrong port
    (void)::sendto(sensor, ack.data(), ack.size(), 0, reinterpret_cast<sockaddr*>(&host), sizeof host);  // not 127.0.0.2
  });
  DiscoveredSensor found;
  EXPECT_EQ(c.discover(kLo, 400, found, &msg, 0x7F000002, 1000), ControlError::kBadReply) << msg;
  answer.join();
  ::close(sensor);
  ::close(other);
  EXPECT_EQ(c.wrong_port_replies(), 1u);
  EXPECT_EQ(c.other_sensors(), 1u);
  EXPECT_NE(msg.find("127.0.0.2"), std::string::npos) << msg;
}
