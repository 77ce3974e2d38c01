// The sensor streaming to a multicast group (lidar.multicast_group, Livox-SDK2's multicast_ip):
// two receivers on one host, as the odometry's Livox driver and irbl-flight are on the robot, bind
// the group's ports and join it; each gets every point and IMU datagram the sensor sends. A
// unicast datagram to the host's port reaches neither (their sockets are bound to the group), and a
// group datagram from another address is dropped and counted as from a foreign sensor. Inside a
// private network namespace (lo with multicast on); skipped without the rights to make one.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstring>

#include "irbl/hal/linux/livox_receiver.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
#include "irbl/hal/livox/packet_encoder.hpp"
#include "private_netns.hpp"
#include "udp_test_socket.hpp"

using namespace irbl::hal::linux_backend;
namespace livox = irbl::hal::livox;

namespace {

constexpr std::uint32_t kHost = 0x7F000001;     // 127.0.0.1: our address on the LiDAR's network
constexpr std::uint32_t kSensor = 0x7F000002;   // 127.0.0.2: the MID-360
constexpr std::uint32_t kForeign = 0x7F000003;  // 127.0.0.3: anyone else
constexpr std::uint32_t kGroup = 0xEFFF0007;    // 239.255.0.7: administratively scoped

// A sender at ip:port whose group datagrams leave through lo and loop back to local members.
int sender_at(std::uint32_t ip, std::uint16_t port) {
  const int fd = irbl::test::udp_at(ip, port);
  in_addr ifa{};
  ifa.s_addr = htonl(kHost);
  EXPECT_EQ(::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_IF, &ifa, sizeof ifa), 0);
  const unsigned char loop = 1;
  EXPECT_EQ(::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop), 0);
  return fd;
}
using irbl::test::send_to;

LivoxReceiverConfig group_config() {
  LivoxReceiverConfig rc;  // A1 ports: ours 56301 / 56401, the sensor's 56300 / 56400
  rc.host_ip = kHost;
  rc.sensor_ip = kSensor;
  rc.multicast_group = kGroup;
  rc.crc = livox::CrcMode::kRequire;
  rc.track_clock_steps = false;  // a burst far faster than the stamps say: their clock cannot follow ours
  return rc;
}

// Polls both receivers until each has taken `want` datagrams (or 100 empty rounds).
void drain(LivoxReceiver& a, LivoxReceiver& b, std::uint64_t want) {
  for (int idle = 0; idle < 100 && (a.counters().datagrams.load() < want || b.counters().datagrams.load() < want);) {
    idle += (a.poll_once(10) + b.poll_once(10)) == 0 ? 1 : 0;
  }
}

}  // namespace

TEST(LivoxMulticast, TwoConsumersEachReceiveEveryDatagram) {
  irbl::test::PrivateNetns ns;
  IRBL_SKIP_WITHOUT_NETNS(ns);
  ASSERT_TRUE(ns.enable_multicast()) << std::strerror(errno);
  MonotonicClock clock;
  LivoxReceiver flight, driver;
  std::string err;
  const LivoxReceiverConfig rc = group_config();
  ASSERT_TRUE(flight.open(rc, clock, &err)) << err;
  ASSERT_TRUE(driver.open(rc, clock, &err)) << "the second consumer binds the same group and ports: " << err;

  constexpr int kPoint = 300, kImu = 60;
  const int sp = sender_at(kSensor, rc.sensor_point_port), si = sender_at(kSensor, rc.sensor_imu_port);
  std::array<std::uint8_t, livox::kMaxPacketSize> pts{};
  std::array<livox::CartesianHighRaw, 96> p{};
  for (int k = 0; k < kPoint; ++k) {
    for (std::size_t j = 0; j < p.size(); ++j) p[j] = {1000 + k, static_cast<std::int32_t>(j), 500, 10, 0};
    livox::EncodeHeader h;
    h.udp_cnt = static_cast<std::uint16_t>(k);
    h.timestamp_ns = 1'000'000'000ULL + static_cast<std::uint64_t>(k) * 480'000ULL;
    const std::size_t n = livox::encode_cartesian_high(h, p, pts);
    ASSERT_GT(n, 0u);
    send_to(sp, kGroup, rc.point_port, std::span(pts.data(), n));
    if (k % 5 == 0) {
      std::array<std::uint8_t, livox::kImuPacketSize> imu{};
      livox::EncodeHeader hi;
      hi.udp_cnt = static_cast<std::uint16_t>(k / 5);
      hi.timestamp_ns = h.timestamp_ns;
      const std::size_t ni = livox::encode_imu(hi, livox::ImuRaw{{0, 0, 0.1F}, {0, 0, 1.0F}}, imu);
      send_to(si, kGroup, rc.imu_port, std::span(imu.data(), ni));
    }
    if (k % 50 == 49) drain(flight, driver, static_cast<std::uint64_t>(k + 1 + k / 5 + 1));  // within the buffers
  }
  drain(flight, driver, kPoint + kImu);
  for (LivoxReceiver* r : {&flight, &driver}) {
    EXPECT_EQ(r->counters().datagrams.load(), static_cast<std::uint64_t>(kPoint + kImu));
    EXPECT_EQ(r->decoder().accepted, static_cast<std::uint64_t>(kPoint + kImu));
    EXPECT_EQ(r->decoder().points, static_cast<std::uint64_t>(kPoint * 96));
    EXPECT_EQ(r->decoder().imu_records, static_cast<std::uint64_t>(kImu));
    EXPECT_EQ(r->decoder().gaps + r->decoder().out_of_order + r->decoder().bad_crc, 0u);
    EXPECT_EQ(r->counters().foreign_sensor.load(), 0u);
  }

  // Unicast to our address and port: not for a group socket.
  send_to(sp, kHost, rc.point_port, std::span(pts.data(), livox::encode_cartesian_high({}, p, pts)));
  // The group, but from another address: taken off the socket, dropped and counted.
  const int fp = sender_at(kForeign, rc.sensor_point_port);
  send_to(fp, kGroup, rc.point_port, std::span(pts.data(), livox::encode_cartesian_high({}, p, pts)));
  drain(flight, driver, kPoint + kImu + 1);
  for (int k = 0; k < 10; ++k) (void)(flight.poll_once(10) + driver.poll_once(10));  // a late unicast one would show
  for (LivoxReceiver* r : {&flight, &driver}) {
    EXPECT_EQ(r->counters().datagrams.load(), static_cast<std::uint64_t>(kPoint + kImu + 1))
        << "the unicast one stays out";
    EXPECT_EQ(r->counters().foreign_sensor.load(), 1u);
    EXPECT_EQ(r->decoder().accepted, static_cast<std::uint64_t>(kPoint + kImu));
  }
  ::close(sp);
  ::close(si);
  ::close(fp);
}

TEST(LivoxMulticast, RefusesAGroupOutsideTheMulticastRange) {
  MonotonicClock clock;
  LivoxReceiver rx;
  LivoxReceiverConfig rc = group_config();
  rc.multicast_group = 0xC0A80105;  // 192.168.1.5: a host, not a group
  std::string err;
  EXPECT_FALSE(rx.open(rc, clock, &err));
  EXPECT_NE(err.find("224.0.0.0/4"), std::string::npos) << err;
}
