#include "irbl/hal/linux/livox_control_client.hpp"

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

#include "irbl/hal/livox/control_frame.hpp"

namespace irbl::hal::linux_backend {

namespace lv = hal::livox;

const char* to_string(ControlError e) {
  switch (e) {
    case ControlError::kOk: return "ok";
    case ControlError::kSocket: return "socket error";
    case ControlError::kNoAnswer: return "no answer from the sensor";
    case ControlError::kBadReply: return "no valid reply";
    case ControlError::kRefused: return "refused by the sensor";
  }
  return "unknown";
}

namespace {
std::int64_t mono_ms() {
  timespec t;
  ::clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1000 + t.tv_nsec / 1'000'000;
}
std::string ip_text(std::uint32_t ip) {
  in_addr a{htonl(ip)};
  char b[INET_ADDRSTRLEN];
  ::inet_ntop(AF_INET, &a, b, sizeof b);
  return b;
}
int bind_udp(std::uint32_t ip, std::uint16_t port, bool broadcast, const std::string& ifname, std::string* message) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    if (message) *message = std::string("socket: ") + std::strerror(errno);
    return -1;
  }
  const int one = 1;
  (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (broadcast) (void)::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
  if (!ifname.empty() &&
      ::setsockopt(fd, SOL_SOCKET, SO_BINDTODEVICE, ifname.c_str(), static_cast<socklen_t>(ifname.size())) != 0) {
    if (message) *message = "SO_BINDTODEVICE " + ifname + ": " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(ip);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    if (message) *message = "bind " + ip_text(ip) + ":" + std::to_string(port) + ": " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  return fd;
}
bool send_to(int fd, std::uint32_t ip, std::uint16_t port, const std::uint8_t* b, std::size_t n, std::string* message) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(ip);
  if (::sendto(fd, b, n, 0, reinterpret_cast<const sockaddr*>(&a), sizeof a) != static_cast<ssize_t>(n)) {
    if (message) *message = "send to " + ip_text(ip) + ":" + std::to_string(port) + ": " + std::strerror(errno);
    return false;
  }
  return true;
}
}  // namespace

LivoxControlClient::~LivoxControlClient() { close(); }

void LivoxControlClient::close() {
  for (int* fd : {&fd_cmd_, &fd_disc_, &fd_bcast_}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
}

ControlError LivoxControlClient::open(std::uint32_t host_ip, const ControlPorts& ports, std::string* message,
                                      const std::string& interface) {
  close();
  ports_ = ports;
  fd_cmd_ = bind_udp(host_ip, ports.host_cmd, false, interface, message);
  if (fd_cmd_ < 0) return ControlError::kSocket;
  // As SDK2: discovery goes out from host_ip, so the kernel sends the limited broadcast on that
  // address's interface without a route to it; unicast ACKs come back to this socket.
  fd_disc_ = bind_udp(host_ip, ports.discovery_host, true, interface, message);
  if (fd_disc_ < 0) return ControlError::kSocket;
  // A socket bound to host_ip gets no broadcasts: the MID-360 broadcasts its ACK, so a second one
  // listens on 255.255.255.255 (the wildcard socket above already does when host_ip is 0).
  if (host_ip != 0) {
    fd_bcast_ = bind_udp(INADDR_BROADCAST, ports.discovery_host, true, interface, message);
    if (fd_bcast_ < 0) return ControlError::kSocket;
  }
  return ControlError::kOk;
}

ControlError LivoxControlClient::discover(std::uint32_t target, int timeout_ms, DiscoveredSensor& out,
                                          std::string* message, std::uint32_t expect_ip, int resend_ms) {
  std::array<std::uint8_t, 64> buf{};
  const std::int64_t t0 = mono_ms(), deadline = t0 + timeout_ms;
  std::int64_t next_send = t0;
  int sent = 0, send_failures = 0;
  std::string send_error;
  bool any = false;
  std::array<std::uint8_t, 1500> rx{};
  for (std::int64_t now; (now = mono_ms()) < deadline;) {
    if (now >= next_send) {  // SDK2 broadcasts once a second until a sensor answers
      lv::CommandFrame req;
      req.seq = seq_++;
      req.cmd_id = lv::kCmdDiscovery;
      const std::size_t n = lv::encode_command(req, buf);
      if (send_to(fd_disc_, target, ports_.discovery, buf.data(), n, &send_error)) {
        ++sent;
      } else {
        ++send_failures;  // e.g. the interface is not up yet: try again at the next period
      }
      next_send = now + (resend_ms > 0 ? resend_ms : timeout_ms);
    }
    pollfd p[2] = {{fd_disc_, POLLIN, 0}, {fd_bcast_, POLLIN, 0}};
    const auto wait = static_cast<int>(std::max<std::int64_t>(0, std::min(next_send, deadline) - mono_ms()));
    if (::poll(p, fd_bcast_ >= 0 ? 2 : 1, wait) <= 0) continue;
    for (const pollfd& pf : p) {
      if (pf.fd < 0 || !(pf.revents & POLLIN)) continue;
      sockaddr_in from{};
      socklen_t fl = sizeof from;
      const ssize_t r = ::recvfrom(pf.fd, rx.data(), rx.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
      if (r <= 0) continue;
      lv::CommandFrame ack;
      const bool parsed =
          lv::parse_command(std::span<const std::uint8_t>(rx.data(), static_cast<std::size_t>(r)), ack) == lv::CommandStatus::kOk;
      if (parsed && ack.cmd_type == lv::kCmdTypeReq && ack.sender == lv::kSenderHost) continue;  // a broadcast of ours
      if (!parsed || ack.cmd_id != lv::kCmdDiscovery || ack.cmd_type != lv::kCmdTypeAck || ack.sender != lv::kSenderLidar) {
        ++bad_replies_;
        any = true;
        continue;
      }
      if (ntohs(from.sin_port) != ports_.discovery) {  // A1: a sensor answers discovery from 56000
        ++wrong_port_replies_;
        any = true;
        continue;
      }
      if (expect_ip != 0 && ntohl(from.sin_addr.s_addr) != expect_ip) {
        ++other_sensors_;
        const std::uint32_t ip = ntohl(from.sin_addr.s_addr);
        for (std::uint32_t& slot : other_ips_) {
          if (slot == ip) break;
          if (slot == 0) {
            slot = ip;
            break;
          }
        }
        any = true;
        continue;
      }
      out = DiscoveredSensor{};
      out.ip = ntohl(from.sin_addr.s_addr);
      out.requests = sent;
      out.waited_ms = static_cast<int>(mono_ms() - t0);
      out.ret_code = ack.data.empty() ? 0 : ack.data[0];
      if (ack.data.size() >= 24) {  // DetectionData: ret_code, dev_type, sn[16], lidar_ip[4], cmd_port
        const std::uint8_t* d = ack.data.data();
        out.dev_type = d[1];
        const auto* sn = reinterpret_cast<const char*>(d + 2);
        out.sn.assign(sn, ::strnlen(sn, 16));
        out.lidar_ip = static_cast<std::uint32_t>(d[18]) << 24 | static_cast<std::uint32_t>(d[19]) << 16 |
                       static_cast<std::uint32_t>(d[20]) << 8 | d[21];
        out.cmd_port = static_cast<std::uint16_t>(d[22] | d[23] << 8);
      }
      return ControlError::kOk;
    }
  }
  if (sent == 0) {
    if (message) *message = send_error + " (" + std::to_string(send_failures) + " discovery sends failed)";
    return ControlError::kSocket;
  }
  if (message) {
    *message = "no discovery ACK from " + std::string(expect_ip ? "MID-360 " + ip_text(expect_ip) : "a MID-360") +
               " within " + std::to_string(timeout_ms) + " ms (" + std::to_string(sent) + " requests to " +
               ip_text(target) + ":" + std::to_string(ports_.discovery) + ")";
    if (send_failures > 0) *message += "; " + std::to_string(send_failures) + " sends failed: " + send_error;
    std::string others;
    for (std::uint32_t ip : other_ips_) {
      if (ip == 0) continue;
      if (!others.empty()) others += ',';
      others += ip_text(ip);  // appended, not "," + string: GCC 12's -Wrestrict misfires on that at -O3
    }
    if (!others.empty()) *message += "; ACKs came from " + others;
  }
  return any ? ControlError::kBadReply : ControlError::kNoAnswer;
}

ControlError LivoxControlClient::request(std::uint32_t sensor_ip, std::uint16_t cmd_id, const std::uint8_t* data,
                                         std::size_t len, int timeout_ms, std::string* message) {
  std::array<std::uint8_t, lv::kCmdMaxLength> buf{};
  lv::CommandFrame req;
  req.seq = seq_++;
  req.cmd_id = cmd_id;
  req.data = std::span<const std::uint8_t>(data, len);
  const std::size_t n = lv::encode_command(req, buf);
  if (n == 0) {
    if (message) *message = "command too long";
    return ControlError::kSocket;
  }
  if (!send_to(fd_cmd_, sensor_ip, ports_.lidar_cmd, buf.data(), n, message)) return ControlError::kSocket;
  const std::int64_t deadline = mono_ms() + timeout_ms;
  bool any = false;
  std::array<std::uint8_t, 1500> rx{};
  for (std::int64_t left; (left = deadline - mono_ms()) > 0;) {
    pollfd p{fd_cmd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    sockaddr_in from{};
    socklen_t fl = sizeof from;
    const ssize_t r = ::recvfrom(fd_cmd_, rx.data(), rx.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
    if (r <= 0) continue;
    lv::CommandFrame ack;
    any = true;
    if (ntohl(from.sin_addr.s_addr) != sensor_ip) {
      ++foreign_replies_;  // only the sensor asked may answer
      continue;
    }
    if (ntohs(from.sin_port) != ports_.lidar_cmd) {
      ++wrong_port_replies_;  // A1: the sensor answers from its command port only
      continue;
    }
    // A2c: the ACK echoes seq_num.
    if (lv::parse_command(std::span<const std::uint8_t>(rx.data(), static_cast<std::size_t>(r)), ack) != lv::CommandStatus::kOk ||
        ack.seq != req.seq || ack.cmd_id != cmd_id || ack.cmd_type != lv::kCmdTypeAck) {
      ++bad_replies_;
      continue;
    }
    // ACK data starts with ret_code (0 = success), per Livox-SDK2's LivoxLidarAsyncControlResponse.
    if (!ack.data.empty() && ack.data[0] != 0) {
      if (message) *message = "sensor " + ip_text(sensor_ip) + " refused cmd " + std::to_string(cmd_id) + " (ret_code " +
                              std::to_string(ack.data[0]) + ")";
      return ControlError::kRefused;
    }
    return ControlError::kOk;
  }
  if (message) *message = "no ACK from " + ip_text(sensor_ip) + ":" + std::to_string(ports_.lidar_cmd) + " within " +
                          std::to_string(timeout_ms) + " ms";
  return any ? ControlError::kBadReply : ControlError::kNoAnswer;
}

ControlError LivoxControlClient::set_host(std::uint32_t sensor_ip, std::uint32_t host_ip, std::uint16_t point_port,
                                          std::uint16_t imu_port, int timeout_ms, std::string* message,
                                          std::uint16_t lidar_point_port, std::uint16_t lidar_imu_port) {
  std::array<std::uint8_t, 64> body{};
  lv::KeyValueWriter kv(body);
  const std::uint8_t ip[4] = {static_cast<std::uint8_t>(host_ip >> 24), static_cast<std::uint8_t>(host_ip >> 16),
                              static_cast<std::uint8_t>(host_ip >> 8), static_cast<std::uint8_t>(host_ip)};
  (void)kv.add_host_ip(lv::kKeyPointHostIpCfg, ip, point_port, lidar_point_port);
  (void)kv.add_host_ip(lv::kKeyImuHostIpCfg, ip, imu_port, lidar_imu_port);
  return request(sensor_ip, lv::kCmdParamConfig, kv.bytes().data(), kv.bytes().size(), timeout_ms, message);
}

ControlError LivoxControlClient::start_sampling(std::uint32_t sensor_ip, int timeout_ms, std::string* message) {
  std::array<std::uint8_t, 16> body{};
  lv::KeyValueWriter kv(body);
  const std::uint8_t mode = lv::kWorkModeSampling;
  (void)kv.add(lv::kKeyWorkMode, std::span<const std::uint8_t>(&mode, 1));
  return request(sensor_ip, lv::kCmdParamConfig, kv.bytes().data(), kv.bytes().size(), timeout_ms, message);
}

}  // namespace irbl::hal::linux_backend
