// Bursts on the live receiver: the committed capture sent on loopback as fast as the sender can,
// received as irbl-livox-listen does (drain every 5 ms, then take the frames). The frame pool holds
// the worst burst the point socket's buffer can hold, and the receiver takes no more datagrams
// than the free frames can assemble, so whatever the kernel delivers reaches a frame: once (the
// capture fits the buffer: every point of its ground truth), and ten times back to back (more
// than the buffer: the kernel may drop some, counted by SO_RXQ_OVFL and seen as udp_cnt gaps,
// and the receiver itself drops nothing).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "irbl/hal/linux/livox_receiver.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/crc.hpp"
#include "irbl/hal/livox/point_checksum.hpp"
#include "irbl/hal/replay/pcap_file.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

using namespace irbl;
using namespace irbl::hal::linux_backend;
namespace livox = irbl::hal::livox;

namespace {
constexpr std::uint32_t kLo = 0x7F000001;  // 127.0.0.1
constexpr std::uint16_t kSrcPoint = 48300, kSrcImu = 48400, kHostPoint = 48301, kHostImu = 48401;

using Payload = std::vector<std::uint8_t>;
struct Capture {
  std::vector<Payload> points, imu;  // in capture order per stream
  std::vector<bool> is_imu;          // capture order across both streams
};

Capture load_capture() {
  Capture c;
  hal::replay::PcapReader reader;
  EXPECT_TRUE(reader.open(std::string(IRBL_HIL_CAPTURES) + "/forest_flight.pcap"));
  std::int64_t stamp = 0;
  std::span<const std::uint8_t> frame;
  while (reader.next(stamp, frame)) {
    hal::replay::UdpEndpoints ep;
    std::span<const std::uint8_t> payload;
    if (hal::replay::parse_udp_frame(frame, ep, payload) != hal::replay::FrameStatus::kOk) continue;
    const bool imu = payload[livox::kOffDataType] == 0;
    (imu ? c.imu : c.points).emplace_back(payload.begin(), payload.end());
    c.is_imu.push_back(imu);
  }
  return c;
}

// Pass k of a continuous stream: timestamps k x 1.3 s later, CRC redone. Point udp_cnt starts
// again at each 100 ms frame (a pass starts with one); IMU udp_cnt runs on across passes.
Payload shifted(const Payload& p, std::size_t k, std::size_t per_pass) {
  Payload q = p;
  const std::uint64_t ts = livox::le::u64(q.data() + livox::kOffTimestamp) + k * 1'300'000'000ull;
  livox::le::put64(q.data() + livox::kOffTimestamp, ts);
  if (q[livox::kOffDataType] == 0)
    livox::le::put16(q.data() + livox::kOffUdpCnt,
                     static_cast<std::uint16_t>(livox::le::u16(q.data() + livox::kOffUdpCnt) + k * per_pass));
  if (livox::le::u32(q.data() + livox::kOffCrc32) != 0)
    livox::le::put32(
        q.data() + livox::kOffCrc32,
        livox::crc32(std::span<const std::uint8_t>(q.data() + livox::kOffTimestamp, q.size() - livox::kOffTimestamp)));
  return q;
}

int bound_udp(std::uint16_t port) {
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

bool send_to(int fd, std::uint16_t port, const Payload& b) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(kLo);
  return ::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) ==
         static_cast<ssize_t>(b.size());
}

struct Received {
  livox::PointChecksum points;
  std::uint64_t frames = 0, imu = 0;
};

// `passes` copies of the capture as fast as the sender goes; with `tail`, then (after the receiver
// has drained) the first point and IMU packet of the next pass, so drops at the end are seen too.
struct BurstRun {
  std::uint64_t sent = 0;
  Received got;
};

BurstRun run_burst(LivoxReceiver& rx, const Capture& cap, std::size_t passes, bool tail) {
  BurstRun run;
  const int sp = bound_udp(kSrcPoint), si = bound_udp(kSrcImu);
  std::atomic<bool> sending{true};
  std::thread sender([&] {
    for (std::size_t k = 0; k < passes; ++k) {
      std::size_t ip = 0, ii = 0;
      for (const bool imu : cap.is_imu) {
        const Payload p =
            imu ? shifted(cap.imu[ii++], k, cap.imu.size()) : shifted(cap.points[ip++], k, cap.points.size());
        if (send_to(imu ? si : sp, imu ? kHostImu : kHostPoint, p)) ++run.sent;
      }
    }
    sending = false;
  });
  auto take = [&]() {
    while (const hal::LidarFrame* f = rx.acquire_next_frame()) {
      ++run.got.frames;
      for (std::uint32_t i = 0; i < f->count; ++i)
        run.got.points.add_metres(f->points[i].x, f->points[i].y, f->points[i].z);
      rx.release_frame(f);
    }
    hal::ImuSample s;
    while (rx.poll(s)) ++run.got.imu;
  };
  // irbl-livox-listen's loop: drain, wait for the next 5 ms tick, take the frames.
  auto cycle = [&]() {
    const int n = rx.drain_all();
    ::usleep(5000);
    take();
    return n;
  };
  while (sending) (void)cycle();
  sender.join();
  for (int idle = 0; idle < 20;) idle = cycle() > 0 ? 0 : idle + 1;
  if (tail) {
    if (send_to(sp, kHostPoint, shifted(cap.points.front(), passes, cap.points.size()))) ++run.sent;
    if (send_to(si, kHostImu, shifted(cap.imu.front(), passes, cap.imu.size()))) ++run.sent;
    for (int idle = 0; idle < 20;) idle = cycle() > 0 ? 0 : idle + 1;
  }
  rx.flush();
  take();
  ::close(sp);
  ::close(si);
  return run;
}

LivoxReceiverConfig config() {
  LivoxReceiverConfig rc;  // the flight binary's defaults (4 MiB SO_RCVBUF request, 100 ms windows)
  rc.host_ip = kLo;
  rc.point_port = kHostPoint;
  rc.imu_port = kHostImu;
  rc.sensor_ip = kLo;
  rc.sensor_point_port = kSrcPoint;
  rc.sensor_imu_port = kSrcImu;
  rc.crc = livox::CrcMode::kRequire;
  rc.track_clock_steps = false;  // replays at full speed: their stamps cannot follow our clock
  return rc;
}

void print_figures(const char* name, const BurstRun& r, const LivoxReceiver& rx) {
  const auto& c = rx.counters();
  const auto& a = rx.assembler();
  std::printf(
      "%s: sent %llu datagrams, delivered %llu, kernel dropped %llu, udp_cnt lost %llu; %llu points in %llu frames; "
      "receiver drops: no_buffer %llu frame_full %llu late %llu imu_queue_full %llu; held_for_room %llu\n",
      name, static_cast<unsigned long long>(r.sent), static_cast<unsigned long long>(c.datagrams.load()),
      static_cast<unsigned long long>(c.kernel_dropped.load()),
      static_cast<unsigned long long>(rx.decoder().lost_packets), static_cast<unsigned long long>(r.got.points.count),
      static_cast<unsigned long long>(r.got.frames), static_cast<unsigned long long>(a.points_no_buffer),
      static_cast<unsigned long long>(a.points_frame_full), static_cast<unsigned long long>(a.points_late),
      static_cast<unsigned long long>(c.imu_queue_full.load()),
      static_cast<unsigned long long>(c.held_for_room.load()));
}

// Nothing the kernel delivered is lost in the receiver: every datagram is accepted, every point
// of them is in a frame or was a "no return" record, every IMU record was taken.
void expect_nothing_lost_after_the_kernel(const BurstRun& r, const LivoxReceiver& rx) {
  const auto& c = rx.counters();
  const auto& d = rx.decoder();
  const auto& a = rx.assembler();
  EXPECT_EQ(c.datagrams.load() + c.kernel_dropped.load(), r.sent)
      << "every datagram sent is delivered or a counted kernel drop";
  // The udp_cnt gaps are the kernel's drops, but for the end of a frame lost with the next
  // frame's start (udp_cnt cannot tell how many that frame still had).
  EXPECT_LE(d.lost_packets, c.kernel_dropped.load());
  EXPECT_EQ(d.gaps == 0, c.kernel_dropped.load() == 0);
  EXPECT_EQ(d.accepted, c.datagrams.load());
  EXPECT_EQ(d.rejected(), 0u);
  EXPECT_EQ(c.foreign_sensor.load() + c.wrong_port.load() + c.truncated.load() + c.rejected.load(), 0u);
  EXPECT_EQ(a.points_no_buffer, 0u);
  EXPECT_EQ(a.frames_no_buffer, 0u);
  EXPECT_EQ(a.points_frame_full, 0u);
  EXPECT_EQ(a.points_late, 0u);
  EXPECT_EQ(r.got.points.count, d.points - a.points_no_return);
  EXPECT_EQ(c.imu_queue_full.load(), 0u);
  EXPECT_EQ(r.got.imu, d.imu_records);
}
}  // namespace

// The pool holds the burst the point socket's buffer can hold: one drain takes all of it.
TEST(LivoxReceiverBurst, FramePoolCoversTheKernelBuffer) {
  MonotonicClock clock;
  LivoxReceiver rx;
  std::string err;
  ASSERT_TRUE(rx.open(config(), clock, &err)) << err;
  const BurstCapacity& b = rx.burst();
  std::printf("SO_RCVBUF %d bytes: at most %zu point datagrams, %zu a window, %zu frames; pool %zu\n", b.rcvbuf_bytes,
              b.datagrams, b.datagrams_per_window, b.frames, b.pool);
  EXPECT_EQ(b.datagrams_per_window, 208u);  // 200,000 points/s, 96 a packet, 100 ms
  EXPECT_EQ(b.pool, cap::kLidarFramePool);
  EXPECT_EQ(b.datagrams, static_cast<std::size_t>(b.rcvbuf_bytes) / kMinPointDatagramTruesize + 1);
  EXPECT_LE(b.frames, b.pool) << "one drain can take a full buffer";
  if (b.rcvbuf_bytes == 8 << 20) {  // the 4 MiB request granted: 3,641 datagrams
    EXPECT_EQ(b.datagrams, 3641u);
    EXPECT_EQ(b.frames, 22u);
  }
}

// The capture once, at full speed: it fits the buffer, so every point of its ground truth arrives.
TEST(LivoxReceiverBurst, FullSpeedReplayDeliversTheTruth) {
  std::ifstream in(std::string(IRBL_HIL_CAPTURES) + "/forest_flight.truth.json");
  const nlohmann::json truth = nlohmann::json::parse(in);
  const Capture cap = load_capture();
  ASSERT_EQ(cap.points.size(), truth["point_packets"].get<std::size_t>());
  MonotonicClock clock;
  LivoxReceiver rx;
  std::string err;
  ASSERT_TRUE(rx.open(config(), clock, &err)) << err;
  if (rx.burst().datagrams < cap.points.size() + 1)
    GTEST_SKIP() << "SO_RCVBUF " << rx.burst().rcvbuf_bytes << " cannot hold the capture";
  const BurstRun r = run_burst(rx, cap, 1, false);
  print_figures("1 pass", r, rx);
  expect_nothing_lost_after_the_kernel(r, rx);
  EXPECT_EQ(rx.counters().kernel_dropped.load(), 0u);
  EXPECT_EQ(r.sent, truth["point_packets"].get<std::uint64_t>() + truth["imu_packets"].get<std::uint64_t>());
  EXPECT_EQ(r.got.points.count, truth["points"].get<std::uint64_t>());
  EXPECT_EQ(r.got.points.sum_x_mm, truth["sum_x_mm"].get<std::int64_t>());
  EXPECT_EQ(r.got.points.sum_y_mm, truth["sum_y_mm"].get<std::int64_t>());
  EXPECT_EQ(r.got.points.sum_z_mm, truth["sum_z_mm"].get<std::int64_t>());
  EXPECT_EQ(r.got.imu, truth["imu_packets"].get<std::uint64_t>());
}

// Ten passes back to back (27,410 datagrams, more than the buffer holds): what the kernel drops
// is counted, and nothing it delivered is lost after it.
TEST(LivoxReceiverBurst, TenPassesAtFullSpeedLoseNothingTheKernelDelivered) {
  const Capture cap = load_capture();
  MonotonicClock clock;
  LivoxReceiver rx;
  std::string err;
  ASSERT_TRUE(rx.open(config(), clock, &err)) << err;
  const BurstRun r = run_burst(rx, cap, 10, true);
  print_figures("10 passes", r, rx);
  EXPECT_EQ(r.sent, 10 * cap.is_imu.size() + 2);
  expect_nothing_lost_after_the_kernel(r, rx);
}
