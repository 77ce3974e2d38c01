#include "fake_sensor.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <memory>

#include "fake_sensor_points.hpp"
#include "irbl/hal/livox/control_frame.hpp"
#include "irbl/hal/replay/pcap_file.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

namespace irbl::app {

namespace lv = hal::livox;

namespace {
int bind_udp(std::uint32_t ip, std::uint16_t port, bool pktinfo, std::string* error) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    if (error) *error = std::string("socket: ") + std::strerror(errno);
    return -1;
  }
  const int one = 1;
  (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  (void)::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
  if (pktinfo) (void)::setsockopt(fd, IPPROTO_IP, IP_PKTINFO, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(ip);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    if (error) *error = "bind port " + std::to_string(port) + ": " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  if (ip != 0) {  // datagrams to a multicast group (set_host gave one) leave on our address's interface
    in_addr ifa{};
    ifa.s_addr = htonl(ip);
    (void)::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_IF, &ifa, sizeof ifa);
  }
  return fd;
}
std::int64_t mono_ns() {
  timespec t;
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}
bool send_udp(int fd, std::uint32_t ip, std::uint16_t port, const std::uint8_t* b, std::size_t n) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  to.sin_addr.s_addr = htonl(ip);
  return ::sendto(fd, b, n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) == static_cast<ssize_t>(n);
}
}  // namespace

FakeSensor::~FakeSensor() {
  stop();
  for (int fd : {fd_disc_, fd_cmd_, fd_push_, fd_point_, fd_imu_})
    if (fd >= 0) ::close(fd);
}

bool FakeSensor::open(const FakeSensorConfig& cfg, std::string* error) {
  cfg_ = cfg;
  FakeSensorIdentity id;
  id.sn.fill('\0');
  std::memcpy(id.sn.data(), cfg.sn.data(), std::min<std::size_t>(cfg.sn.size(), id.sn.size() - 1));
  id.ip = cfg.ip;
  id.cmd_port = cfg.ports.lidar_cmd;
  FakeSensorParams p;
  p.push = {cfg.host_ip, cfg.host_push_port, cfg.src_push_port};
  p.point = {cfg.host_ip, cfg.host_point_port, cfg.src_point_port};
  p.imu = {cfg.host_ip, cfg.host_imu_port, cfg.src_imu_port};
  {
    std::lock_guard<std::mutex> lock(mu_);
    control_ = FakeSensorControl(id, p);
    if (cfg.stream_immediately) control_.set_streaming(true);
  }
  stats_.sampling = cfg.stream_immediately;
  // Discovery arrives as a broadcast: listen on the wildcard address (IP_PKTINFO gives the
  // local address it came in on, the ACK's lidar_ip when we are bound to any address).
  if ((fd_disc_ = bind_udp(0, cfg.ports.discovery, true, error)) < 0) return false;
  if ((fd_cmd_ = bind_udp(cfg.ip, cfg.ports.lidar_cmd, false, error)) < 0) return false;
  if (cfg.push_period_ms > 0 && (fd_push_ = bind_udp(cfg.ip, cfg.src_push_port, false, error)) < 0) return false;
  if (!cfg.pcap.empty()) {
    if ((fd_point_ = bind_udp(cfg.ip, cfg.src_point_port, false, error)) < 0) return false;
    if ((fd_imu_ = bind_udp(cfg.ip, cfg.src_imu_port, false, error)) < 0) return false;
  }
  return true;
}

FakeSensorParams FakeSensor::params() const {
  std::lock_guard<std::mutex> lock(mu_);
  return control_.params();
}

void FakeSensor::start() {
  running_ = true;
  control_thread_ = std::thread([this] { control_loop(); });
  if (!cfg_.pcap.empty()) streamer_ = std::thread([this] { stream(); });
}

void FakeSensor::stop() {
  running_ = false;
  if (control_thread_.joinable()) control_thread_.join();
  if (streamer_.joinable()) streamer_.join();
}

void FakeSensor::send_push(std::uint64_t now_ns) {
  std::array<std::uint8_t, lv::kCmdMaxLength> tx{};
  std::size_t n = 0;
  HostIpCfg to;
  {
    std::lock_guard<std::mutex> lock(mu_);
    to = control_.params().push;
    if (to.ip == 0) return;
    n = control_.push(now_ns, tx);
  }
  if (n > 0 && send_udp(fd_push_, to.ip, to.host_port, tx.data(), n)) ++stats_.pushes;
}

void FakeSensor::control_loop() {
  std::array<std::uint8_t, 1500> rx{};
  std::array<std::uint8_t, lv::kCmdMaxLength> tx{};
  const std::int64_t boot = mono_ns();
  const std::int64_t ready = boot + static_cast<std::int64_t>(cfg_.boot_delay_ms) * 1'000'000;
  std::int64_t next_push = ready;
  std::uint64_t wrong_port = 0;  // a command on 56000 or a discovery on the command port
  while (running_) {
    const auto now = static_cast<std::uint64_t>(mono_ns() - boot);  // sensor time: since power-on
    if (fd_push_ >= 0 && mono_ns() >= next_push) {
      send_push(now);
      next_push += static_cast<std::int64_t>(cfg_.push_period_ms) * 1'000'000;
    }
    pollfd p[2] = {{fd_disc_, POLLIN, 0}, {fd_cmd_, POLLIN, 0}};
    if (::poll(p, 2, 20) <= 0) continue;
    for (int k = 0; k < 2; ++k) {
      if (!(p[k].revents & POLLIN)) continue;
      sockaddr_in from{};
      alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(in_pktinfo))];
      iovec iov{rx.data(), rx.size()};
      msghdr h{};
      h.msg_name = &from;
      h.msg_namelen = sizeof from;
      h.msg_iov = &iov;
      h.msg_iovlen = 1;
      h.msg_control = ctrl;
      h.msg_controllen = sizeof ctrl;
      const ssize_t r = ::recvmsg(p[k].fd, &h, 0);
      if (r <= 0 || mono_ns() < ready) continue;  // still booting: requests go unanswered
      const std::span<const std::uint8_t> req(rx.data(), static_cast<std::size_t>(r));
      // 56000 takes only discovery, the command port everything else (MID-360 protocol, port table).
      lv::CommandFrame peek;
      const bool parsed = lv::parse_command(req, peek) == lv::CommandStatus::kOk;
      if (parsed && (peek.cmd_id == lv::kCmdDiscovery) != (k == 0)) {
        ++wrong_port;
        continue;
      }
      std::size_t n = 0;
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (k == 0 && cfg_.ip == 0) {
          for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
            if (c->cmsg_level != IPPROTO_IP || c->cmsg_type != IP_PKTINFO) continue;
            in_pktinfo pi;
            std::memcpy(&pi, CMSG_DATA(c), sizeof pi);
            control_.set_ip(ntohl(pi.ipi_spec_dst.s_addr));
          }
        }
        n = control_.handle(req, now, tx);
        const FakeControlCounters& c = control_.counters();
        stats_.discovery = c.discovery;
        stats_.commands = c.param_config;
        stats_.queries = c.query;
        stats_.bad_frames = c.bad_frames + wrong_port;
        stats_.sampling = control_.params().cur_work_state == kStateSampling;
      }
      // Reply from the socket that got the request (discovery: 56000; commands: 56100).
      if (n > 0) (void)::sendto(p[k].fd, tx.data(), n, 0, reinterpret_cast<const sockaddr*>(&from), sizeof from);
    }
  }
}

void FakeSensor::stream() {
  while (running_ && !stats_.sampling) ::usleep(1000);
  hal::replay::PcapReader reader;
  if (!running_ || !reader.open(cfg_.pcap)) {
    stats_.done_streaming = true;
    return;
  }
  std::int64_t stamp = 0, first = -1;
  std::span<const std::uint8_t> frame;
  std::int64_t t0 = mono_ns();
  auto out = std::make_unique<StreamPackets>();
  while (running_ && reader.next(stamp, frame)) {
    hal::replay::UdpEndpoints ep;
    std::span<const std::uint8_t> payload;
    if (hal::replay::parse_udp_frame(frame, ep, payload) != hal::replay::FrameStatus::kOk ||
        payload.size() < lv::kHeaderSize)
      continue;
    if (first < 0) first = stamp;
    // Not sampling (key 0x001A set to idle or ready): hold the stream, and the capture clock with it.
    if (!stats_.sampling) {
      const std::int64_t held = mono_ns();
      while (running_ && !stats_.sampling) ::usleep(1000);
      t0 += mono_ns() - held;
    }
    if (cfg_.speed > 0) {
      const auto due = t0 + static_cast<std::int64_t>(static_cast<double>(stamp - first) / cfg_.speed);
      for (std::int64_t now; (now = mono_ns()) < due;) {
        const std::int64_t d = due - now;
        if (d > 200'000) ::usleep(static_cast<useconds_t>((d - 100'000) / 1000));
      }
    }
    FakeSensorParams p = params();
    const bool imu = payload[lv::kOffDataType] == static_cast<std::uint8_t>(lv::DataType::kImu);
    if (imu) {
      if (p.imu_data_en == 0) continue;  // key 0x001C: IMU push off
      if (send_udp(fd_imu_, p.imu.ip, p.imu.host_port, payload.data(), payload.size())) ++stats_.sent;
      continue;
    }
    if (reencode_points(payload, p.pcl_data_type, *out) == 0) continue;
    for (int i = 0; i < out->count; ++i)
      if (send_udp(fd_point_, p.point.ip, p.point.host_port, out->buf[static_cast<std::size_t>(i)].data(),
                   out->len[static_cast<std::size_t>(i)]))
        ++stats_.sent;
  }
  stats_.done_streaming = true;
}

}  // namespace irbl::app
