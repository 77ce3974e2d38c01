#include "sd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace irbl::app {

SdNotifier::SdNotifier(std::int64_t landing_ns) : landing_ns_(landing_ns) {
  const char* sock = std::getenv("NOTIFY_SOCKET");
  if (!sock || (sock[0] != '/' && sock[0] != '@') || std::strlen(sock) >= sizeof(sockaddr_un::sun_path)) return;
  addr_ = sock;
  fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (const char* w = std::getenv("WATCHDOG_USEC")) {
    const char* pid = std::getenv("WATCHDOG_PID");
    const bool for_us = !pid || std::strtol(pid, nullptr, 10) == static_cast<long>(getpid());
    const long long us = std::strtoll(w, nullptr, 10);
    if (for_us && us > 0) watchdog_ns_ = us * 1000;
  }
}

SdNotifier::~SdNotifier() {
  if (fd_ >= 0) close(fd_);
}

bool SdNotifier::send(const std::string& msg) {
  if (fd_ < 0) return false;
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path, addr_.data(), addr_.size());
  if (addr_[0] == '@') a.sun_path[0] = '\0';  // abstract namespace
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + addr_.size());
  return sendto(fd_, msg.data(), msg.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&a), len) ==
         static_cast<ssize_t>(msg.size());
}

void SdNotifier::tick(std::int64_t now_ns, bool nominal, std::uint64_t heartbeat) {
  if (fd_ < 0 || watchdog_ns_ <= 0) return;
  const bool advanced = !have_heartbeat_ || heartbeat != last_heartbeat_;
  last_heartbeat_ = heartbeat;
  have_heartbeat_ = true;
  if (!nominal) {
    if (!extended_) {
      // Give the failsafe its landing time (+1 s), then let the watchdog expire.
      const std::int64_t us = (landing_ns_ + 1'000'000'000) / 1000;
      send(std::string("WATCHDOG_USEC=") + std::to_string(us) + "\nSTATUS=failsafe: landing, watchdog no longer fed");
      extended_ = true;
    }
    return;
  }
  if (!advanced) return;  // the attitude group did not run since the last tick: do not feed
  if (feeds_ == 0 || now_ns - last_feed_ns_ >= watchdog_ns_ / 2) {
    if (send("WATCHDOG=1")) {
      ++feeds_;
      last_feed_ns_ = now_ns;
    }
  }
}

}  // namespace irbl::app
