#include "fake_sensor.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>

#include "irbl/hal/livox/byte_io.hpp"
#include "irbl/hal/livox/control_frame.hpp"
#include "irbl/hal/replay/pcap_file.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

namespace irbl::app {

namespace lv = hal::livox;

namespace {
int bind_udp(std::uint32_t ip, std::uint16_t port, std::string* error) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    if (error) *error = std::string("socket: ") + std::strerror(errno);
    return -1;
  }
  const int one = 1;
  (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  (void)::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(ip);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    if (error) *error = "bind port " + std::to_string(port) + ": " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  return fd;
}
std::int64_t mono_ns() {
  timespec t;
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}
}  // namespace

FakeSensor::~FakeSensor() {
  stop();
  for (int fd : {fd_disc_, fd_cmd_, fd_point_, fd_imu_})
    if (fd >= 0) ::close(fd);
}

bool FakeSensor::open(const FakeSensorConfig& cfg, std::string* error) {
  cfg_ = cfg;
  host_ip_ = cfg.host_ip;
  point_port_ = cfg.host_point_port;
  imu_port_ = cfg.host_imu_port;
  // Discovery arrives as a broadcast: listen on the wildcard address.
  if ((fd_disc_ = bind_udp(0, cfg.ports.discovery, error)) < 0) return false;
  if ((fd_cmd_ = bind_udp(cfg.ip, cfg.ports.lidar_cmd, error)) < 0) return false;
  if (!cfg.pcap.empty()) {
    if ((fd_point_ = bind_udp(cfg.ip, cfg.src_point_port, error)) < 0) return false;
    if ((fd_imu_ = bind_udp(cfg.ip, cfg.src_imu_port, error)) < 0) return false;
  }
  return true;
}

void FakeSensor::start() {
  running_ = true;
  control_ = std::thread([this] { control_loop(); });
  if (!cfg_.pcap.empty()) streamer_ = std::thread([this] { stream(); });
}

void FakeSensor::stop() {
  running_ = false;
  if (control_.joinable()) control_.join();
  if (streamer_.joinable()) streamer_.join();
}

void FakeSensor::control_loop() {
  std::array<std::uint8_t, 1500> rx{}, tx{};
  while (running_) {
    pollfd p[2] = {{fd_disc_, POLLIN, 0}, {fd_cmd_, POLLIN, 0}};
    if (::poll(p, 2, 20) <= 0) continue;
    for (int k = 0; k < 2; ++k) {
      if (!(p[k].revents & POLLIN)) continue;
      sockaddr_in from{};
      socklen_t fl = sizeof from;
      const ssize_t r = ::recvfrom(p[k].fd, rx.data(), rx.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
      if (r <= 0) continue;
      lv::CommandFrame req;
      if (lv::parse_command(std::span<const std::uint8_t>(rx.data(), static_cast<std::size_t>(r)), req) != lv::CommandStatus::kOk ||
          req.cmd_type != lv::kCmdTypeReq || req.sender != lv::kSenderHost) {
        ++stats_.bad_frames;
        continue;
      }
      std::array<std::uint8_t, 24> ack_data{};  // ret_code 0, dev_type 9 (A1)
      std::size_t ack_len = 3;
      if (req.cmd_id == lv::kCmdDiscovery) {
        ++stats_.discovery;
        ack_data[1] = 9;
        ack_len = ack_data.size();
      } else if (req.cmd_id == lv::kCmdParamConfig) {
        ++stats_.commands;
        // key/value list: key_num u16, rsvd u16, {key u16, len u16, value}
        const auto d = req.data;
        std::size_t off = 4;
        const std::size_t n = d.size() >= 2 ? lv::le::u16(d.data()) : 0;
        for (std::size_t i = 0; i < n && off + 4 <= d.size(); ++i) {
          const std::uint16_t key = lv::le::u16(d.data() + off);
          const std::uint16_t len = lv::le::u16(d.data() + off + 2);
          if (off + 4 + len > d.size()) break;
          const std::uint8_t* v = d.data() + off + 4;
          if ((key == lv::kKeyPointHostIpCfg || key == lv::kKeyImuHostIpCfg) && len == 8) {
            host_ip_ = static_cast<std::uint32_t>(v[0]) << 24 | static_cast<std::uint32_t>(v[1]) << 16 |
                       static_cast<std::uint32_t>(v[2]) << 8 | v[3];
            (key == lv::kKeyPointHostIpCfg ? point_port_ : imu_port_) = lv::le::u16(v + 4);
          } else if (key == lv::kKeyWorkMode && len == 1 && v[0] == lv::kWorkModeSampling) {
            stats_.sampling = true;
          }
          off += 4u + len;
        }
      } else {
        ack_data[0] = 1;  // unsupported command: non-zero ret_code
      }
      lv::CommandFrame ack;
      ack.seq = req.seq;
      ack.cmd_id = req.cmd_id;
      ack.cmd_type = lv::kCmdTypeAck;
      ack.sender = lv::kSenderLidar;
      ack.data = std::span<const std::uint8_t>(ack_data.data(), ack_len);
      const std::size_t n = lv::encode_command(ack, tx);
      // Reply from the socket that got the request (discovery: our discovery port).
      (void)::sendto(p[k].fd, tx.data(), n, 0, reinterpret_cast<const sockaddr*>(&from), fl);
    }
  }
}

void FakeSensor::stream() {
  while (running_ && !cfg_.stream_immediately && !stats_.sampling) ::usleep(1000);
  hal::replay::PcapReader reader;
  if (!running_ || !reader.open(cfg_.pcap)) {
    stats_.done_streaming = true;
    return;
  }
  std::int64_t stamp = 0, first = -1;
  std::span<const std::uint8_t> frame;
  const std::int64_t t0 = mono_ns();
  while (running_ && reader.next(stamp, frame)) {
    hal::replay::UdpEndpoints ep;
    std::span<const std::uint8_t> payload;
    if (hal::replay::parse_udp_frame(frame, ep, payload) != hal::replay::FrameStatus::kOk) continue;
    if (first < 0) first = stamp;
    if (cfg_.speed > 0) {
      const auto due = t0 + static_cast<std::int64_t>(static_cast<double>(stamp - first) / cfg_.speed);
      for (std::int64_t now; (now = mono_ns()) < due;) {
        const std::int64_t d = due - now;
        if (d > 200'000) ::usleep(static_cast<useconds_t>((d - 100'000) / 1000));
      }
    }
    const bool imu = ep.src_port == cfg_.src_imu_port || ep.dst_port == cfg_.host_imu_port;
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(imu ? imu_port_.load() : point_port_.load());
    to.sin_addr.s_addr = htonl(host_ip_.load());
    if (::sendto(imu ? fd_imu_ : fd_point_, payload.data(), payload.size(), 0, reinterpret_cast<const sockaddr*>(&to),
                 sizeof to) == static_cast<ssize_t>(payload.size()))
      ++stats_.sent;
  }
  stats_.done_streaming = true;
}

}  // namespace irbl::app
