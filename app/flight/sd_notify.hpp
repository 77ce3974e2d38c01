#pragma once
// systemd readiness and watchdog notifications (Type=notify, WatchdogSec=) without libsystemd:
// the sd_notify protocol is one datagram of "KEY=VALUE\n" lines sent to the AF_UNIX socket named
// by $NOTIFY_SOCKET (a path, or '@' for the abstract namespace); $WATCHDOG_USEC gives the watchdog
// period and $WATCHDOG_PID the process it is meant for (man sd_notify(3), sd_watchdog_enabled(3)).
// Writing it here keeps the cross builds free of the target's libsystemd and works the same on
// every architecture. Without $NOTIFY_SOCKET every call is a no-op.
//
// Watchdog policy: WATCHDOG=1 is sent at half the period, and only while the executive is
// healthy: the attitude group's heartbeat advanced since the last tick and the vehicle mode is
// nominal (no failsafe). On entering a failsafe the notifier sends once WATCHDOG_USEC= the time
// the failsafe needs to land (hover + land + margin) and then stops feeding, so systemd acts only
// after the vehicle is down. A stalled executive stops the feeding at once.
#include <cstdint>
#include <string>

namespace irbl::app {

class SdNotifier {
 public:
  /// Reads $NOTIFY_SOCKET, $WATCHDOG_USEC, $WATCHDOG_PID. `landing_ns`: failsafe hover + land time.
  explicit SdNotifier(std::int64_t landing_ns);
  SdNotifier(const SdNotifier&) = delete;
  SdNotifier& operator=(const SdNotifier&) = delete;
  ~SdNotifier();

  [[nodiscard]] bool enabled() const { return fd_ >= 0; }
  [[nodiscard]] std::int64_t watchdog_ns() const { return watchdog_ns_; }
  /// Sends one raw message ("READY=1\nSTATUS=..."); false when disabled or the send failed.
  bool send(const std::string& msg);
  bool ready(const std::string& status) { return send("READY=1\nSTATUS=" + status); }
  bool stopping() { return send("STOPPING=1"); }
  /// Called periodically from the non-RT main loop. `nominal`: no failsafe; `heartbeat`: the
  /// attitude group's cycle count.
  void tick(std::int64_t now_ns, bool nominal, std::uint64_t heartbeat);

  [[nodiscard]] std::uint64_t feeds() const { return feeds_; }
  [[nodiscard]] bool extended() const { return extended_; }

 private:
  int fd_ = -1;
  std::string addr_;
  std::int64_t watchdog_ns_ = 0;
  std::int64_t landing_ns_;
  std::int64_t last_feed_ns_ = 0;
  std::uint64_t last_heartbeat_ = 0;
  bool have_heartbeat_ = false;
  bool extended_ = false;
  std::uint64_t feeds_ = 0;
};

}  // namespace irbl::app
