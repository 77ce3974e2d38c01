#include "irbl/hal/odometry_udp/odometry_stream_check.hpp"

#include <cmath>

namespace irbl::hal::odometry_udp {

const char* to_string(OdometryFault f) {
  switch (f) {
    case OdometryFault::kNone: return "none";
    case OdometryFault::kMalformed: return "malformed";
    case OdometryFault::kNotFinite: return "not_finite";
    case OdometryFault::kBadValue: return "bad_value";
    case OdometryFault::kReordered: return "reordered";
    case OdometryFault::kStale: return "stale";
    case OdometryFault::kJump: return "jump";
    case OdometryFault::kTimeout: return "timeout";
    case OdometryFault::kTimeStep: return "time_step";
    case OdometryFault::kCount: break;
  }
  return "unknown";
}

OdometryFault OdometryStreamCheck::record(OdometryFault f) {
  ++counts_[static_cast<std::size_t>(f)];
  last_fault_ = f;
  return f;
}

OdometryFault OdometryStreamCheck::on_datagram(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns,
                                               OdometryMessage& out) {
  OdometryMessage m;
  const DecodeError e = decode(datagram, m);
  if (e == DecodeError::kNotFinite) return record(OdometryFault::kNotFinite);
  if (e == DecodeError::kBadQuaternion || e == DecodeError::kBadCovariance) return record(OdometryFault::kBadValue);
  if (e != DecodeError::kOk) return record(OdometryFault::kMalformed);
  const OdometryFault f = on_message(m, arrival_ns);
  if (f == OdometryFault::kNone) out = last_;
  return f;
}

OdometryFault OdometryStreamCheck::on_message(const OdometryMessage& in, std::int64_t arrival_ns) {
  // The stamp comes from the wire (any int64): the clock checks it against the window around the
  // arrival without overflowing, and tells a lone late stamp from a step of the sender's clock.
  switch (clock_.observe(in.stamp_ns, arrival_ns)) {
    case SensorTime::kSuspect: return record(OdometryFault::kStale);
    case SensorTime::kStepped: return record(OdometryFault::kTimeStep);
    case SensorTime::kOk: break;
  }
  OdometryMessage m = in;
  m.stamp_ns = clock_.to_host(in.stamp_ns);
  if (have_last_) {
    // Sequence arithmetic modulo 2^32: newer means 1..max_sequence_gap ahead.
    const std::uint32_t ahead = m.sequence - last_.sequence;
    if (ahead == 0 || ahead > lim_.max_sequence_gap) return record(OdometryFault::kReordered);
    if (m.stamp_ns <= last_.stamp_ns) return record(OdometryFault::kStale);
    const double dt = 1e-9 * static_cast<double>(m.stamp_ns - last_.stamp_ns);
    double d2 = 0;
    for (std::size_t i = 0; i < 3; ++i) d2 += (m.position[i] - last_.position[i]) * (m.position[i] - last_.position[i]);
    if (std::sqrt(d2) > lim_.max_speed * dt + lim_.jump_margin) return record(OdometryFault::kJump);
    // Rotation between the two attitudes: 2 acos |<q1, q2>|.
    double dot = 0;
    for (std::size_t i = 0; i < 4; ++i) dot += static_cast<double>(m.attitude[i]) * static_cast<double>(last_.attitude[i]);
    const double angle = 2.0 * std::acos(std::fmin(1.0, std::fabs(dot)));
    if (angle > lim_.max_rate * dt + lim_.angle_margin) return record(OdometryFault::kJump);
  }
  last_ = m;
  have_last_ = true;
  last_arrival_ns_ = arrival_ns;
  return record(OdometryFault::kNone);
}

OdometryFault OdometryStreamCheck::check_timeout(std::int64_t now_ns) {
  if (have_last_ && now_ns - last_arrival_ns_ > lim_.timeout_ns) {
    if (last_fault_ != OdometryFault::kTimeout) record(OdometryFault::kTimeout);
    return OdometryFault::kTimeout;
  }
  return OdometryFault::kNone;
}

}  // namespace irbl::hal::odometry_udp
