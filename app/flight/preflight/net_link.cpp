#include "net_link.hpp"

#include <cstdlib>

#include "preflight.hpp"

namespace irbl::app::preflight {

LinkState read_link(const std::string& sys_root, const std::string& ifname) {
  LinkState s;
  const std::string base = sys_root + "/sys/class/net/" + ifname + "/";
  std::string t;
  if (ifname.empty() || ifname.find('/') != std::string::npos || !read_text(base + "type", t)) return s;
  s.exists = true;
  s.type = std::atoi(t.c_str());
  if (read_text(base + "ifindex", t)) s.ifindex = std::atoi(t.c_str());
  if (read_text(base + "flags", t)) s.flags = static_cast<unsigned>(std::strtoul(t.c_str(), nullptr, 16));
  read_text(base + "operstate", s.operstate);
  return s;
}

}  // namespace irbl::app::preflight
