// libFuzzer entry point for the external odometry message (hal/odometry_udp): one datagram, as the
// UDP backend receives it. An accepted datagram
//  - is exactly 172 bytes with finite numbers, a unit quaternion and non-negative variances;
//  - re-encodes to the same bytes (decode(encode(m)) == m, byte for byte);
// and the stream check's first datagram (no history yet) is accepted exactly when decode() accepts
// it, its fault type following the decode error.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "irbl/hal/odometry_udp/odometry_message.hpp"
#include "irbl/hal/odometry_udp/odometry_stream_check.hpp"

namespace odo = irbl::hal::odometry_udp;

namespace {
odo::OdometryFault fault_of(odo::DecodeError e) {
  switch (e) {
    case odo::DecodeError::kOk:
      return odo::OdometryFault::kNone;
    case odo::DecodeError::kNotFinite:
      return odo::OdometryFault::kNotFinite;
    case odo::DecodeError::kBadQuaternion:
    case odo::DecodeError::kBadCovariance:
      return odo::OdometryFault::kBadValue;
    default:
      return odo::OdometryFault::kMalformed;
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> d(data, size);
  odo::OdometryMessage m;
  const odo::DecodeError e = odo::decode(d, m);

  // Arriving at its own stamp, a decodable message is neither stale nor (first one) out of order.
  odo::OdometryStreamCheck check;
  odo::OdometryMessage out;
  const odo::OdometryFault f = check.on_datagram(d, m.stamp_ns, out);
  IRBL_FUZZ_CHECK(f == fault_of(e));
  IRBL_FUZZ_CHECK(irbl::fuzz::named(odo::to_string(e)) && irbl::fuzz::named(odo::to_string(f)));
  if (e != odo::DecodeError::kOk) return 0;

  IRBL_FUZZ_CHECK(size == odo::kMessageSize);
  double n2 = 0;
  for (float q : m.attitude) n2 += static_cast<double>(q) * q;
  IRBL_FUZZ_CHECK(std::abs(std::sqrt(n2) - 1.0) <= 1e-3);
  for (double p : m.position) IRBL_FUZZ_CHECK(std::isfinite(p));
  std::uint8_t again[odo::kMessageSize];
  odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(again, odo::kMessageSize));
  for (std::size_t i = 0; i < odo::kMessageSize; ++i) IRBL_FUZZ_CHECK(again[i] == data[i]);
  return 0;
}
