// Preflight rows for the LiDAR port: the configured interface is up and holds lidar.host_ip, and
// the Livox sensor at lidar.sensor_ip answers discovery within deploy.discovery_timeout_s. The
// discovery is the flight binary's own (hal/linux LivoxControlClient, as Livox-SDK2 does it: from
// lidar.host_ip:56000 to 255.255.255.255:56000 once a second, the ACK from the sensor's port 56000;
// shared/specs/lidar-and-can-protocols.md A1, frames A2c).
#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "irbl/hal/linux/livox_control_client.hpp"
#include "net_link.hpp"
#include "preflight.hpp"

namespace irbl::app::preflight {
namespace {

namespace lx = hal::linux_backend;

struct Addr {
  bool found = false;
  std::string ifname;    ///< interface holding the address
  std::uint32_t ip = 0;  ///< host order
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
    a.ip = ntohl(want.s_addr);
    break;
  }
  freeifaddrs(list);
  return a;
}

std::string ip_text(std::uint32_t host_order) {
  in_addr a{htonl(host_order)};
  char b[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a, b, sizeof b);
  return b;
}

CheckResult probe(const FlightConfig& cfg, const Environment& env, const Addr& host) {
  const std::string& ifname = cfg.deploy.lidar_interface;
  std::uint32_t sensor_ip = 0;
  {
    in_addr a{};
    if (inet_pton(AF_INET, cfg.lidar.sensor_ip.c_str(), &a) != 1) {
      return {"lidar_discovery", Status::kFail, "lidar.sensor_ip " + cfg.lidar.sensor_ip + " is not an IPv4 address"};
    }
    sensor_ip = ntohl(a.s_addr);
  }
  lx::ControlPorts ports;
  ports.discovery = env.livox_discovery_port;
  ports.discovery_host = env.livox_discovery_port;
  ports.lidar_cmd = static_cast<std::uint16_t>(cfg.lidar.control_port);
  ports.host_cmd = static_cast<std::uint16_t>(cfg.lidar.control_port + 1);
  lx::LivoxControlClient ctl;
  std::string msg;
  // Bound to the LiDAR port when permitted (SO_BINDTODEVICE may need CAP_NET_RAW); bound to
  // lidar.host_ip alone, the broadcast still leaves on the interface holding that address.
  lx::ControlError e = ctl.open(host.ip, ports, &msg, ifname);
  if (e != lx::ControlError::kOk) e = ctl.open(host.ip, ports, &msg);
  if (e != lx::ControlError::kOk) {
    return {"lidar_discovery", Status::kFail, msg + " (another Livox client running?)"};
  }
  lx::DiscoveredSensor found;
  const int timeout_ms = static_cast<int>(std::lround(cfg.deploy.discovery_timeout_s * 1000.0));
  e = ctl.discover(0xFFFFFFFFu, timeout_ms, found, &msg, sensor_ip);
  if (e == lx::ControlError::kOk) {
    return {"lidar_discovery", Status::kPass,
            "sensor " + cfg.lidar.sensor_ip + " answered discovery in " + std::to_string(found.waited_ms) + " ms (" +
                std::to_string(found.requests) + " request" + (found.requests == 1 ? "" : "s") +
                (found.sn.empty() ? "" : ", sn " + found.sn) + ")"};
  }
  if (e == lx::ControlError::kSocket) return {"lidar_discovery", Status::kFail, "send discovery: " + msg};
  std::string others;
  for (std::uint32_t ip : ctl.other_sensor_ips())
    if (ip != 0) append_item(others, ip_text(ip));
  if (!others.empty()) {
    return {"lidar_discovery", Status::kFail,
            "no answer from lidar.sensor_ip " + cfg.lidar.sensor_ip + "; answers came from " + others};
  }
  char t[32];
  std::snprintf(t, sizeof t, "%.1f", cfg.deploy.discovery_timeout_s);
  const std::uint64_t bad = ctl.bad_replies() + ctl.wrong_port_replies();
  return {"lidar_discovery", Status::kFail,
          std::string("no discovery answer within ") + t + " s (sent from " + cfg.lidar.host_ip + ":" +
              std::to_string(ports.discovery_host) + " to 255.255.255.255:" + std::to_string(ports.discovery) + " on " +
              ifname + (bad ? ", " + std::to_string(bad) + " malformed or misdirected replies ignored)" : ")")};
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
    link.detail = ifname + " is " +
                  (l.admin_up() ? std::string("up without carrier (") + l.operstate + ")" : std::string("down"));
  } else if (!a.found) {
    link.detail = ifname + " up but nothing holds lidar.host_ip " + cfg.lidar.host_ip;
  } else if (a.ifname != ifname) {
    link.detail = std::string("lidar.host_ip ") + cfg.lidar.host_ip + " is on " + a.ifname + ", not on " + ifname;
  } else {
    link = {"lidar_link", Status::kPass, ifname + " up (" + l.operstate + ") with " + cfg.lidar.host_ip};
  }
  if (link.status == Status::kFail)
    return {link, {"lidar_discovery", Status::kFail, "not probed: LiDAR link not ready"}};
  return {link, probe(cfg, env, a)};
}

}  // namespace irbl::app::preflight
