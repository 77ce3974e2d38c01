#pragma once
// hal::OdometrySource fed by the external odometry UDP message (hal/odometry_udp): binds a UDP
// port, drains every pending datagram on poll() (non-blocking, no allocation), runs each through
// OdometryStreamCheck and hands out the newest accepted estimate. Rejected datagrams are counted
// per typed fault; fault() is what the failsafe watches (a jump or NaN means the estimator can no
// longer be trusted, silence for timeout_ns means it is gone).
#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "irbl/hal/clock.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/hal/odometry_udp/odometry_stream_check.hpp"

namespace irbl::hal::linux_backend {

struct UdpOdometryConfig {
  std::string bind_ip = "127.0.0.1";  ///< the odometry process runs on the flight computer
  int port = 5600;
  odometry_udp::StreamLimits limits;
};

class UdpOdometrySource final : public OdometrySource {
 public:
  UdpOdometrySource(const UdpOdometryConfig& cfg, const Clock& clock);
  ~UdpOdometrySource() override;
  UdpOdometrySource(const UdpOdometrySource&) = delete;
  UdpOdometrySource& operator=(const UdpOdometrySource&) = delete;

  /// Empty when the socket is bound, else why not (init time only).
  [[nodiscard]] const std::string& open_error() const { return error_; }
  [[nodiscard]] int bound_port() const { return bound_port_; }

  /// Drains the socket; true (and `out` filled) when a new accepted estimate arrived.
  bool poll(OdometrySample& out) override;
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_sample_ns_; }

  /// Latest fault seen by poll() (kNone while healthy; kTimeout after silence).
  [[nodiscard]] odometry_udp::OdometryFault fault() const { return check_.last_fault(); }
  [[nodiscard]] const odometry_udp::OdometryStreamCheck& stream() const { return check_; }
  [[nodiscard]] const odometry_udp::OdometryMessage& last_message() const { return check_.last(); }

 private:
  const Clock& clock_;
  int fd_ = -1;
  int bound_port_ = 0;
  std::string error_;
  odometry_udp::OdometryStreamCheck check_;
  std::int64_t last_sample_ns_ = 0;
  std::array<std::uint8_t, 2048> buf_{};
};

/// Conversion to the HAL sample (position, attitude body to world, velocity).
OdometrySample to_sample(const odometry_udp::OdometryMessage& m);

}  // namespace irbl::hal::linux_backend
