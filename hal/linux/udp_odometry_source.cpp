#include "irbl/hal/linux/udp_odometry_source.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace irbl::hal::linux_backend {

namespace odo = odometry_udp;

#ifdef IRBL_HAVE_ODOMETRY_AUTH
struct UdpOdometrySource::Auth {
  explicit Auth(const odo::OdometryKey& k) : check(k) {}
  odo::OdometryAuthenticator check;
};
#else
struct UdpOdometrySource::Auth {};
#endif

OdometrySample to_sample(const odometry_udp::OdometryMessage& m) {
  OdometrySample s;
  s.stamp_ns = m.stamp_ns;
  s.position = Vec3(m.position[0], m.position[1], m.position[2]);
  s.velocity = Vec3(m.velocity[0], m.velocity[1], m.velocity[2]);
  s.attitude = Eigen::Quaterniond(m.attitude[0], m.attitude[1], m.attitude[2], m.attitude[3]).normalized();
  return s;
}

UdpOdometrySource::UdpOdometrySource(const UdpOdometryConfig& cfg, const Clock& clock)
    : clock_(clock), check_(cfg.limits) {
  if (!cfg.source_ip.empty()) {
    in_addr src{};
    if (inet_pton(AF_INET, cfg.source_ip.c_str(), &src) != 1) {
      error_ = "bad source address " + cfg.source_ip;
      return;
    }
    source_ip_ = src.s_addr;
  }
  if (cfg.source_port < 0 || cfg.source_port > 65535) {
    error_ = "bad source port " + std::to_string(cfg.source_port);
    return;
  }
  source_port_ = htons(static_cast<std::uint16_t>(cfg.source_port));
  if (!cfg.key_file.empty()) {
#ifdef IRBL_HAVE_ODOMETRY_AUTH
    odo::OdometryKey key;
    std::string detail;
    key_error_ = read_key_file(cfg.key_file, key.bytes, &detail);
    if (key_error_ == KeyFileError::kOk && !odo::auth_init()) {
      key_error_ = KeyFileError::kUnsupported;
      detail = "libsodium failed to initialise";
    }
    if (key_error_ != KeyFileError::kOk) {
      error_ = "key file " + cfg.key_file + ": " + to_string(key_error_) + " (" + detail + ")";
      return;
    }
    auth_ = std::make_unique<Auth>(key);
#else
    key_error_ = KeyFileError::kUnsupported;
    error_ = "key file " + cfg.key_file + ": " + to_string(key_error_);
    return;
#endif
  }
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error_ = std::string("socket: ") + std::strerror(errno);
    return;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(cfg.port));
  if (inet_pton(AF_INET, cfg.bind_ip.c_str(), &a.sin_addr) != 1) {
    error_ = "bad bind address " + cfg.bind_ip;
  } else if (bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    error_ = "bind " + cfg.bind_ip + ":" + std::to_string(cfg.port) + ": " + std::strerror(errno);
  } else {
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    bound_port_ = ntohs(a.sin_port);
    return;
  }
  close(fd_);
  fd_ = -1;
}

UdpOdometrySource::~UdpOdometrySource() {
  if (fd_ >= 0) close(fd_);
}

bool UdpOdometrySource::poll(OdometrySample& out) {
  if (fd_ < 0) return false;
  bool fresh = false;
  odometry_udp::OdometryMessage m;
  for (;;) {
    sockaddr_in from{};
    socklen_t fl = sizeof from;
    const ssize_t n = recvfrom(fd_, buf_.data(), buf_.size(), MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &fl);
    if (n < 0) break;  // EAGAIN: drained (other errors: nothing to read either)
    ++counters_.datagrams;
    if (source_ip_ != 0 && from.sin_addr.s_addr != source_ip_) {
      ++counters_.foreign_source;
      continue;
    }
    if (source_port_ != 0 && from.sin_port != source_port_) {
      ++counters_.wrong_port;
      continue;
    }
    // MSG_TRUNC returns the real length; a datagram longer than the buffer is longer than a
    // message, so its clamped copy still decodes as malformed (bad length), never as a message.
    const std::size_t len = static_cast<std::size_t>(n) > buf_.size() ? buf_.size() : static_cast<std::size_t>(n);
    const std::span<const std::uint8_t> d(buf_.data(), len);
#ifdef IRBL_HAVE_ODOMETRY_AUTH
    if (auth_) {
      const odo::AuthVerdict v = auth_->check.verify(d);
      ++counters_.auth[static_cast<std::size_t>(v)];
      if (v != odo::AuthVerdict::kOk) continue;
    }
#endif
    if (!auth_ && len >= odo::kHeaderSize && (d[5] & odo::kFlagSigned) != 0) ++counters_.signed_unchecked;
    const std::int64_t now = clock_.now_ns();
    if (check_.on_datagram(d, now, m) == odometry_udp::OdometryFault::kNone) {
      out = to_sample(m);
      last_sample_ns_ = m.stamp_ns;
      fresh = true;
    }
  }
  if (!fresh) (void)check_.check_timeout(clock_.now_ns());
  return fresh;
}

}  // namespace irbl::hal::linux_backend
