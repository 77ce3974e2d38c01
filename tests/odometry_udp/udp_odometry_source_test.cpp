// UdpOdometrySource on the loopback interface: datagrams sent through a real UDP socket reach
// poll() as samples or as typed, counted faults; silence becomes kTimeout; nothing crashes on
// garbage, oversized or empty datagrams.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <limits>
#include <vector>

#include "irbl/hal/linux/udp_odometry_source.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"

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

}  // namespace
