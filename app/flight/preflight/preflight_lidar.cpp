// Preflight rows for the LiDAR port: the configured interface is up and holds lidar.host_ip, and
// a Livox sensor answers discovery (broadcast to UDP 56000, answer broadcast to 56001:
// shared/specs/lidar-and-can-protocols.md A1, frames A2c) from lidar.sensor_ip within
// deploy.discovery_timeout_s.
#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>

#include "livox_discovery.hpp"
#include "net_link.hpp"
#include "preflight.hpp"

namespace irbl::app::preflight {
namespace {

struct Addr {
  bool found = false;
  std::string ifname;  ///< interface holding the address
  in_addr broadcast{};
};

Addr find_address(const std::string& ip) {
  Addr a;
  in_addr want{};
  if (inet_pton(AF_INET, ip.c_str(), &want) != 1) return a;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return a;
  for (ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
    const auto* sin = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
    if (sin->sin_addr.s_addr != want.s_addr) continue;
    a.found = true;
    a.ifname = i->ifa_name;
    if ((i->ifa_flags & IFF_BROADCAST) && i->ifa_broadaddr) {
      a.broadcast = reinterpret_cast<const sockaddr_in*>(i->ifa_broadaddr)->sin_addr;
    } else {
      a.broadcast.s_addr = htonl(INADDR_BROADCAST);
    }
    break;
  }
  freeifaddrs(list);
  return a;
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

CheckResult probe(const FlightConfig& cfg, const Addr& host) {
  const std::string& ifname = cfg.deploy.lidar_interface;
  Fd s(socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  if (s.get() < 0) return {"lidar_discovery", Status::kFail, std::string("socket: ") + std::strerror(errno)};
  const int one = 1;
  setsockopt(s.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  setsockopt(s.get(), SOL_SOCKET, SO_BROADCAST, &one, sizeof one);
  // Keep the broadcast on the LiDAR port (needs CAP_NET_RAW on old kernels; the address check
  // below still filters answers when this is refused).
  (void)setsockopt(s.get(), SOL_SOCKET, SO_BINDTODEVICE, ifname.c_str(), static_cast<socklen_t>(ifname.size()));
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(livox::kDiscoveryListenPort);
  local.sin_addr.s_addr = htonl(INADDR_ANY);  // the answer is broadcast: bind the wildcard
  if (bind(s.get(), reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    return {"lidar_discovery", Status::kFail,
            std::string("bind UDP ") + std::to_string(livox::kDiscoveryListenPort) + ": " + std::strerror(errno) +
                " (another Livox client running?)"};
  }
  std::array<std::uint8_t, livox::kHeaderSize> req{};
  const std::uint32_t seq = 0x1B10u;
  livox::build_discovery_request(seq, req);
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(livox::kDiscoveryPort);
  dst.sin_addr = host.broadcast;
  if (sendto(s.get(), req.data(), req.size(), 0, reinterpret_cast<const sockaddr*>(&dst), sizeof dst) < 0) {
    return {"lidar_discovery", Status::kFail, std::string("send discovery: ") + std::strerror(errno)};
  }
  char bcast[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &host.broadcast, bcast, sizeof bcast);
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration<double>(cfg.deploy.discovery_timeout_s);
  std::string others;
  int bad = 0;
  std::array<std::uint8_t, livox::kMaxFrame> buf{};
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{s.get(), POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    sockaddr_in from{};
    socklen_t fl = sizeof from;
    const ssize_t n = recvfrom(s.get(), buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
    if (n <= 0) continue;
    livox::DiscoveryAck ack;
    const livox::AckError e = livox::parse_discovery_ack(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), ack);
    if (e != livox::AckError::kOk) {
      ++bad;  // our own request comes back on the broadcast too: not an ACK
      continue;
    }
    char ip[INET_ADDRSTRLEN] = {};
    inet_ntop(AF_INET, &from.sin_addr, ip, sizeof ip);
    if (cfg.lidar.sensor_ip == ip) {
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      char t[32];
      std::snprintf(t, sizeof t, "%.1f", ms);
      return {"lidar_discovery", Status::kPass, std::string("sensor ") + cfg.lidar.sensor_ip + " answered discovery in " + t + " ms"};
    }
    append_item(others, ip);
  }
  if (!others.empty()) {
    return {"lidar_discovery", Status::kFail,
            std::string("no answer from lidar.sensor_ip ") + cfg.lidar.sensor_ip + "; answers came from " + others};
  }
  char t[32];
  std::snprintf(t, sizeof t, "%.1f", cfg.deploy.discovery_timeout_s);
  return {"lidar_discovery", Status::kFail,
          std::string("no discovery answer within ") + t + " s (sent to " + bcast + ":56000 on " + ifname +
              (bad ? std::string(", ") + std::to_string(bad) + " non-ACK frames ignored)" : ")")};
}

}  // namespace

std::vector<CheckResult> check_lidar(const FlightConfig& cfg, const Environment& env) {
  const std::string& ifname = cfg.deploy.lidar_interface;
  const LinkState l = read_link(env.sys_root, ifname);
  const Addr a = find_address(cfg.lidar.host_ip);
  CheckResult link{"lidar_link", Status::kFail, ""};
  if (!l.exists) {
    link.detail = ifname + ": no such interface";
  } else if (!l.usable()) {
    link.detail = ifname + " is " + (l.admin_up() ? std::string("up without carrier (") + l.operstate + ")" : std::string("down"));
  } else if (!a.found) {
    link.detail = ifname + " up but nothing holds lidar.host_ip " + cfg.lidar.host_ip;
  } else if (a.ifname != ifname) {
    link.detail = std::string("lidar.host_ip ") + cfg.lidar.host_ip + " is on " + a.ifname + ", not on " + ifname;
  } else {
    link = {"lidar_link", Status::kPass, ifname + " up (" + l.operstate + ") with " + cfg.lidar.host_ip};
  }
  if (link.status == Status::kFail) return {link, {"lidar_discovery", Status::kFail, "not probed: LiDAR link not ready"}};
  return {link, probe(cfg, a)};
}

}  // namespace irbl::app::preflight
