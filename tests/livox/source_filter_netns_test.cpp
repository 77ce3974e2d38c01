// Each Livox socket takes datagrams only from the configured sensor address: in a private network
// namespace (127.0.0.1 and 127.0.0.2 both local, the real A1 ports free), the same valid
// datagrams are sent from 127.0.0.2 and from 127.0.0.1; those from the other address are dropped
// and counted, those from the sensor's address are taken. Covers the receiver's point and IMU
// sockets and the control client's command and discovery sockets. Skipped without the rights to
// make a namespace.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <thread>
#include <vector>

#include "irbl/hal/linux/livox_control_client.hpp"
#include "irbl/hal/linux/livox_receiver.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
#include "irbl/hal/livox/control_frame.hpp"
#include "irbl/hal/livox/packet_encoder.hpp"
#include "private_netns.hpp"
#include "udp_test_socket.hpp"

using namespace irbl::hal::linux_backend;
namespace livox = irbl::hal::livox;

namespace {

constexpr std::uint32_t kSensor = 0x7F000001;   // 127.0.0.1: the configured sensor (and our host)
constexpr std::uint32_t kForeign = 0x7F000002;  // 127.0.0.2: anyone else

using irbl::test::send_to;
using irbl::test::udp_at;

std::vector<std::uint8_t> recv_from(int fd, sockaddr_in& from) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, 2000) <= 0) return {};
  std::vector<std::uint8_t> b(2048);
  socklen_t fl = sizeof from;
  const ssize_t r = ::recvfrom(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
  b.resize(r > 0 ? static_cast<std::size_t>(r) : 0);
  return b;
}
std::vector<std::uint8_t> ack_of(const livox::CommandFrame& req, std::vector<std::uint8_t> data) {
  livox::CommandFrame ack;
  ack.seq = req.seq;
  ack.cmd_id = req.cmd_id;
  ack.cmd_type = livox::kCmdTypeAck;
  ack.sender = livox::kSenderLidar;
  ack.data = data;
  std::vector<std::uint8_t> out(livox::kCmdMaxLength);
  out.resize(livox::encode_command(ack, out));
  return out;
}

}  // namespace

TEST(LivoxSourceFilter, ReceiverPointAndImuSockets) {
  irbl::test::PrivateNetns ns;
  IRBL_SKIP_WITHOUT_NETNS(ns);
  MonotonicClock clock;
  LivoxReceiver rx;
  LivoxReceiverConfig rc;  // the A1 ports: 56301 / 56401 here, from the sensor's 56300 / 56400
  rc.host_ip = kSensor;
  rc.sensor_ip = kSensor;
  std::string err;
  ASSERT_TRUE(rx.open(rc, clock, &err)) << err;
  std::array<std::uint8_t, livox::kMaxPacketSize> pts{};
  const livox::CartesianHighRaw p[1] = {{1000, 0, 0, 1, 0}};
  const std::size_t np = livox::encode_cartesian_high({}, p, pts);
  std::array<std::uint8_t, livox::kImuPacketSize> imu{};
  const std::size_t ni = livox::encode_imu({}, livox::ImuRaw{{0, 0, 0.1F}, {0, 0, 1.0F}}, imu);
  ASSERT_GT(np, 0u);
  ASSERT_GT(ni, 0u);
  {
    // From the sensor's own ports, but on another address.
    const int fp = udp_at(kForeign, rc.sensor_point_port), fi = udp_at(kForeign, rc.sensor_imu_port);
    send_to(fp, kSensor, rc.point_port, std::span(pts.data(), np));
    send_to(fp, kSensor, rc.point_port, std::span(pts.data(), np));
    send_to(fi, kSensor, rc.imu_port, std::span(imu.data(), ni));
    ::close(fp);
    ::close(fi);
  }
  int got = 0;
  for (int k = 0; k < 50 && got < 3; ++k) got += rx.poll_once(20);
  EXPECT_EQ(got, 3);
  EXPECT_EQ(rx.counters().foreign_sensor.load(), 3u);
  EXPECT_EQ(rx.decoder().datagrams, 0u) << "nothing from 127.0.0.2 reaches the parser";
  {
    const int sp = udp_at(kSensor, rc.sensor_point_port), si = udp_at(kSensor, rc.sensor_imu_port);
    send_to(sp, kSensor, rc.point_port, std::span(pts.data(), np));
    send_to(si, kSensor, rc.imu_port, std::span(imu.data(), ni));
    ::close(sp);
    ::close(si);
  }
  got = 0;
  for (int k = 0; k < 50 && got < 2; ++k) got += rx.poll_once(20);
  EXPECT_EQ(got, 2);
  EXPECT_EQ(rx.counters().foreign_sensor.load(), 3u);
  EXPECT_EQ(rx.counters().wrong_port.load(), 0u);
  EXPECT_EQ(rx.decoder().accepted, 2u);
  EXPECT_EQ(rx.decoder().imu_records, 1u);
}

TEST(LivoxSourceFilter, ControlCommandSocket) {
  irbl::test::PrivateNetns ns;
  IRBL_SKIP_WITHOUT_NETNS(ns);
  const ControlPorts ports;  // A1: the sensor's command port 56100, ours 56101
  LivoxControlClient c;
  std::string msg;
  ASSERT_EQ(c.open(kSensor, ports, &msg), ControlError::kOk) << msg;
  const int sensor = udp_at(kSensor, ports.lidar_cmd), foreign = udp_at(kForeign, ports.lidar_cmd);
  std::thread answer([&] {
    sockaddr_in host{};
    const auto req_bytes = recv_from(sensor, host);
    livox::CommandFrame req;
    if (livox::parse_command(req_bytes, req) != livox::CommandStatus::kOk) return;
    const auto ack = ack_of(req, {0, 0, 0});
    send_to(foreign, ntohl(host.sin_addr.s_addr), ntohs(host.sin_port), ack);  // the right ACK, wrong address
    send_to(sensor, ntohl(host.sin_addr.s_addr), ntohs(host.sin_port), ack);
  });
  EXPECT_EQ(c.start_sampling(kSensor, 1000, &msg), ControlError::kOk) << msg;
  answer.join();
  EXPECT_EQ(c.foreign_replies(), 1u);
  EXPECT_EQ(c.bad_replies(), 0u);
  EXPECT_EQ(c.wrong_port_replies(), 0u);
  ::close(sensor);
  ::close(foreign);
}

TEST(LivoxSourceFilter, ControlDiscoverySocket) {
  irbl::test::PrivateNetns ns;
  IRBL_SKIP_WITHOUT_NETNS(ns);
  ControlPorts ports;
  ports.discovery_host = 56001;  // the fake sensors hold 56000 on 127.0.0.1 themselves
  LivoxControlClient c;
  std::string msg;
  ASSERT_EQ(c.open(kSensor, ports, &msg), ControlError::kOk) << msg;
  const int sensor = udp_at(kSensor, ports.discovery), foreign = udp_at(kForeign, ports.discovery);
  std::thread answer([&] {
    sockaddr_in host{};
    const auto req_bytes = recv_from(sensor, host);
    livox::CommandFrame req;
    if (livox::parse_command(req_bytes, req) != livox::CommandStatus::kOk) return;
    std::vector<std::uint8_t> det(24, 0);
    det[1] = 9;  // MID-360
    const auto ack = ack_of(req, det);
    send_to(foreign, ntohl(host.sin_addr.s_addr), ntohs(host.sin_port), ack);
    send_to(sensor, ntohl(host.sin_addr.s_addr), ntohs(host.sin_port), ack);
  });
  DiscoveredSensor found;
  EXPECT_EQ(c.discover(kSensor, 1000, found, &msg, kSensor, 1000), ControlError::kOk) << msg;
  answer.join();
  EXPECT_EQ(found.ip, kSensor);
  EXPECT_EQ(c.other_sensors(), 1u);
  EXPECT_EQ(c.other_sensor_ips()[0], kForeign);
  ::close(sensor);
  ::close(foreign);
}
