#pragma once
// Checks a stream of decoded odometry messages before the flight uses them: order, age, jumps,
// steps of the sender's clock. Pure and deterministic (time comes in as an argument); the UDP
// backend runs it on every datagram. Each rejected message is a typed fault, counted per kind; the
// latest fault is what the failsafe sees (OdometryFault::kNone while the stream is healthy).
//
// Stamps are on the flight computer's clock by contract (odometry_message.hpp), mapped through an
// offset that starts at 0. When the sender's clock steps (a PTP or GPS re-sync), its messages stop
// fitting the age window; a few in a row with one consistent offset are a step (kTimeStep): the
// offset is re-anchored (accepted stamps continue on our clock), so the stream is not rejected as
// stale for ever, and the step is an integrity fault: an estimator whose clock jumped, or that fell
// behind by more than max_age, cannot be told apart here, and neither is to be trusted.
#include <array>
#include <cstddef>
#include <cstdint>

#include "irbl/hal/odometry_udp/odometry_message.hpp"
#include "irbl/hal/sensor_clock.hpp"

namespace irbl::hal::odometry_udp {

enum class OdometryFault : std::uint8_t {
  kNone = 0,
  kMalformed,   ///< decode failed (truncated, CRC, magic, version, length, flags)
  kNotFinite,   ///< NaN / infinity in a field (a diverged estimator)
  kBadValue,    ///< non-unit quaternion, negative variance
  kReordered,   ///< sequence not newer than the last accepted one (duplicate or late)
  kStale,       ///< stamp older than max_age_ns at arrival, from the future, or not after the last
  kJump,        ///< position or attitude moved more than physically possible since the last one
  kTimeout,     ///< nothing valid for timeout_ns
  kTimeStep,    ///< the sender's clock stepped: re-anchored (this message dropped)
  kCount
};
const char* to_string(OdometryFault f);

struct StreamLimits {
  std::int64_t max_age_ns = 100'000'000;      ///< arrival - stamp
  std::int64_t max_future_ns = 5'000'000;     ///< stamp may lead arrival by clock noise only
  std::int64_t timeout_ns = 200'000'000;      ///< silence before kTimeout
  double max_speed = 15.0;                    ///< m/s: jump if |dp| > max_speed * dt + jump_margin
  double jump_margin = 0.3;                   ///< m
  double max_rate = 20.0;                     ///< rad/s: jump if rotation > max_rate * dt + angle_margin
  double angle_margin = 0.2;                  ///< rad
  std::uint32_t max_sequence_gap = 1000;      ///< a newer sequence more than this ahead = restart/reorder
  std::uint32_t time_step_confirm = 3;        ///< messages in a row off the age window that make a step
  std::int64_t time_step_agree_ns = 10'000'000;  ///< their offsets agree within this
};

class OdometryStreamCheck {
 public:
  explicit OdometryStreamCheck(const StreamLimits& limits = {})
      : lim_(limits),
        clock_({limits.max_age_ns, limits.max_future_ns, limits.time_step_agree_ns, limits.time_step_confirm},
               /*anchored=*/true, 0) {}

  /// One datagram arrived at `arrival_ns`. Returns kNone and fills `out` when it may be used.
  OdometryFault on_datagram(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns, OdometryMessage& out);
  /// Same for an already-decoded message (last() then holds it, its stamp on our clock).
  OdometryFault on_message(const OdometryMessage& m, std::int64_t arrival_ns);
  /// Polled without data: kTimeout once nothing valid came for timeout_ns (after the first one).
  OdometryFault check_timeout(std::int64_t now_ns);

  [[nodiscard]] OdometryFault last_fault() const { return last_fault_; }
  [[nodiscard]] std::uint64_t count(OdometryFault f) const { return counts_[static_cast<std::size_t>(f)]; }
  [[nodiscard]] std::uint64_t accepted() const { return counts_[0]; }
  [[nodiscard]] bool has_sample() const { return have_last_; }
  [[nodiscard]] const OdometryMessage& last() const { return last_; }
  [[nodiscard]] std::int64_t last_arrival_ns() const { return last_arrival_ns_; }
  /// Wire stamp -> our clock (0 until a time step).
  [[nodiscard]] std::int64_t time_offset_ns() const { return clock_.offset_ns(); }
  /// The last time step (> 0: the sender's clock jumped ahead).
  [[nodiscard]] std::int64_t last_time_step_ns() const { return clock_.last_step_ns(); }
  /// Faults that mean the estimate must not be trusted (the failsafe's): NaN, impossible values,
  /// jumps, time steps. Malformed, reordered or stale messages are drops; silence is a timeout.
  [[nodiscard]] static bool is_integrity_fault(OdometryFault f) {
    return f == OdometryFault::kNotFinite || f == OdometryFault::kBadValue || f == OdometryFault::kJump ||
           f == OdometryFault::kTimeStep;
  }
  [[nodiscard]] std::uint64_t integrity_faults() const {
    return count(OdometryFault::kNotFinite) + count(OdometryFault::kBadValue) + count(OdometryFault::kJump) +
           count(OdometryFault::kTimeStep);
  }

 private:
  OdometryFault record(OdometryFault f);

  StreamLimits lim_;
  SensorClock clock_;
  OdometryMessage last_{};
  bool have_last_ = false;
  std::int64_t last_arrival_ns_ = 0;
  OdometryFault last_fault_ = OdometryFault::kNone;
  std::array<std::uint64_t, static_cast<std::size_t>(OdometryFault::kCount)> counts_{};
};

}  // namespace irbl::hal::odometry_udp
