#pragma once
// A private network namespace for the calling thread, for tests that send from another source
// address: unshare(CLONE_NEWNET) (root or CAP_SYS_ADMIN), then loopback up, which holds all of
// 127.0.0.0/8, so 127.0.0.1 and 127.0.0.2 are two local addresses, and no port is shared with
// anything else on the machine. The destructor returns the thread to its namespace. Sockets made
// inside must be closed before that.
//
//   irbl::test::PrivateNetns ns;
//   IRBL_SKIP_WITHOUT_NETNS(ns);
#include <fcntl.h>
#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

namespace irbl::test {

class PrivateNetns {
 public:
  PrivateNetns() {
    home_ = ::open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
    if (home_ < 0) {
      why_ = std::string("open /proc/thread-self/ns/net: ") + std::strerror(errno);
      return;
    }
    if (::unshare(CLONE_NEWNET) != 0) {
      why_ = std::string("unshare(CLONE_NEWNET): ") + std::strerror(errno) + " (needs root or CAP_SYS_ADMIN)";
      return;
    }
    entered_ = true;
    const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
    if (s < 0 || ::ioctl(s, SIOCGIFFLAGS, &ifr) != 0 || (ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP),
                                                          ::ioctl(s, SIOCSIFFLAGS, &ifr) != 0)) {
      why_ = std::string("bringing lo up: ") + std::strerror(errno);
    } else {
      up_ = true;
    }
    if (s >= 0) ::close(s);
  }
  ~PrivateNetns() {
    if (entered_) (void)::setns(home_, CLONE_NEWNET);
    if (home_ >= 0) ::close(home_);
  }
  PrivateNetns(const PrivateNetns&) = delete;
  PrivateNetns& operator=(const PrivateNetns&) = delete;

  /// Multicast on lo (off by default): group datagrams sent through lo loop back to local members.
  bool enable_multicast() {
    const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
    bool ok = up_ && s >= 0 && ::ioctl(s, SIOCGIFFLAGS, &ifr) == 0;
    if (ok) {
      ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_MULTICAST);
      ok = ::ioctl(s, SIOCSIFFLAGS, &ifr) == 0;
    }
    if (s >= 0) ::close(s);
    return ok;
  }

  [[nodiscard]] bool ready() const { return up_; }
  [[nodiscard]] const std::string& why() const { return why_; }

 private:
  int home_ = -1;
  bool entered_ = false, up_ = false;
  std::string why_;
};

}  // namespace irbl::test

#define IRBL_SKIP_WITHOUT_NETNS(ns)                                                                   \
  do {                                                                                                \
    if (!(ns).ready()) GTEST_SKIP() << "needs a private network namespace to send from a second "     \
                                       "address: " << (ns).why();                                     \
  } while (0)
