#pragma once
// Link state of a network interface from sysfs (/sys/class/net/IF/{ifindex,type,flags,operstate}),
// under the Environment's sys_root so tests use fake trees.
#include <string>

namespace irbl::app::preflight {

struct LinkState {
  bool exists = false;
  int ifindex = 0;
  int type = 0;           ///< ARPHRD_* (1 Ethernet, 280 CAN, 772 loopback)
  unsigned flags = 0;     ///< IFF_*
  std::string operstate;  ///< "up", "down", "unknown" (virtual links), ...
  [[nodiscard]] bool admin_up() const { return (flags & 0x1u) != 0; }  // IFF_UP
  /// Usable: administratively up and not reported down (virtual links say "unknown").
  [[nodiscard]] bool usable() const { return admin_up() && (operstate == "up" || operstate == "unknown"); }
};

LinkState read_link(const std::string& sys_root, const std::string& ifname);

}  // namespace irbl::app::preflight
