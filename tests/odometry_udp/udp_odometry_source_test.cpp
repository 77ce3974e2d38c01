// UdpOdometrySource on the loopback interface: datagrams sent through a real UDP socket reach
// poll() as samples or as typed, counted faults; silence becomes kTimeout; nothing crashes on
// garbage, oversized or empty datagrams. In a private network namespace: datagrams from another
// source address or port are dropped and counted.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <limits>
#include <vector>

#include "irbl/hal/linux/udp_odometry_source.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"
#include "private_netns.hpp"

namespace odo = irbl::hal::odometry_udp;
using irbl::hal::linux_backend::UdpOdometryConfig;
using irbl::hal::linux_backend::UdpOdometrySource;

namespace {

struct FakeClock final : irbl::hal::Clock {
  std::int64_t t = 5'000'000'000;
  [[nodiscard]] std::int64_t now_ns() const override { return t; }
};

class Sender {
 public:
  explicit Sender(int port) {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    dst_.sin_family = AF_INET;
    dst_.sin_port = htons(static_cast<std::uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &dst_.sin_addr);
  }
  ~Sender() { close(fd_); }
  void raw(const std::vector<std::uint8_t>& b) {
    ASSERT_EQ(sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&dst_), sizeof dst_),
              static_cast<ssize_t>(b.size()));
  }
  void msg(const odo::OdometryMessage& m) {
    std::vector<std::uint8_t> b(odo::kMessageSize);
    odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(b.data(), odo::kMessageSize));
    raw(b);
  }

 private:
  int fd_;
  sockaddr_in dst_{};
};

odo::OdometryMessage msg(std::uint32_t seq, std::int64_t stamp, double x) {
  odo::OdometryMessage m;
  m.sequence = seq;
  m.stamp_ns = stamp;
  m.position = {x, 2.0, 1.5};
  m.velocity = {1.0f, 0.0f, 0.0f};
  m.attitude = {0.0f, 0.0f, 0.0f, 1.0f};  // 180 deg about z
  return m;
}

bool poll_settled(UdpOdometrySource& s, irbl::hal::OdometrySample& out) {
  usleep(20000);  // loopback delivery
  return s.poll(out);
}

TEST(UdpOdometrySource, SamplesAndTypedFaults) {
  FakeClock clock;
  UdpOdometryConfig cfg;
  cfg.port = 0;  // ephemeral
  UdpOdometrySource src(cfg, clock);
  ASSERT_EQ(src.open_error(), "");
  Sender tx(src.bound_port());
  irbl::hal::OdometrySample s;
  EXPECT_FALSE(src.poll(s));

  tx.msg(msg(1, clock.t, 0.5));
  ASSERT_TRUE(poll_settled(src, s));
  EXPECT_EQ(s.stamp_ns, clock.t);
  EXPECT_DOUBLE_EQ(s.position.x(), 0.5);
  EXPECT_DOUBLE_EQ(s.velocity.x(), 1.0);
  EXPECT_NEAR(std::abs(s.attitude.z()), 1.0, 1e-9);
  EXPECT_EQ(src.last_sample_ns(), clock.t);

  // garbage, empty, truncated, oversized, reordered, NaN, jump: none becomes a sample
  tx.raw({1, 2, 3});
  tx.raw({});
  std::vector<std::uint8_t> big(4000, 0x49);
  tx.raw(big);
  clock.t += 10'000'000;
  tx.msg(msg(1, clock.t, 0.51));  // same sequence again
  odo::OdometryMessage nan = msg(2, clock.t, 0.52);
  nan.position[2] = std::numeric_limits<double>::quiet_NaN();
  tx.msg(nan);
  tx.msg(msg(3, clock.t, 9.0));  // 8.5 m in 10 ms
  EXPECT_FALSE(poll_settled(src, s));
  EXPECT_EQ(src.stream().count(odo::OdometryFault::kMalformed), 3u);
  EXPECT_EQ(src.stream().count(odo::OdometryFault::kReordered), 1u);
  EXPECT_EQ(src.stream().count(odo::OdometryFault::kNotFinite), 1u);
  EXPECT_EQ(src.stream().count(odo::OdometryFault::kJump), 1u);
  EXPECT_EQ(src.fault(), odo::OdometryFault::kJump);

  // a good one again: accepted, fault clears
  tx.msg(msg(4, clock.t, 0.53));
  ASSERT_TRUE(poll_settled(src, s));
  EXPECT_EQ(src.fault(), odo::OdometryFault::kNone);

  // silence
  clock.t += 250'000'000;
  EXPECT_FALSE(src.poll(s));
  EXPECT_EQ(src.fault(), odo::OdometryFault::kTimeout);
}

// How the flight wires it: a jump/NaN fault of the source is a sensor fault for the failsafe
// (hover at once, reason sensor_fault); plain silence is the monitor's odometry-silence timer.
TEST(UdpOdometrySource, JumpFaultHoversTheFailsafe) {
  FakeClock clock;
  UdpOdometryConfig cfg;
  cfg.port = 0;
  UdpOdometrySource src(cfg, clock);
  ASSERT_EQ(src.open_error(), "");
  Sender tx(src.bound_port());
  irbl::pipeline::FailsafeMonitor fsm;
  fsm.arm(clock.t);
  irbl::hal::OdometrySample s;
  auto step = [&] {
    if (src.poll(s)) fsm.on_sensor(irbl::pipeline::Sensor::kOdometry, s.stamp_ns);
    const odo::OdometryFault f = src.fault();
    if (f == odo::OdometryFault::kJump || f == odo::OdometryFault::kNotFinite || f == odo::OdometryFault::kBadValue) {
      fsm.on_sensor_fault(irbl::pipeline::Sensor::kOdometry, clock.t);
    }
    return fsm.update(clock.t);
  };
  for (std::uint32_t i = 1; i <= 5; ++i) {
    clock.t += 10'000'000;
    tx.msg(msg(i, clock.t, 0.01 * i));
    usleep(5000);
    EXPECT_EQ(step(), irbl::pipeline::VehicleMode::kNominal);
  }
  clock.t += 10'000'000;
  tx.msg(msg(6, clock.t, 3.0));
  usleep(20000);
  EXPECT_EQ(step(), irbl::pipeline::VehicleMode::kHover);
  ASSERT_EQ(fsm.events().size(), 1u);
  EXPECT_EQ(fsm.events().at(0)->reason, irbl::pipeline::FailsafeReason::kSensorFault);
}

TEST(UdpOdometrySource, BindErrorIsReported) {
  FakeClock clock;
  UdpOdometryConfig cfg;
  cfg.bind_ip = "not-an-ip";
  UdpOdometrySource src(cfg, clock);
  EXPECT_NE(src.open_error(), "");
  irbl::hal::OdometrySample s;
  EXPECT_FALSE(src.poll(s));
}

// From 127.0.0.2 (another local address in the namespace) to a source expecting 127.0.0.1:
// dropped and counted as foreign; with a source port set, 127.0.0.1 from another port is
// wrong_port. Neither reaches the stream checks.
int bound_sender(const char* ip, std::uint16_t port) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  inet_pton(AF_INET, ip, &a.sin_addr);
  EXPECT_EQ(bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0) << ip << ":" << port;
  return fd;
}
void send_msg(int fd, int port, const odo::OdometryMessage& m) {
  std::vector<std::uint8_t> b(odo::kMessageSize);
  odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(b.data(), odo::kMessageSize));
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &dst.sin_addr);
  ASSERT_EQ(sendto(fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&dst), sizeof dst),
            static_cast<ssize_t>(b.size()));
}

TEST(UdpOdometrySource, OnlyTheConfiguredSourceIsTaken) {
  irbl::test::PrivateNetns ns;
  IRBL_SKIP_WITHOUT_NETNS(ns);
  FakeClock clock;
  irbl::hal::OdometrySample s;
  {
    UdpOdometryConfig cfg;
    cfg.port = 5600;  // the real port: nothing else shares this namespace
    cfg.source_ip = "127.0.0.1";
    UdpOdometrySource src(cfg, clock);
    ASSERT_EQ(src.open_error(), "");
    const int wrong = bound_sender("127.0.0.2", 0), right = bound_sender("127.0.0.1", 0);
    for (std::uint32_t i = 1; i <= 3; ++i) send_msg(wrong, cfg.port, msg(i, clock.t, 0.5));
    EXPECT_FALSE(poll_settled(src, s));
    EXPECT_EQ(src.counters().datagrams, 3u);
    EXPECT_EQ(src.counters().foreign_source, 3u);
    EXPECT_EQ(src.stream().accepted(), 0u);
    EXPECT_EQ(src.stream().count(odo::OdometryFault::kMalformed), 0u);
    send_msg(right, cfg.port, msg(4, clock.t, 0.5));
    ASSERT_TRUE(poll_settled(src, s));
    EXPECT_EQ(src.counters().foreign_source, 3u);
    EXPECT_EQ(src.stream().accepted(), 1u);
    close(wrong);
    close(right);
  }
  {
    UdpOdometryConfig cfg;
    cfg.port = 5601;
    cfg.source_ip = "127.0.0.1";
    cfg.source_port = 47001;
    UdpOdometrySource src(cfg, clock);
    ASSERT_EQ(src.open_error(), "");
    const int other_port = bound_sender("127.0.0.1", 47002), other_ip = bound_sender("127.0.0.2", 47001),
              right = bound_sender("127.0.0.1", 47001);
    send_msg(other_port, cfg.port, msg(1, clock.t, 0.5));
    send_msg(other_ip, cfg.port, msg(2, clock.t, 0.5));
    EXPECT_FALSE(poll_settled(src, s));
    EXPECT_EQ(src.counters().wrong_port, 1u);
    EXPECT_EQ(src.counters().foreign_source, 1u);
    send_msg(right, cfg.port, msg(3, clock.t, 0.5));
    ASSERT_TRUE(poll_settled(src, s));
    EXPECT_EQ(src.stream().accepted(), 1u);
    for (int fd : {other_port, other_ip, right}) close(fd);
  }
  {
    UdpOdometryConfig cfg;  // "0.0.0.0": any source (what preflight warns of)
    cfg.port = 5602;
    cfg.source_ip = "0.0.0.0";
    UdpOdometrySource src(cfg, clock);
    ASSERT_EQ(src.open_error(), "");
    const int other_ip = bound_sender("127.0.0.2", 0);
    send_msg(other_ip, cfg.port, msg(1, clock.t, 0.5));
    EXPECT_TRUE(poll_settled(src, s));
    EXPECT_EQ(src.counters().foreign_source, 0u);
    close(other_ip);
  }
}

TEST(UdpOdometrySource, BadSourceAddressIsReported) {
  FakeClock clock;
  UdpOdometryConfig cfg;
  cfg.port = 0;
  cfg.source_ip = "127.0.0.300";
  UdpOdometrySource src(cfg, clock);
  EXPECT_NE(src.open_error().find("bad source address"), std::string::npos) << src.open_error();
}

}  // namespace
