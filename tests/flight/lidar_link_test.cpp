// The flight binary's LiDAR link (app/flight/lidar_link): the flight config reaches the control
// client and the receiver (host ports + 1, points and IMU only from the configured sensor ports,
// the discovery timeout), and the bring-up finds a sensor that boots late, configures it, and the
// receiver then takes its stream and counts a datagram from any other port in the report.
#include "lidar_link.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "fake_sensor.hpp"
#include "flight_config.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
#include "private_netns.hpp"

using namespace irbl;
using namespace irbl::app;
namespace lx = irbl::hal::linux_backend;

namespace {
constexpr std::uint32_t kLo = 0x7F000001;  // 127.0.0.1
}

TEST(FlightLidarLink, ConfigReachesClientAndReceiver) {
  FlightConfig fc;
  ASSERT_EQ(
      parse_flight_config("[lidar]\nhost_ip = \"192.168.1.50\"\nsensor_ip = \"192.168.1.12\"\npoint_port = 47020\n"
                          "imu_port = 47030\ncontrol_port = 47010\nrequire_crc = false\ndiscovery_timeout_s = 4.5\n",
                          fc),
      "");
  LidarLink l;
  ASSERT_EQ(lidar_link_from_config(fc, l), "");
  EXPECT_EQ(l.host_ip, 0xC0A80132u);
  EXPECT_EQ(l.sensor_ip, 0xC0A8010Cu);
  EXPECT_EQ(l.ports.discovery, 56000);  // A1, both sides, as SDK2
  EXPECT_EQ(l.ports.discovery_host, 56000);
  EXPECT_EQ(l.ports.lidar_cmd, 47010);
  EXPECT_EQ(l.ports.host_cmd, 47011);
  EXPECT_EQ(l.receiver.host_ip, l.host_ip);
  EXPECT_EQ(l.receiver.sensor_ip, l.sensor_ip);
  EXPECT_EQ(l.receiver.point_port, 47021);
  EXPECT_EQ(l.receiver.imu_port, 47031);
  EXPECT_EQ(l.receiver.sensor_point_port, 47020);
  EXPECT_EQ(l.receiver.sensor_imu_port, 47030);
  EXPECT_EQ(l.receiver.crc, hal::livox::CrcMode::kAllowZero);
  EXPECT_EQ(l.discovery_target, 0xFFFFFFFFu);
  EXPECT_EQ(l.discovery_timeout_ms, 4500);
  EXPECT_EQ(l.discovery_resend_ms, 1000);

  FlightConfig d;  // defaults: the A1 ports, CRC required, 10 s for a sensor still booting
  ASSERT_EQ(lidar_link_from_config(d, l), "");
  EXPECT_EQ(l.receiver.sensor_point_port, 56300);
  EXPECT_EQ(l.receiver.sensor_imu_port, 56400);
  EXPECT_EQ(l.receiver.point_port, 56301);
  EXPECT_EQ(l.receiver.crc, hal::livox::CrcMode::kRequire);
  EXPECT_EQ(l.discovery_timeout_ms, 10000);

  d.lidar.imu_port = 65535;  // the host port would be 65536
  EXPECT_EQ(lidar_link_from_config(d, l), "lidar.imu_port: must be in [1, 65534] (the host port is + 1)");
  d = FlightConfig{};
  d.lidar.sensor_ip = "192.168.1";
  EXPECT_EQ(lidar_link_from_config(d, l), "lidar.sensor_ip: not an IPv4 address");
}

// [lidar] multicast_group: "" streams to host_ip; a group in 224.0.0.0/4 reaches the receiver
// (which binds and joins it); anything else is refused naming the key.
TEST(FlightLidarLink, MulticastGroupReachesTheReceiver) {
  FlightConfig fc;
  LidarLink l;
  ASSERT_EQ(lidar_link_from_config(fc, l), "");
  EXPECT_EQ(l.multicast_group, 0u);
  EXPECT_EQ(l.receiver.multicast_group, 0u);
  ASSERT_EQ(parse_flight_config("[lidar]\nmulticast_group = \"224.1.1.5\"\n", fc), "");  // SDK2's sample group
  ASSERT_EQ(lidar_link_from_config(fc, l), "");
  EXPECT_EQ(l.multicast_group, 0xE0010105u);
  EXPECT_EQ(l.receiver.multicast_group, 0xE0010105u);
  EXPECT_EQ(l.receiver.host_ip, l.host_ip) << "the group is joined on the host address's interface";
  for (const char* bad : {"192.168.1.5", "240.0.0.1", "224.1.1", "group"}) {
    fc.lidar.multicast_group = bad;
    EXPECT_EQ(lidar_link_from_config(fc, l), "lidar.multicast_group: not an IPv4 multicast address (224.0.0.0/4)")
        << bad;
  }
}

// The fake MID-360 stays silent for 1.5 s, then answers; the bring-up's once-a-second discovery
// finds it at the third request, sets our host ports and its configured source ports, starts it,
// and every point of the capture arrives. A datagram from another port of the sensor's address
// is dropped and reported as wrong_port.
TEST(FlightLidarLink, BringUpFindsALateSensorAndTakesOnlyItsPorts) {
  std::ifstream in(std::string(IRBL_HIL_CAPTURES) + "/forest_flight.truth.json");
  const nlohmann::json truth = nlohmann::json::parse(in);
  FlightConfig fc;
  fc.lidar.host_ip = fc.lidar.sensor_ip = "127.0.0.1";
  fc.lidar.point_port = 47420;
  fc.lidar.imu_port = 47430;
  fc.lidar.control_port = 47410;
  fc.lidar.discovery_timeout_s = 6.0;
  LidarLink link;
  ASSERT_EQ(lidar_link_from_config(fc, link), "");
  link.ports.discovery = link.ports.discovery_host = 47400;  // off the real port 56000

  FakeSensorConfig sc;
  sc.ip = kLo;
  sc.ports = {47400, 47400, 47410, 47411};
  sc.pcap = std::string(IRBL_HIL_CAPTURES) + "/forest_flight.pcap";
  sc.speed = 2.0;
  sc.src_point_port = 47420;
  sc.src_imu_port = 47430;
  sc.push_period_ms = 0;
  sc.boot_delay_ms = 1500;
  FakeSensor fake;
  std::string err;
  ASSERT_TRUE(fake.open(sc, &err)) << err;
  lx::MonotonicClock clock;
  lx::LivoxReceiver rx;
  link.receiver.track_clock_steps = false;  // a replay at twice real time: its clock runs at half ours
  ASSERT_TRUE(rx.open(link.receiver, clock, &err)) << err;
  fake.start();

  lx::DiscoveredSensor found;
  ASSERT_EQ(bring_up_lidar(link, found, err), lx::ControlError::kOk) << err;
  EXPECT_EQ(found.ip, kLo);
  EXPECT_EQ(found.sn, sc.sn);
  EXPECT_EQ(found.requests, 3) << "requests at 0 and 1 s fall in the sensor's boot";
  EXPECT_GE(found.waited_ms, 1500);
  const FakeSensorParams p = fake.params();
  EXPECT_EQ(p.point.ip, kLo);
  EXPECT_EQ(p.point.host_port, 47421);
  EXPECT_EQ(p.point.lidar_port, 47420);
  EXPECT_EQ(p.imu.host_port, 47431);
  EXPECT_EQ(p.imu.lidar_port, 47430);
  EXPECT_TRUE(fake.stats().sampling.load());

  rx.start();
  std::uint64_t points = 0;
  auto drain = [&]() {
    while (const hal::LidarFrame* f = rx.acquire_next_frame()) {
      points += f->count;
      rx.release_frame(f);
    }
    hal::ImuSample s;
    while (rx.poll(s)) {
    }
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fake.stats().done_streaming && std::chrono::steady_clock::now() < deadline) {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // A stray sender on the sensor's address but not its point port.
  const int stray = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(link.receiver.point_port);
  to.sin_addr.s_addr = htonl(kLo);
  const std::uint8_t junk[36] = {};
  ASSERT_EQ(::sendto(stray, junk, sizeof junk, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to), 36);
  ::close(stray);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  rx.stop();
  drain();
  fake.stop();
  ASSERT_TRUE(fake.stats().done_streaming.load());
  EXPECT_EQ(points, truth["points"].get<std::uint64_t>());
  const nlohmann::json rep = lidar_report(rx);
  EXPECT_EQ(rep["wrong_port"], 1);
  EXPECT_EQ(rep["datagrams"], fake.stats().sent.load() + 1);
  EXPECT_EQ(rep["foreign_sensor"], 0);
  EXPECT_EQ(rep["rejected"], 0);
  EXPECT_EQ(rep["points_no_buffer"], 0);
  EXPECT_EQ(rep["points"], truth["rays"]);  // the parser counts every record, no-return ones too
}

// Nobody answers: a typed refusal naming the timeout, not before it.
namespace {
struct SilentBringUp {
  lx::ControlError rc = lx::ControlError::kOk;
  std::string err;
  double seconds = 0.0;
};

SilentBringUp bring_up_silent_sensor(std::uint16_t control_port, std::uint16_t discovery_port) {
  FlightConfig fc;
  fc.lidar.host_ip = "127.0.0.1";
  fc.lidar.sensor_ip = "127.0.0.2";
  fc.lidar.control_port = control_port;
  fc.lidar.discovery_timeout_s = 1.5;
  LidarLink link;
  SilentBringUp r;
  r.err = lidar_link_from_config(fc, link);
  if (!r.err.empty()) return r;
  link.ports.discovery = link.ports.discovery_host = discovery_port;
  lx::DiscoveredSensor found;
  const auto t0 = std::chrono::steady_clock::now();
  r.rc = bring_up_lidar(link, found, r.err);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}
}  // namespace

TEST(FlightLidarLink, SilentSensorIsRefusedAfterTheTimeout) {
  const SilentBringUp r = bring_up_silent_sensor(47510, 47500);
  EXPECT_EQ(r.rc, lx::ControlError::kNoAnswer) << r.err;
  EXPECT_GE(r.seconds, 1.45);
  EXPECT_NE(r.err.find("no discovery ACK from MID-360 127.0.0.2 within 1500 ms"), std::string::npos) << r.err;
}

// Not long after the timeout, with a request every second (wall-clock bounds: timing label).
TEST(FlightLidarLinkTiming, SilentSensorRefusalComesOnTime) {
  const SilentBringUp r = bring_up_silent_sensor(47530, 47520);
  EXPECT_EQ(r.rc, lx::ControlError::kNoAnswer) << r.err;
  EXPECT_LT(r.seconds, 3.0);
  EXPECT_NE(r.err.find("within 1500 ms (2 requests"), std::string::npos) << r.err;
}

// The sensor streams to a multicast group: after the real bring-up (set_host gives the group as
// the data address), irbl-flight's receiver and a second consumer (the odometry's driver) on the
// same host both receive every point of the capture. In a private network namespace with
// multicast on lo (the host at 127.0.0.2); skipped without the rights to make one.
TEST(FlightLidarLink, MulticastStreamReachesTwoConsumers) {
  irbl::test::PrivateNetns ns;
  IRBL_SKIP_WITHOUT_NETNS(ns);
  ASSERT_TRUE(ns.enable_multicast());
  std::ifstream in(std::string(IRBL_HIL_CAPTURES) + "/forest_flight.truth.json");
  const nlohmann::json truth = nlohmann::json::parse(in);
  FlightConfig fc;
  fc.lidar.host_ip = "127.0.0.2";  // the fake answers discovery from 127.0.0.1, lo's source address
  fc.lidar.sensor_ip = "127.0.0.1";
  fc.lidar.multicast_group = "224.1.1.5";
  LidarLink link;
  ASSERT_EQ(lidar_link_from_config(fc, link), "");
  link.discovery_target = kLo;  // lo has no broadcast: ask the sensor directly
  link.receiver.track_clock_steps = false;  // a replay at twice real time: its clock runs at half ours

  FakeSensorConfig sc;
  sc.ip = kLo;
  sc.pcap = std::string(IRBL_HIL_CAPTURES) + "/forest_flight.pcap";
  sc.speed = 2.0;
  sc.push_period_ms = 0;
  FakeSensor fake;
  std::string err;
  ASSERT_TRUE(fake.open(sc, &err)) << err;
  lx::MonotonicClock clock;
  lx::LivoxReceiver flight, driver;
  ASSERT_TRUE(flight.open(link.receiver, clock, &err)) << err;
  ASSERT_TRUE(driver.open(link.receiver, clock, &err)) << err;
  fake.start();
  lx::DiscoveredSensor found;
  ASSERT_EQ(bring_up_lidar(link, found, err), lx::ControlError::kOk) << err;
  EXPECT_EQ(fake.params().point.ip, 0xE0010105u) << "the sensor streams to the group";
  EXPECT_EQ(fake.params().imu.ip, 0xE0010105u);

  flight.start();
  driver.start();
  std::uint64_t points[2] = {0, 0};
  auto drain = [&]() {
    lx::LivoxReceiver* rx[2] = {&flight, &driver};
    for (int i = 0; i < 2; ++i) {
      while (const hal::LidarFrame* f = rx[i]->acquire_next_frame()) {
        points[i] += f->count;
        rx[i]->release_frame(f);
      }
      hal::ImuSample s;
      while (rx[i]->poll(s)) {
      }
    }
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fake.stats().done_streaming && std::chrono::steady_clock::now() < deadline) {
    drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the last datagrams in flight
  flight.stop();
  driver.stop();
  drain();
  fake.stop();
  ASSERT_TRUE(fake.stats().done_streaming.load());
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json rep = lidar_report(i == 0 ? flight : driver);
    EXPECT_EQ(points[i], truth["points"].get<std::uint64_t>()) << (i == 0 ? "flight" : "driver");
    EXPECT_EQ(rep["datagrams"], fake.stats().sent.load());
    EXPECT_EQ(rep["rejected"], 0);
    EXPECT_EQ(rep["foreign_sensor"], 0);
  }
}
