// irbl-odom-send: sends the external odometry UDP message (hal/odometry_udp) for tests and bench
// runs: a hover or circle trajectory at a rate, optionally with one injected fault
// (crc, nan, jump, reorder, stale, truncate, quaternion; with --key also tag, replay) at message K.
// With --key FILE the messages are signed (odometry_auth.hpp); the counter is CLOCK_REALTIME in ns,
// +1 when the clock has not moved, so it keeps rising across restarts of the sender.
//   irbl-odom-send --to 127.0.0.1:5600 --rate 100 --count 500 --pattern circle --fault jump --fault-at 200
//   irbl-odom-send --to 127.0.0.1:5600 --key /etc/irbl/odometry.key --count 500
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>

#include "build_info.hpp"
#include "irbl/hal/linux/key_file.hpp"
#include "irbl/hal/odometry_udp/odometry_auth.hpp"
#include "irbl/hal/odometry_udp/odometry_message.hpp"

namespace odo = irbl::hal::odometry_udp;

int main(int argc, char** argv) {
  CLI::App cli{"irbl-odom-send: send external odometry messages (UDP) to irbl-flight"};
  std::string to = "127.0.0.1:5600", pattern = "hover", fault = "none", key_file, from;
  double rate = 100.0, radius = 2.0;
  int count = 100, fault_at = -1;
  std::uint32_t seq0 = 0;
  bool version = false;
  cli.add_flag("--version", version, "print build identity and capacities, then exit");
  cli.add_option("--to", to, "destination IP:PORT");
  cli.add_option("--rate", rate, "messages per second")->check(CLI::Range(0.1, 10000.0));
  cli.add_option("--count", count, "messages to send")->check(CLI::Range(1, 100000000));
  cli.add_option("--pattern", pattern, "trajectory: hover (1.5 m) or circle")->check(CLI::IsMember({"hover", "circle"}));
  cli.add_option("--radius", radius, "circle radius (m)");
  cli.add_option("--start-seq", seq0, "first sequence number");
  cli.add_option("--fault", fault,
                 "inject at --fault-at: none, crc, nan, jump, reorder, stale, truncate, quaternion; "
                 "signed only: tag (a flipped tag bit), replay (the previous datagram again)")
      ->check(CLI::IsMember({"none", "crc", "nan", "jump", "reorder", "stale", "truncate", "quaternion", "tag", "replay"}));
  cli.add_option("--fault-at", fault_at, "message index of the injected fault");
  cli.add_option("--key", key_file, "sign the messages with this key (32 raw bytes, mode 0600)");
  cli.add_option("--from", from, "send from this local IP[:PORT] (bind before sending)");
  CLI11_PARSE(cli, argc, argv);
  if (version) {
    std::fputs(irbl::app::build_info_text("irbl-odom-send").c_str(), stdout);
    return 0;
  }
  if ((fault == "tag" || fault == "replay") && key_file.empty()) {
    std::fprintf(stderr, "irbl-odom-send: --fault %s needs --key\n", fault.c_str());
    return 2;
  }
#ifdef IRBL_HAVE_ODOMETRY_AUTH
  odo::OdometryKey key;
#endif
  if (!key_file.empty()) {
#ifdef IRBL_HAVE_ODOMETRY_AUTH
    std::string detail;
    const auto e = irbl::hal::linux_backend::read_key_file(key_file, key.bytes, &detail);
    if (e != irbl::hal::linux_backend::KeyFileError::kOk) {
      std::fprintf(stderr, "irbl-odom-send: --key %s: %s (%s)\n", key_file.c_str(), irbl::hal::linux_backend::to_string(e),
                   detail.c_str());
      return 2;
    }
    if (!odo::auth_init()) {
      std::fprintf(stderr, "irbl-odom-send: libsodium failed to initialise\n");
      return 1;
    }
#else
    std::fprintf(stderr, "irbl-odom-send: --key: this build has no message authentication (libsodium)\n");
    return 2;
#endif
  }
  const auto colon = to.rfind(':');
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  if (colon == std::string::npos || inet_pton(AF_INET, to.substr(0, colon).c_str(), &dst.sin_addr) != 1) {
    std::fprintf(stderr, "irbl-odom-send: --to must be IP:PORT (got %s)\n", to.c_str());
    return 2;
  }
  dst.sin_port = htons(static_cast<std::uint16_t>(std::stoi(to.substr(colon + 1))));
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) {
    std::perror("irbl-odom-send: socket");
    return 1;
  }
  if (!from.empty()) {
    const auto c = from.rfind(':');
    sockaddr_in src{};
    src.sin_family = AF_INET;
    const std::string ip = c == std::string::npos ? from : from.substr(0, c);
    if (c != std::string::npos) src.sin_port = htons(static_cast<std::uint16_t>(std::stoi(from.substr(c + 1))));
    if (inet_pton(AF_INET, ip.c_str(), &src.sin_addr) != 1 ||
        bind(fd, reinterpret_cast<const sockaddr*>(&src), sizeof src) != 0) {
      std::fprintf(stderr, "irbl-odom-send: --from %s: cannot bind\n", from.c_str());
      close(fd);
      return 2;
    }
  }
  const auto period = std::chrono::duration<double>(1.0 / rate);
  const auto t0 = std::chrono::steady_clock::now();
  const bool sign = !key_file.empty();
  std::array<std::uint8_t, odo::kSignedMessageSize> buf{}, prev{};
  std::size_t prev_len = 0;
  std::uint64_t counter = 0;
  std::uint32_t seq = seq0;
  for (int i = 0; i < count; ++i) {
    std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * i));
    const auto now = std::chrono::steady_clock::now();  // CLOCK_MONOTONIC on Linux: the flight's clock
    const double t = std::chrono::duration<double>(now - t0).count();
    odo::OdometryMessage m;
    m.sequence = seq++;
    m.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
    const double w = pattern == "circle" ? 0.5 : 0.0;  // rad/s
    const double yaw = w * t + M_PI / 2;
    m.position = {radius * std::cos(w * t) * (w != 0), radius * std::sin(w * t) * (w != 0), 1.5};
    m.velocity = {static_cast<float>(-radius * w * std::sin(w * t)), static_cast<float>(radius * w * std::cos(w * t)), 0.0f};
    m.attitude = {static_cast<float>(std::cos(yaw / 2)), 0.0f, 0.0f, static_cast<float>(std::sin(yaw / 2))};
    m.angular_rate = {0.0f, 0.0f, static_cast<float>(w)};
    m.covariance_valid = true;
    for (std::size_t k : {0u, 6u, 11u}) m.covariance[k] = 0.0004f;  // 2 cm sigma
    for (std::size_t k : {15u, 18u, 20u}) m.covariance[k] = 0.0001f;
    const bool inject = i == fault_at;
    if (inject && fault == "nan") m.velocity[1] = std::numeric_limits<float>::quiet_NaN();
    if (inject && fault == "jump") m.position[0] += 5.0;
    if (inject && fault == "stale") m.stamp_ns -= 1'000'000'000;
    if (inject && fault == "reorder") m.sequence -= 2;
    if (inject && fault == "quaternion") m.attitude = {0.5f, 0.0f, 0.0f, 0.0f};
    std::size_t len = sign ? odo::kSignedMessageSize : odo::kMessageSize;
    if (sign) {
      const auto wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch()).count();
      counter = std::max(counter + 1, static_cast<std::uint64_t>(wall));
#ifdef IRBL_HAVE_ODOMETRY_AUTH
      odo::encode_signed(m, counter, key, buf);
#endif
    } else {
      odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(buf.data(), odo::kMessageSize));
    }
    if (inject && fault == "crc") buf[30] ^= 0x01;  // signed: the tag no longer matches either
    if (inject && fault == "tag") buf[odo::kTagOffset] ^= 0x01;
    if (inject && fault == "truncate") len = 100;
    const bool replay = inject && fault == "replay" && prev_len > 0;
    const std::uint8_t* out = replay ? prev.data() : buf.data();
    if (replay) len = prev_len;
    if (sendto(fd, out, len, 0, reinterpret_cast<const sockaddr*>(&dst), sizeof dst) < 0) {
      std::perror("irbl-odom-send: sendto");
      close(fd);
      return 1;
    }
    if (!replay) {
      prev = buf;
      prev_len = len;
    }
  }
  close(fd);
  std::fprintf(stderr, "irbl-odom-send: %d %smessages to %s\n", count, sign ? "signed " : "", to.c_str());
  return 0;
}
