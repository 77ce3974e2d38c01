// libFuzzer entry point for the external odometry message (hal/odometry_udp): one datagram, as the
// UDP backend receives it. An accepted datagram
//  - is exactly 172 bytes (196 when flagged signed) with finite numbers, a unit quaternion and
//    non-negative variances;
//  - re-encodes to the same bytes (decode(encode(m)) == m, byte for byte; a signed one up to its tag);
// the stream check's first datagram (no history yet) is accepted exactly when decode() accepts
// it, its fault type following the decode error; and the authenticator, under the tests' key
// (golden_vector.py KEY, which signs the corpus), gives the verdict the layout rules say, takes
// a datagram only when its tag is the HMAC of its first 180 bytes, and refuses it the second time.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "fuzz_check.hpp"
#include "irbl/hal/odometry_udp/odometry_auth.hpp"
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
const odo::OdometryKey& fuzz_key() {
  static const odo::OdometryKey k = [] {
    odo::OdometryKey key;
    for (std::size_t i = 0; i < key.bytes.size(); ++i) key.bytes[i] = static_cast<std::uint8_t>(0xA0 + i);
    return key;
  }();
  return k;
}

// The verdict from the layout alone (odometry_message.hpp), written apart from verify().
odo::AuthVerdict expected_verdict(std::span<const std::uint8_t> d) {
  if (d.size() < odo::kHeaderSize) return odo::AuthVerdict::kTruncated;
  if (d[0] != 'I' || d[1] != 'R' || d[2] != 'B' || d[3] != 'O' || d[4] != odo::kVersion) return odo::AuthVerdict::kMalformed;
  if ((d[5] & odo::kFlagSigned) == 0) return odo::AuthVerdict::kUnsigned;
  if ((d[6] | (d[7] << 8)) != static_cast<int>(odo::kSignedMessageSize)) return odo::AuthVerdict::kMalformed;
  if (d.size() < odo::kSignedMessageSize) return odo::AuthVerdict::kTruncated;
  if (d.size() > odo::kSignedMessageSize) return odo::AuthVerdict::kMalformed;
  const odo::Tag t = odo::compute_tag(fuzz_key(), d.first(odo::kTagOffset));
  return std::memcmp(t.data(), d.data() + odo::kTagOffset, odo::kTagSize) == 0 ? odo::AuthVerdict::kOk
                                                                                  : odo::AuthVerdict::kBadMac;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool sodium_ready = odo::auth_init();
  IRBL_FUZZ_CHECK(sodium_ready);
  const std::span<const std::uint8_t> d(data, size);

  odo::OdometryAuthenticator auth(fuzz_key());
  const odo::AuthVerdict v = auth.verify(d);
  IRBL_FUZZ_CHECK(v == expected_verdict(d));
  IRBL_FUZZ_CHECK(irbl::fuzz::named(odo::to_string(v)));
  if (v == odo::AuthVerdict::kOk) {
    IRBL_FUZZ_CHECK(auth.has_counter() && auth.verify(d) == odo::AuthVerdict::kReplay);
  } else {
    IRBL_FUZZ_CHECK(!auth.has_counter());
  }

  odo::OdometryMessage m;
  odo::Framing framing;
  const odo::DecodeError e = odo::decode(d, m, &framing);

  // Arriving at its own stamp, a decodable message is neither stale nor (first one) out of order.
  odo::OdometryStreamCheck check;
  odo::OdometryMessage out;
  const odo::OdometryFault f = check.on_datagram(d, m.stamp_ns, out);
  IRBL_FUZZ_CHECK(f == fault_of(e));
  IRBL_FUZZ_CHECK(irbl::fuzz::named(odo::to_string(e)) && irbl::fuzz::named(odo::to_string(f)));
  if (e != odo::DecodeError::kOk) return 0;

  IRBL_FUZZ_CHECK(framing.is_signed == ((data[5] & odo::kFlagSigned) != 0));
  IRBL_FUZZ_CHECK(size == (framing.is_signed ? odo::kSignedMessageSize : odo::kMessageSize));
  double n2 = 0;
  for (float q : m.attitude) n2 += static_cast<double>(q) * q;
  IRBL_FUZZ_CHECK(std::abs(std::sqrt(n2) - 1.0) <= 1e-3);
  for (double p : m.position) IRBL_FUZZ_CHECK(std::isfinite(p));
  std::uint8_t again[odo::kSignedMessageSize];
  if (framing.is_signed) {
    odo::encode_unsealed(m, framing.counter, std::span<std::uint8_t, odo::kSignedMessageSize>(again, odo::kSignedMessageSize));
    for (std::size_t i = 0; i < odo::kTagOffset; ++i) IRBL_FUZZ_CHECK(again[i] == data[i]);
    if (v == odo::AuthVerdict::kOk) {  // sealed again under the key: the very same bytes
      odo::seal(fuzz_key(), std::span<std::uint8_t, odo::kSignedMessageSize>(again, odo::kSignedMessageSize));
      for (std::size_t i = 0; i < odo::kSignedMessageSize; ++i) IRBL_FUZZ_CHECK(again[i] == data[i]);
    }
  } else {
    IRBL_FUZZ_CHECK(v == odo::AuthVerdict::kUnsigned);
    odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(again, odo::kMessageSize));
    for (std::size_t i = 0; i < odo::kMessageSize; ++i) IRBL_FUZZ_CHECK(again[i] == data[i]);
  }
  return 0;
}
