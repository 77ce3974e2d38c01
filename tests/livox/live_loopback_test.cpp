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

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "fake_sensor.hpp"
#include "irbl/hal/linux/livox_control_client.hpp"
#include "irbl/hal/linux/livox_receiver.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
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
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(c.discover(kLo, 200, s, &msg), ControlError::kNoAnswer);
  EXPECT_NE(msg.find("no discovery ACK"), std::string::npos) << msg;
  EXPECT_EQ(c.start_sampling(kLo, 100, &msg), ControlError::kNoAnswer);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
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
  ASSERT_TRUE(rx.open(rc, clock, &err)) << err;
  rx.start();

  LivoxControlClient cc;
  ASSERT_EQ(cc.open(kLo, test_ports(), &err), ControlError::kOk) << err;
  DiscoveredSensor found;
  ASSERT_EQ(cc.discover(kLo, 2000, found, &err), ControlError::kOk) << err;
  EXPECT_EQ(found.ip, kLo);
  EXPECT_EQ(found.ret_code, 0);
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
