// Preflight rows for the inputs: is the odometry authenticated (odometry.key_file), does it take
// one sender only (odometry.source_ip), and can the odometry and LiDAR sockets be reached from a
// routed network (bound to 0.0.0.0, or to an address of an interface with a default route or a
// gateway route). Linux takes a datagram for any local address on any interface (the weak host
// model), so an unrouted bind address only keeps out what is routed to us; the source filter and
// the key cover the attached segments. The decisions are pure functions of a NetView, tested on
// injected data; read_net_view() fills it from getifaddrs() and /proc/net/route.
#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <sstream>

#include "irbl/hal/linux/key_file.hpp"
#include "preflight.hpp"

namespace irbl::app::preflight {
namespace {

bool parse_ip(const std::string& text, std::uint32_t& host_order) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  host_order = ntohl(a.s_addr);
  return true;
}

std::string list_of(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& i : v) append_item(s, i);
  return s;
}

}  // namespace

std::vector<std::string> routed_interfaces(const std::string& text) {
  // Iface Destination Gateway Flags RefCnt Use Metric Mask ... (hex, network order); RTF_GATEWAY = 0x2.
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string ifname, dest, gw, flags, refcnt, use, metric, mask;
    if (!(f >> ifname >> dest >> gw >> flags >> refcnt >> use >> metric >> mask)) continue;
    const unsigned long d = std::strtoul(dest.c_str(), nullptr, 16), m = std::strtoul(mask.c_str(), nullptr, 16),
                        fl = std::strtoul(flags.c_str(), nullptr, 16);
    const bool is_default = d == 0 && m == 0, via_gateway = (fl & 0x2UL) != 0;
    if ((is_default || via_gateway) && std::find(out.begin(), out.end(), ifname) == out.end()) out.push_back(ifname);
  }
  return out;
}

NetView read_net_view(const Environment& env) {
  NetView v;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) == 0) {
    for (ifaddrs* i = list; i; i = i->ifa_next) {
      if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
      const auto* sin = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
      v.addresses.push_back({i->ifa_name, ntohl(sin->sin_addr.s_addr)});
    }
    freeifaddrs(list);
  }
  std::string routes;
  if (read_text(env.sys_root + "/proc/net/route", routes)) v.routed = routed_interfaces(routes);
  return v;
}

CheckResult exposure_row(const std::string& name, const std::string& what, const std::string& bind_ip,
                         const NetView& net) {
  std::uint32_t ip = 0;
  if (!parse_ip(bind_ip, ip)) return {name, Status::kFail, what + " " + bind_ip + " is not an IPv4 address"};
  if (ip == 0) {
    return {name, Status::kWarn,
            what + " 0.0.0.0: reachable from every interface" +
                (net.routed.empty() ? std::string() : ", routed ones included (" + list_of(net.routed) + ")")};
  }
  if ((ip >> 24) == 127) return {name, Status::kPass, what + " " + bind_ip + " on loopback: not reachable from a network"};
  const auto held = std::find_if(net.addresses.begin(), net.addresses.end(), [&](const NetAddress& a) { return a.ip == ip; });
  if (held == net.addresses.end()) {
    return {name, Status::kFail, what + " " + bind_ip + " is not an address of this machine (the flight cannot bind it)"};
  }
  if (std::find(net.routed.begin(), net.routed.end(), held->ifname) != net.routed.end()) {
    return {name, Status::kWarn, what + " " + bind_ip + " is on " + held->ifname + ", which has a default or gateway route"};
  }
  return {name, Status::kPass, what + " " + bind_ip + " on " + held->ifname + " (no default or gateway route)"};
}

CheckResult odometry_auth_row(const std::string& key_file, int key_error, const std::string& key_error_text,
                              const std::string& detail) {
  if (key_file.empty()) {
    return {"odom_auth", Status::kWarn, "no odometry.key_file: odometry messages are not authenticated"};
  }
  if (key_error != 0) {
    return {"odom_auth", Status::kFail,
            "odometry.key_file " + key_file + ": " + key_error_text + (detail.empty() ? "" : " (" + detail + ")") +
                ": the flight refuses to start"};
  }
  return {"odom_auth", Status::kPass,
          "odometry.key_file " + key_file + " (" + detail + "): only signed messages are taken"};
}

CheckResult odometry_source_row(const std::string& source_ip, int source_port) {
  std::uint32_t ip = 0;
  if (!parse_ip(source_ip, ip)) {
    return {"odom_source", Status::kFail, "odometry.source_ip " + source_ip + " is not an IPv4 address"};
  }
  if (ip == 0) return {"odom_source", Status::kWarn, "odometry.source_ip 0.0.0.0: datagrams from any sender are taken"};
  // Appended piecewise: GCC 12's -Wrestrict misfires on a literal + std::string rvalue at -O3.
  std::string what = "only datagrams from " + source_ip;
  if (source_port != 0) {
    what += ":";
    what += std::to_string(source_port);
  } else {
    what += " (any port)";
  }
  return {"odom_source", Status::kPass, what};
}

std::vector<CheckResult> check_inputs(const FlightConfig& cfg, const Environment& env) {
  namespace lx = hal::linux_backend;
  const OdometryConfig& od = cfg.odometry;
  int key_error = 0;
  std::string key_text, detail;
  if (!od.key_file.empty()) {
#ifdef IRBL_HAVE_ODOMETRY_AUTH
    std::array<std::uint8_t, 32> key{};
    const lx::KeyFileError e = lx::read_key_file(od.key_file, key, &detail);
    key.fill(0);
#else
    const lx::KeyFileError e = lx::KeyFileError::kUnsupported;
#endif
    key_error = static_cast<int>(e);
    key_text = lx::to_string(e);
    if (e == lx::KeyFileError::kOk) detail += ", 32 bytes";
  }
  const NetView net = read_net_view(env);
  return {odometry_auth_row(od.key_file, key_error, key_text, detail), odometry_source_row(od.source_ip, od.source_port),
          exposure_row("odom_bind", "odometry.bind_ip", od.bind_ip, net),
          exposure_row("lidar_bind", "lidar.host_ip", cfg.lidar.host_ip, net)};
}

}  // namespace irbl::app::preflight
