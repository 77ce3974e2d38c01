// Preflight rows for the ESC bus: the CAN interface is up (sysfs), runs the configured bitrate
// (rtnetlink IFLA_CAN_BITTIMING, linux/can/netlink.h), and every ESC node announces itself with
// uavcan.protocol.NodeStatus within deploy.can_listen_s.
// NodeStatus is data type ID 341 (dronecan/DSDL uavcan/protocol/341.NodeStatus.uavcan: the file
// name's number is the ID), broadcast at least once per second by every node; a message frame's
// 29-bit ID holds priority (28-24), type ID (23-8), service flag 0 (7), source node (6-0)
// (shared/specs/lidar-and-can-protocols.md B3).
#include <linux/can.h>
#include <linux/can/raw.h>
#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "net_link.hpp"
#include "preflight.hpp"

namespace irbl::app::preflight {
namespace {

constexpr int kArphrdCan = 280;  // linux/if_arp.h ARPHRD_CAN
constexpr std::uint32_t kNodeStatusId = 341;

struct LinkInfo {
  std::string error;    ///< non-empty when the query failed
  std::string kind;     ///< IFLA_INFO_KIND: "can", "vcan", ...
  std::uint32_t bitrate = 0;  ///< 0 when the link has no bit timing
};

// Walks rtattrs in [p, p + len).
template <class F>
void for_attrs(const unsigned char* p, std::size_t len, F&& f) {
  while (len >= sizeof(rtattr)) {
    rtattr a;
    std::memcpy(&a, p, sizeof a);
    if (a.rta_len < sizeof(rtattr) || a.rta_len > len) return;
    f(a.rta_type & NLA_TYPE_MASK, p + RTA_LENGTH(0), a.rta_len - RTA_LENGTH(0));
    const std::size_t step = RTA_ALIGN(a.rta_len);
    if (step >= len) return;
    p += step;
    len -= step;
  }
}

LinkInfo query_link(int ifindex) {
  LinkInfo li;
  const int fd = socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (fd < 0) return {std::string("netlink: ") + std::strerror(errno), "", 0};
  struct {
    nlmsghdr h;
    ifinfomsg i;
  } req{};
  req.h.nlmsg_len = sizeof req;
  req.h.nlmsg_type = RTM_GETLINK;
  req.h.nlmsg_flags = NLM_F_REQUEST;
  req.h.nlmsg_seq = 1;
  req.i.ifi_family = AF_UNSPEC;
  req.i.ifi_index = ifindex;
  std::vector<unsigned char> buf(16384);
  ssize_t n = -1;
  if (send(fd, &req, sizeof req, 0) == static_cast<ssize_t>(sizeof req)) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 1000) > 0) n = recv(fd, buf.data(), buf.size(), 0);
  }
  close(fd);
  if (n < static_cast<ssize_t>(sizeof(nlmsghdr))) return {"netlink: no answer", "", 0};
  nlmsghdr h;
  std::memcpy(&h, buf.data(), sizeof h);
  if (h.nlmsg_type == NLMSG_ERROR) {
    nlmsgerr e;
    std::memcpy(&e, buf.data() + NLMSG_HDRLEN, sizeof e);
    return {std::string("netlink: ") + std::strerror(-e.error), "", 0};
  }
  if (h.nlmsg_type != RTM_NEWLINK || h.nlmsg_len > static_cast<std::uint32_t>(n)) return {"netlink: unexpected answer", "", 0};
  const std::size_t off = NLMSG_HDRLEN + NLMSG_ALIGN(sizeof(ifinfomsg));
  if (h.nlmsg_len < off) return {"netlink: short answer", "", 0};
  for_attrs(buf.data() + off, h.nlmsg_len - off, [&](unsigned type, const unsigned char* p, std::size_t len) {
    if (type != IFLA_LINKINFO) return;
    for_attrs(p, len, [&](unsigned t2, const unsigned char* p2, std::size_t l2) {
      if (t2 == IFLA_INFO_KIND) li.kind.assign(reinterpret_cast<const char*>(p2), strnlen(reinterpret_cast<const char*>(p2), l2));
      if (t2 == IFLA_INFO_DATA) {
        for_attrs(p2, l2, [&](unsigned t3, const unsigned char* p3, std::size_t l3) {
          if (t3 == IFLA_CAN_BITTIMING && l3 >= sizeof(can_bittiming)) {
            can_bittiming bt;
            std::memcpy(&bt, p3, sizeof bt);
            li.bitrate = bt.bitrate;
          }
        });
      }
    });
  });
  return li;
}

CheckResult listen_nodestatus(const FlightConfig& cfg, int ifindex) {
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return {"esc_nodestatus", Status::kFail, std::string("CAN_RAW socket: ") + std::strerror(errno)};
  // Only message frames of type 341 (any priority, any source): ID bits 23-8 = 341, bit 7 = 0.
  can_filter f{};
  f.can_id = CAN_EFF_FLAG | (kNodeStatusId << 8);
  f.can_mask = CAN_EFF_FLAG | CAN_RTR_FLAG | (0xFFFFu << 8) | 0x80u;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &f, sizeof f);
  sockaddr_can a{};
  a.can_family = AF_CAN;
  a.can_ifindex = ifindex;
  if (bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    close(fd);
    return {"esc_nodestatus", Status::kFail, std::string("bind CAN_RAW: ") + std::strerror(e)};
  }
  std::array<bool, 128> seen{};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(cfg.deploy.can_listen_s);
  int nodes = 0;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || nodes >= cfg.esc.motor_count) break;
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    can_frame fr{};
    if (read(fd, &fr, sizeof fr) != static_cast<ssize_t>(sizeof fr)) continue;
    const std::uint32_t src = fr.can_id & 0x7Fu;
    if (src == 0 || seen[src]) continue;  // anonymous frames have source 0
    seen[src] = true;
    ++nodes;
  }
  close(fd);
  std::string ids;
  for (std::size_t i = 1; i < seen.size(); ++i) {
    if (seen[i]) append_item(ids, std::to_string(i));
  }
  const std::string text = std::to_string(nodes) + " of " + std::to_string(cfg.esc.motor_count) +
                           " ESC nodes sent NodeStatus" + (ids.empty() ? "" : std::string(" (node ") + ids + ")");
  if (nodes < cfg.esc.motor_count) return {"esc_nodestatus", Status::kFail, text};
  return {"esc_nodestatus", Status::kPass, text};
}

}  // namespace

std::vector<CheckResult> check_can(const FlightConfig& cfg, const Environment& env) {
  const std::string& ifname = cfg.esc.interface;
  const LinkState l = read_link(env.sys_root, ifname);
  CheckResult link{"can_link", Status::kFail, ""};
  if (!l.exists) {
    const int probe = socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    const std::string why = probe < 0 && errno == EAFNOSUPPORT ? " (this kernel has no CAN support)" : "";
    if (probe >= 0) close(probe);
    link.detail = ifname + ": no such interface" + why;
  } else if (l.type != kArphrdCan) {
    link.detail = ifname + " is not a CAN interface (type " + std::to_string(l.type) + ")";
  } else if (!l.usable()) {
    link.detail = ifname + " is " + (l.admin_up() ? l.operstate : std::string("down"));
  } else {
    link = {"can_link", Status::kPass, ifname + " up (" + l.operstate + ")"};
  }
  if (link.status == Status::kFail) {
    return {link, {"can_bitrate", Status::kFail, "not checked: CAN link not ready"},
            {"esc_nodestatus", Status::kFail, "not checked: CAN link not ready"}};
  }
  CheckResult rate{"can_bitrate", Status::kFail, ""};
  if (!env.sys_root.empty()) {
    rate = {"can_bitrate", Status::kWarn, "not checked: fake sysfs root (bit timing comes from rtnetlink)"};
  } else {
    const LinkInfo li = query_link(l.ifindex);
    const std::string want = std::to_string(cfg.deploy.can_bitrate);
    if (!li.error.empty()) {
      rate.detail = li.error;
    } else if (li.kind == "vcan") {
      rate = {"can_bitrate", Status::kWarn, ifname + " is a virtual CAN (no bit timing; want " + want + ")"};
    } else if (li.bitrate == 0) {
      rate.detail = ifname + " (" + li.kind + ") has no bit timing set (ip link set " + ifname + " type can bitrate " + want + ")";
    } else if (li.bitrate != static_cast<std::uint32_t>(cfg.deploy.can_bitrate)) {
      rate.detail = ifname + " runs " + std::to_string(li.bitrate) + " bit/s, config wants " + want;
    } else {
      rate = {"can_bitrate", Status::kPass, ifname + " " + want + " bit/s"};
    }
  }
  return {link, rate, listen_nodestatus(cfg, l.ifindex)};
}

}  // namespace irbl::app::preflight
