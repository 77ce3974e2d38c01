// libFuzzer entry point for the odometry stream checks (OdometryStreamCheck): a stream of datagrams
// as the UDP backend sees it. The input is a list of 16-byte records (the first 64 are read), one
// datagram each; a record moves the previous message (so most datagrams are plausible and the
// order, age and jump checks are reached) or breaks it:
//   0  u16  arrival step, 10 us units (arrival starts at 1 s, CLOCK_MONOTONIC-like)
//   2  i16  stamp lag behind the arrival, 10 us units (negative: from the future)
//   4  i8   sequence step
//   5  u8   flags: 1 covariance valid, 2 raw stamp (bytes 6..13, replacing the steps below),
//               4 bad CRC, 8 truncated, 16 NaN velocity, 32 position jump of 1 km
//   6  i16  yaw step, mrad
//   8  i16  x, y, z steps, cm
//  14  u16  roll, 0.1 mrad
// Invariants: every datagram gets exactly one counted verdict, accepted exactly when it decodes
// and passes the stream rules; what is accepted has a newer sequence, a later stamp (on our clock,
// after any re-anchored time step) within the age window of its arrival, and no jump beyond the
// speed and rate limits.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "fuzz_check.hpp"
#include "irbl/hal/odometry_udp/odometry_message.hpp"
#include "irbl/hal/odometry_udp/odometry_stream_check.hpp"

namespace odo = irbl::hal::odometry_udp;

namespace {
constexpr std::size_t kRecord = 16;
constexpr std::size_t kMaxRecords = 64;  // plenty for the stream rules; keeps an input fast (3 CRCs a record)

std::uint16_t u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::int16_t i16(const std::uint8_t* p) { return static_cast<std::int16_t>(u16(p)); }
std::int64_t i64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return static_cast<std::int64_t>(v);
}

double rotation_angle(const odo::OdometryMessage& a, const odo::OdometryMessage& b) {
  double dot = 0;
  for (std::size_t i = 0; i < 4; ++i) dot += static_cast<double>(a.attitude[i]) * static_cast<double>(b.attitude[i]);
  return 2.0 * std::acos(std::fmin(1.0, std::fabs(dot)));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const odo::StreamLimits lim;
  odo::OdometryStreamCheck check(lim);
  odo::OdometryMessage m;  // the message the next record moves
  m.position = {0.0, 0.0, 1.5};
  double yaw = 0, roll = 0;
  std::int64_t arrival = 1'000'000'000;
  std::uint64_t datagrams = 0, timeout_polls = 0;
  bool have_accepted = false;
  odo::OdometryMessage accepted;

  for (std::size_t off = 0; off + kRecord <= size && off < kMaxRecords * kRecord; off += kRecord) {
    const std::uint8_t* r = data + off;
    const std::uint8_t flags = r[5];
    arrival += static_cast<std::int64_t>(u16(r)) * 10'000;
    m.sequence += static_cast<std::uint32_t>(static_cast<std::int8_t>(r[4]));
    m.covariance_valid = (flags & 1U) != 0;
    m.covariance = {};
    if (m.covariance_valid) m.covariance[0] = m.covariance[6] = m.covariance[11] = 0.01F;
    if ((flags & 2U) != 0) {
      m.stamp_ns = i64(r + 6);
    } else {
      m.stamp_ns = arrival - static_cast<std::int64_t>(i16(r + 2)) * 10'000;
      yaw += 1e-3 * i16(r + 6);
      roll = 1e-4 * u16(r + 14);
      for (std::size_t k = 0; k < 3; ++k) m.position[k] += 0.01 * i16(r + 8 + 2 * k);
      if ((flags & 32U) != 0) m.position[0] += 1000.0;
      // Roll, then yaw: a unit quaternion w, x, y, z.
      const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2), cr = std::cos(roll / 2), sr = std::sin(roll / 2);
      m.attitude = {static_cast<float>(cy * cr), static_cast<float>(cy * sr), static_cast<float>(sy * sr),
                    static_cast<float>(sy * cr)};
    }
    m.velocity = {0.5F, 0.0F, 0.0F};
    if ((flags & 16U) != 0) m.velocity[1] = std::nanf("");

    std::uint8_t dg[odo::kMessageSize];
    odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(dg, odo::kMessageSize));
    if ((flags & 4U) != 0) dg[odo::kCrcOffset] ^= 0x5AU;
    const std::size_t len = (flags & 8U) != 0 ? 100 : odo::kMessageSize;
    const std::span<const std::uint8_t> bytes(dg, len);

    if (check.check_timeout(arrival) == odo::OdometryFault::kTimeout) {
      ++timeout_polls;
      IRBL_FUZZ_CHECK(have_accepted && arrival - check.last_arrival_ns() > lim.timeout_ns);
    }
    odo::OdometryMessage decoded, out;
    const odo::DecodeError e = odo::decode(bytes, decoded);
    const odo::OdometryFault f = check.on_datagram(bytes, arrival, out);
    IRBL_FUZZ_CHECK(irbl::fuzz::named(odo::to_string(f)));
    ++datagrams;
    if (e != odo::DecodeError::kOk) {
      IRBL_FUZZ_CHECK(f == odo::OdometryFault::kMalformed || f == odo::OdometryFault::kNotFinite ||
                      f == odo::OdometryFault::kBadValue);
      continue;
    }
    IRBL_FUZZ_CHECK(f != odo::OdometryFault::kMalformed && f != odo::OdometryFault::kNotFinite &&
                    f != odo::OdometryFault::kBadValue && f != odo::OdometryFault::kTimeout);
    if (f != odo::OdometryFault::kNone) continue;

    // The stamp comes out on our clock: the wire's plus the offset a time step re-anchored.
    IRBL_FUZZ_CHECK(std::memcmp(&out.position, &decoded.position, sizeof out.position) == 0 &&
                    out.sequence == decoded.sequence && out.stamp_ns == decoded.stamp_ns + check.time_offset_ns());
    IRBL_FUZZ_CHECK(out.stamp_ns >= arrival - lim.max_age_ns && out.stamp_ns <= arrival + lim.max_future_ns);
    if (have_accepted) {
      const std::uint32_t ahead = out.sequence - accepted.sequence;
      IRBL_FUZZ_CHECK(ahead >= 1 && ahead <= lim.max_sequence_gap);
      IRBL_FUZZ_CHECK(out.stamp_ns > accepted.stamp_ns);
      const double dt = 1e-9 * static_cast<double>(out.stamp_ns - accepted.stamp_ns);
      double d2 = 0;
      for (std::size_t k = 0; k < 3; ++k)
        d2 += (out.position[k] - accepted.position[k]) * (out.position[k] - accepted.position[k]);
      IRBL_FUZZ_CHECK(std::sqrt(d2) <= lim.max_speed * dt + lim.jump_margin);
      IRBL_FUZZ_CHECK(rotation_angle(out, accepted) <= lim.max_rate * dt + lim.angle_margin);
    }
    accepted = out;
    have_accepted = true;
    IRBL_FUZZ_CHECK(check.has_sample() && check.last().sequence == out.sequence && check.last_arrival_ns() == arrival);
  }

  std::uint64_t verdicts = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(odo::OdometryFault::kCount); ++k)
    if (static_cast<odo::OdometryFault>(k) != odo::OdometryFault::kTimeout)
      verdicts += check.count(static_cast<odo::OdometryFault>(k));
  IRBL_FUZZ_CHECK(verdicts == datagrams);
  IRBL_FUZZ_CHECK(check.count(odo::OdometryFault::kTimeout) <= timeout_polls);
  return 0;
}
