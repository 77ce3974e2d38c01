// SdNotifier against a fake $NOTIFY_SOCKET: the datagrams systemd would receive (man sd_notify:
// READY=1, WATCHDOG=1, WATCHDOG_USEC=, STOPPING=1), and the watchdog policy (fed only while the
// heartbeat advances and the mode is nominal).
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "sd_notify.hpp"

namespace {

class FakeSystemd {
 public:
  explicit FakeSystemd(bool abstract) {
    fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    // Appended piecewise: GCC 12 at -O3 reports a false -Wrestrict for "literal" + std::string&&.
    name_.assign(abstract ? "@" : "/tmp/");
    name_.append("irbl-notify-");
    name_.append(std::to_string(getpid()));
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::memcpy(a.sun_path, name_.data(), name_.size());
    if (abstract) a.sun_path[0] = '\0';
    if (!abstract) unlink(name_.c_str());
    const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size());
    EXPECT_EQ(bind(fd_, reinterpret_cast<sockaddr*>(&a), len), 0) << std::strerror(errno);
    setenv("NOTIFY_SOCKET", name_.c_str(), 1);
  }
  ~FakeSystemd() {
    close(fd_);
    if (name_[0] == '/') unlink(name_.c_str());
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    unsetenv("WATCHDOG_PID");
  }
  std::vector<std::string> drain() {
    std::vector<std::string> out;
    char buf[512];
    pollfd p{fd_, POLLIN, 0};
    while (poll(&p, 1, 0) > 0) {
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.emplace_back(buf, static_cast<std::size_t>(n));
    }
    return out;
  }

 private:
  int fd_ = -1;
  std::string name_;
};

TEST(SdNotify, DisabledWithoutSocket) {
  unsetenv("NOTIFY_SOCKET");
  irbl::app::SdNotifier n(1'000'000'000);
  EXPECT_FALSE(n.enabled());
  EXPECT_FALSE(n.ready("x"));
  n.tick(0, true, 1);
  EXPECT_EQ(n.feeds(), 0u);
}

TEST(SdNotify, ReadyStatusStoppingOnPathSocket) {
  FakeSystemd sd(false);
  irbl::app::SdNotifier n(1'000'000'000);
  ASSERT_TRUE(n.enabled());
  EXPECT_TRUE(n.ready("flying"));
  EXPECT_TRUE(n.stopping());
  EXPECT_EQ(sd.drain(), (std::vector<std::string>{"READY=1\nSTATUS=flying", "STOPPING=1"}));
}

TEST(SdNotify, WatchdogFedOnlyWhileHealthy) {
  FakeSystemd sd(true);  // abstract namespace, as systemd uses
  setenv("WATCHDOG_USEC", "200000", 1);  // 200 ms: feed every 100 ms
  setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
  irbl::app::SdNotifier n(13'000'000'000);
  ASSERT_EQ(n.watchdog_ns(), 200'000'000);
  const std::int64_t ms = 1'000'000;
  std::uint64_t hb = 0;
  for (std::int64_t t = 0; t <= 1000 * ms; t += 20 * ms) n.tick(t, true, ++hb);  // 1 s healthy
  auto got = sd.drain();
  ASSERT_EQ(got.size(), 11u);  // t = 0, 100, ..., 1000 ms
  for (const auto& m : got) EXPECT_EQ(m, "WATCHDOG=1");
  // The attitude group stalls: the heartbeat stops, no more feeding.
  for (std::int64_t t = 1020 * ms; t <= 2000 * ms; t += 20 * ms) n.tick(t, true, hb);
  EXPECT_TRUE(sd.drain().empty());
  // It runs again: feeding resumes.
  n.tick(2020 * ms, true, ++hb);
  EXPECT_EQ(sd.drain(), (std::vector<std::string>{"WATCHDOG=1"}));
  // Failsafe: one timeout extension (13 s landing + 1 s), then silence even with a heartbeat.
  for (std::int64_t t = 2040 * ms; t <= 4000 * ms; t += 20 * ms) n.tick(t, false, ++hb);
  got = sd.drain();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], "WATCHDOG_USEC=14000000\nSTATUS=failsafe: landing, watchdog no longer fed");
  EXPECT_TRUE(n.extended());
}

TEST(SdNotify, WatchdogForAnotherPidIgnored) {
  FakeSystemd sd(true);
  setenv("WATCHDOG_USEC", "200000", 1);
  setenv("WATCHDOG_PID", "1", 1);
  irbl::app::SdNotifier n(0);
  EXPECT_EQ(n.watchdog_ns(), 0);
  n.tick(0, true, 1);
  EXPECT_TRUE(sd.drain().empty());
}

}  // namespace
