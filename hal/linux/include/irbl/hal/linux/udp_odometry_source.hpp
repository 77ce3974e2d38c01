#pragma once
// hal::OdometrySource fed by the external odometry UDP message (hal/odometry_udp): binds a UDP
// port, drains every pending datagram on poll() (non-blocking, no allocation), runs each through
// OdometryStreamCheck and hands out the newest accepted estimate. Rejected datagrams are counted
// per typed fault; fault() is what the failsafe watches (a jump or NaN means the estimator can no
// longer be trusted, silence for timeout_ns means it is gone).
//
// Before the stream checks, each datagram must come from the configured source address (and
// port, when set), and, with a key file, carry a valid tag and a rising counter
// (odometry_auth.hpp). What fails there is dropped and counted by reason; it never reaches the
// stream checks, so it can neither feed the flight nor trip its failsafe.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "irbl/hal/clock.hpp"
#include "irbl/hal/linux/key_file.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/hal/odometry_udp/odometry_auth.hpp"
#include "irbl/hal/odometry_udp/odometry_stream_check.hpp"

namespace irbl::hal::linux_backend {

struct UdpOdometryConfig {
  std::string bind_ip = "127.0.0.1";  ///< the odometry process runs on the flight computer
  int port = 5600;
  /// Only datagrams from this address are taken ("0.0.0.0" or "": any, which preflight warns of).
  std::string source_ip = "127.0.0.1";
  int source_port = 0;                ///< and from this port (0: any)
  /// Shared HMAC key (32 raw bytes, mode 0600): when set, only signed messages are taken.
  std::string key_file;
  odometry_udp::StreamLimits limits;
};

/// Datagrams dropped before the stream checks, and the authentication verdicts.
struct UdpOdometryCounters {
  std::uint64_t datagrams = 0;        ///< every datagram read
  std::uint64_t foreign_source = 0;   ///< from another address than source_ip
  std::uint64_t wrong_port = 0;       ///< from source_ip, not from source_port
  std::uint64_t signed_unchecked = 0; ///< signed messages taken without a key (tag not checked)
  std::array<std::uint64_t, static_cast<std::size_t>(odometry_udp::AuthVerdict::kCount)> auth{};
  [[nodiscard]] std::uint64_t auth_count(odometry_udp::AuthVerdict v) const { return auth[static_cast<std::size_t>(v)]; }
};

class UdpOdometrySource final : public OdometrySource {
 public:
  UdpOdometrySource(const UdpOdometryConfig& cfg, const Clock& clock);
  ~UdpOdometrySource() override;
  UdpOdometrySource(const UdpOdometrySource&) = delete;
  UdpOdometrySource& operator=(const UdpOdometrySource&) = delete;

  /// Empty when the socket is bound (and the key read), else why not (init time only).
  [[nodiscard]] const std::string& open_error() const { return error_; }
  /// kOk without a key file or with a good one; else why the key was refused (open_error() says more).
  [[nodiscard]] KeyFileError key_error() const { return key_error_; }
  [[nodiscard]] bool authenticated() const { return auth_ != nullptr; }
  [[nodiscard]] int bound_port() const { return bound_port_; }

  /// Drains the socket; true (and `out` filled) when a new accepted estimate arrived.
  bool poll(OdometrySample& out) override;
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_sample_ns_; }

  /// Latest fault seen by poll() (kNone while healthy; kTimeout after silence).
  [[nodiscard]] odometry_udp::OdometryFault fault() const { return check_.last_fault(); }
  [[nodiscard]] const odometry_udp::OdometryStreamCheck& stream() const { return check_; }
  [[nodiscard]] const odometry_udp::OdometryMessage& last_message() const { return check_.last(); }
  [[nodiscard]] const UdpOdometryCounters& counters() const { return counters_; }

 private:
  struct Auth;  // the authenticator where this build has libsodium
  const Clock& clock_;
  int fd_ = -1;
  int bound_port_ = 0;
  std::uint32_t source_ip_ = 0;    ///< network order; 0 = any
  std::uint16_t source_port_ = 0;  ///< network order; 0 = any
  std::string error_;
  KeyFileError key_error_ = KeyFileError::kOk;
  std::unique_ptr<Auth> auth_;
  odometry_udp::OdometryStreamCheck check_;
  UdpOdometryCounters counters_;
  std::int64_t last_sample_ns_ = 0;
  std::array<std::uint8_t, 2048> buf_{};
};

/// Conversion to the HAL sample (position, attitude body to world, velocity).
OdometrySample to_sample(const odometry_udp::OdometryMessage& m);

}  // namespace irbl::hal::linux_backend
