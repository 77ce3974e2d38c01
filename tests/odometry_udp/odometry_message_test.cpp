// External odometry message codec and stream checks (LABEL core: also run on aarch64/armhf under
// qemu). Oracle: a golden datagram written by an independent Python encoder (golden_vector.py:
// struct + zlib.crc32), the CRC-32 check value, and hand-built malformed / stale / reordered /
// jumping streams with the fault each must produce.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "irbl/hal/odometry_udp/odometry_message.hpp"
#include "irbl/hal/odometry_udp/odometry_stream_check.hpp"

namespace odo = irbl::hal::odometry_udp;

namespace {

// golden_vector.py GOLDEN
const std::vector<std::uint8_t> kGolden = {0x49, 0x52, 0x42, 0x4f, 0x01, 0x01, 0xac, 0x00, 0x04, 0x03, 0x02, 0x01, 0x79, 0xdf, 0x0d, 0x86, 0x48, 0x70, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x3f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0xc0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x09, 0x40, 0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x80, 0xbe, 0x00, 0x00, 0x00, 0x3e, 0xf3, 0x04, 0x35, 0x3f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf3, 0x04, 0x35, 0x3f, 0x0a, 0xd7, 0x23, 0x3c, 0x0a, 0xd7, 0xa3, 0x3c, 0x00, 0x00, 0x00, 0xbf, 0x0a, 0xd7, 0x23, 0x3c, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x0a, 0xd7, 0xa3, 0x3c, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x8f, 0xc2, 0xf5, 0x3c, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x6f, 0x12, 0x83, 0x3a, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x6f, 0x12, 0x03, 0x3b, 0x00, 0x00, 0x00, 0x00, 0xa6, 0x9b, 0x44, 0x3b, 0x57, 0xaa, 0x4c, 0x85};

odo::OdometryMessage golden_message() {
  odo::OdometryMessage m;
  m.sequence = 0x01020304u;
  m.stamp_ns = 123456789012345;
  m.position = {1.5, -2.25, 3.125};
  m.velocity = {0.5f, -0.25f, 0.125f};
  m.attitude = {0.70710678f, 0.0f, 0.0f, 0.70710678f};
  m.angular_rate = {0.01f, 0.02f, -0.5f};
  m.covariance = {};
  m.covariance[0] = 0.01f;
  m.covariance[6] = 0.02f;
  m.covariance[11] = 0.03f;
  m.covariance[15] = 0.001f;
  m.covariance[18] = 0.002f;
  m.covariance[20] = 0.003f;
  m.covariance_valid = true;
  return m;
}

std::vector<std::uint8_t> bytes_of(const odo::OdometryMessage& m) {
  std::vector<std::uint8_t> b(odo::kMessageSize);
  odo::encode(m, std::span<std::uint8_t, odo::kMessageSize>(b.data(), odo::kMessageSize));
  return b;
}

TEST(OdometryMessage, Crc32CheckValue) {
  const std::uint8_t s[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(odo::crc32(s), 0xCBF43926u);
}

TEST(OdometryMessage, EncodeMatchesIndependentEncoder) {
  ASSERT_EQ(kGolden.size(), odo::kMessageSize);
  EXPECT_EQ(bytes_of(golden_message()), kGolden);
}

TEST(OdometryMessage, DecodeGolden) {
  odo::OdometryMessage m;
  ASSERT_EQ(odo::decode(kGolden, m), odo::DecodeError::kOk);
  EXPECT_EQ(m.sequence, 0x01020304u);
  EXPECT_EQ(m.stamp_ns, 123456789012345);
  EXPECT_EQ(m.position[1], -2.25);
  EXPECT_EQ(m.velocity[2], 0.125f);
  EXPECT_FLOAT_EQ(m.attitude[3], 0.70710678f);
  EXPECT_EQ(m.angular_rate[2], -0.5f);
  EXPECT_EQ(m.covariance[20], 0.003f);
  EXPECT_TRUE(m.covariance_valid);
}

TEST(OdometryMessage, EveryTruncationAndBitFlipRejected) {
  odo::OdometryMessage m;
  for (std::size_t n = 0; n < kGolden.size(); ++n) {
    const odo::DecodeError e = odo::decode(std::span<const std::uint8_t>(kGolden.data(), n), m);
    EXPECT_TRUE(e == odo::DecodeError::kTruncated) << n << ": " << odo::to_string(e);
  }
  std::vector<std::uint8_t> longer = kGolden;
  longer.push_back(0);
  EXPECT_EQ(odo::decode(longer, m), odo::DecodeError::kBadLength);
  for (std::size_t i = 0; i < kGolden.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> b = kGolden;
      b[i] = static_cast<std::uint8_t>(b[i] ^ (1u << bit));
      EXPECT_NE(odo::decode(b, m), odo::DecodeError::kOk) << "byte " << i << " bit " << bit;
    }
  }
}

TEST(OdometryMessage, TypedErrorsWithValidCrc) {
  odo::OdometryMessage m = golden_message(), out;
  m.position[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(odo::decode(bytes_of(m), out), odo::DecodeError::kNotFinite);
  m = golden_message();
  m.angular_rate[1] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(odo::decode(bytes_of(m), out), odo::DecodeError::kNotFinite);
  m = golden_message();
  m.attitude = {0.9f, 0.0f, 0.0f, 0.0f};
  EXPECT_EQ(odo::decode(bytes_of(m), out), odo::DecodeError::kBadQuaternion);
  m = golden_message();
  m.covariance[11] = -0.1f;
  EXPECT_EQ(odo::decode(bytes_of(m), out), odo::DecodeError::kBadCovariance);
  m.covariance_valid = false;  // ignored when flagged invalid
  EXPECT_EQ(odo::decode(bytes_of(m), out), odo::DecodeError::kOk);
  std::vector<std::uint8_t> b = bytes_of(golden_message());
  b[4] = 2;  // version 2 (the CRC is checked after the header fields)
  EXPECT_EQ(odo::decode(b, out), odo::DecodeError::kBadVersion);
}

// The signed layout is framed here (the tag is checked by odometry_auth, with libsodium): flag bit
// 1, length 196, the counter at 172; a decoder without a key reads the estimate as before.
TEST(OdometryMessage, SignedFraming) {
  std::vector<std::uint8_t> b(odo::kSignedMessageSize);
  odo::encode_unsealed(golden_message(), 0x1122334455667788u,
                       std::span<std::uint8_t, odo::kSignedMessageSize>(b.data(), b.size()));
  EXPECT_EQ(b[5], odo::kFlagCovariance | odo::kFlagSigned);
  EXPECT_EQ(b[6] | (b[7] << 8), 196);
  EXPECT_EQ(b[odo::kCounterOffset], 0x88);
  EXPECT_EQ(b[odo::kCounterOffset + 7], 0x11);
  // Bytes 8..167 are the unsigned message's.
  EXPECT_TRUE(std::equal(b.begin() + 8, b.begin() + 168, kGolden.begin() + 8));
  odo::OdometryMessage m;
  odo::Framing f;
  ASSERT_EQ(odo::decode(b, m, &f), odo::DecodeError::kOk);
  EXPECT_TRUE(f.is_signed);
  EXPECT_EQ(f.counter, 0x1122334455667788u);
  EXPECT_EQ(m.sequence, 0x01020304u);
  for (std::size_t n = 0; n < b.size(); ++n) {
    EXPECT_EQ(odo::decode(std::span<const std::uint8_t>(b.data(), n), m), odo::DecodeError::kTruncated) << n;
  }
  std::vector<std::uint8_t> u = kGolden;
  u[5] |= odo::kFlagSigned;  // flagged signed with the unsigned length
  EXPECT_EQ(odo::decode(u, m), odo::DecodeError::kBadLength);
  b[5] |= 0x04;  // a reserved bit (CRC recomputed so the flag check is reached)
  const std::uint32_t crc = odo::crc32(std::span<const std::uint8_t>(b.data(), odo::kCrcOffset));
  for (int i = 0; i < 4; ++i) b[odo::kCrcOffset + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
  EXPECT_EQ(odo::decode(b, m), odo::DecodeError::kBadFlags);
}

// ---- stream checks ---------------------------------------------------------------------------
constexpr std::int64_t kMs = 1'000'000;

odo::OdometryMessage at(std::uint32_t seq, std::int64_t stamp, double x) {
  odo::OdometryMessage m;
  m.sequence = seq;
  m.stamp_ns = stamp;
  m.position = {x, 0.0, 1.5};
  return m;
}

TEST(OdometryStream, SteadyStreamAccepted) {
  odo::OdometryStreamCheck c;
  for (std::uint32_t i = 0; i < 100; ++i) {
    const std::int64_t t = 1000 * kMs + i * 10 * kMs;
    ASSERT_EQ(c.on_message(at(i, t, 0.01 * i), t + 2 * kMs), odo::OdometryFault::kNone) << i;
  }
  EXPECT_EQ(c.accepted(), 100u);
  EXPECT_EQ(c.last_fault(), odo::OdometryFault::kNone);
}

TEST(OdometryStream, ReorderedAndDuplicateRejected) {
  odo::OdometryStreamCheck c;
  const std::int64_t t = 1000 * kMs;
  ASSERT_EQ(c.on_message(at(10, t, 0), t), odo::OdometryFault::kNone);
  EXPECT_EQ(c.on_message(at(10, t + 10 * kMs, 0), t + 10 * kMs), odo::OdometryFault::kReordered);  // duplicate
  EXPECT_EQ(c.on_message(at(8, t + 20 * kMs, 0), t + 20 * kMs), odo::OdometryFault::kReordered);   // late
  EXPECT_EQ(c.on_message(at(5000, t + 30 * kMs, 0), t + 30 * kMs), odo::OdometryFault::kReordered);  // restart
  EXPECT_EQ(c.on_message(at(11, t + 40 * kMs, 0), t + 40 * kMs), odo::OdometryFault::kNone);
  EXPECT_EQ(c.count(odo::OdometryFault::kReordered), 3u);
  // Sequence wrap-around is newer, not reordered.
  odo::OdometryStreamCheck w;
  ASSERT_EQ(w.on_message(at(0xFFFFFFFFu, t, 0), t), odo::OdometryFault::kNone);
  EXPECT_EQ(w.on_message(at(0, t + 10 * kMs, 0), t + 10 * kMs), odo::OdometryFault::kNone);
}

TEST(OdometryStream, StaleRejected) {
  odo::OdometryStreamCheck c;
  const std::int64_t t = 1000 * kMs;
  EXPECT_EQ(c.on_message(at(1, t - 150 * kMs, 0), t), odo::OdometryFault::kStale);  // older than 100 ms
  EXPECT_EQ(c.on_message(at(1, t + 50 * kMs, 0), t), odo::OdometryFault::kStale);   // from the future
  ASSERT_EQ(c.on_message(at(1, t, 0), t), odo::OdometryFault::kNone);
  EXPECT_EQ(c.on_message(at(2, t - 5 * kMs, 0), t + 1 * kMs), odo::OdometryFault::kStale);  // newer seq, older stamp
}

TEST(OdometryStream, StampsAtTheInt64EndsAreStaleNotOverflow) {
  // The stamp is any int64 off the wire; the age check must not compute arrival - stamp.
  odo::OdometryStreamCheck c;
  const std::int64_t t = 1000 * kMs;
  EXPECT_EQ(c.on_message(at(1, std::numeric_limits<std::int64_t>::min(), 0), t), odo::OdometryFault::kStale);
  EXPECT_EQ(c.on_message(at(1, std::numeric_limits<std::int64_t>::max(), 0), t), odo::OdometryFault::kStale);
  EXPECT_EQ(c.on_message(at(1, t - 100 * kMs, 0), t), odo::OdometryFault::kNone);  // exactly max_age: taken
  EXPECT_EQ(c.on_message(at(2, t + 5 * kMs, 0), t), odo::OdometryFault::kNone);    // exactly max_future
  EXPECT_EQ(c.count(odo::OdometryFault::kStale), 2u);
}

// The sender's clock steps (forward and backward) at message 20 of a 100 Hz stream that arrives
// 2 ms after its stamps: two messages are stale, the third is the time step (re-anchored,
// dropped, an integrity fault), and the stream goes on, its stamps on our clock again.
TEST(OdometryStream, ClockStepIsATypedFaultAndReanchored) {
  for (const std::int64_t step : {2'000 * kMs, -2'000 * kMs, -300 * kMs, 50 * kMs}) {
    odo::OdometryStreamCheck c;
    std::vector<odo::OdometryFault> got;
    std::int64_t last_stamp = 0;
    for (std::uint32_t i = 0; i < 40; ++i) {
      const std::int64_t t = 1000 * kMs + i * 10 * kMs;
      odo::OdometryMessage out;
      const odo::OdometryMessage m = at(i, t + (i >= 20 ? step : 0), 0.01 * i);
      std::array<std::uint8_t, odo::kMessageSize> dg{};
      odo::encode(m, dg);
      got.push_back(c.on_datagram(dg, t + 2 * kMs, out));
      if (got.back() == odo::OdometryFault::kNone) {
        EXPECT_EQ(out.stamp_ns, t) << "on our clock, " << step;
        EXPECT_GT(out.stamp_ns, last_stamp);
        last_stamp = out.stamp_ns;
      }
    }
    for (std::uint32_t i = 0; i < 40; ++i) {
      const odo::OdometryFault want = i == 20 || i == 21 ? odo::OdometryFault::kStale
                                      : i == 22         ? odo::OdometryFault::kTimeStep
                                                        : odo::OdometryFault::kNone;
      EXPECT_EQ(got[i], want) << "message " << i << ", step " << step;
    }
    EXPECT_EQ(c.count(odo::OdometryFault::kTimeStep), 1u);
    EXPECT_EQ(c.last_time_step_ns(), step);
    EXPECT_EQ(c.integrity_faults(), 1u) << "a step is not to be trusted";
    EXPECT_TRUE(odo::OdometryStreamCheck::is_integrity_fault(odo::OdometryFault::kTimeStep));
    EXPECT_FALSE(odo::OdometryStreamCheck::is_integrity_fault(odo::OdometryFault::kStale));
  }
}

TEST(OdometryStream, PositionAndAttitudeJumpsRejected) {
  odo::OdometryStreamCheck c;
  const std::int64_t t = 1000 * kMs;
  ASSERT_EQ(c.on_message(at(1, t, 0.0), t), odo::OdometryFault::kNone);
  // 10 ms later: 15 m/s * 0.01 s + 0.3 m = 0.45 m is the most it can move.
  EXPECT_EQ(c.on_message(at(2, t + 10 * kMs, 0.44), t + 10 * kMs), odo::OdometryFault::kNone);
  EXPECT_EQ(c.on_message(at(3, t + 20 * kMs, 0.44 + 0.46), t + 20 * kMs), odo::OdometryFault::kJump);
  odo::OdometryMessage m = at(4, t + 30 * kMs, 0.44);
  // 90 degrees about z in 10 ms (limit 20 rad/s * 0.02 s + 0.2 rad = 0.6 rad since the last accepted).
  m.attitude = {0.70710678f, 0.0f, 0.0f, 0.70710678f};
  EXPECT_EQ(c.on_message(m, t + 30 * kMs), odo::OdometryFault::kJump);
  // q and -q are the same attitude: no jump.
  m.attitude = {-1.0f, 0.0f, 0.0f, 0.0f};
  EXPECT_EQ(c.on_message(m, t + 30 * kMs), odo::OdometryFault::kNone);
  EXPECT_EQ(c.count(odo::OdometryFault::kJump), 2u);
}

TEST(OdometryStream, MalformedNanAndTimeoutAreTypedFaults) {
  odo::OdometryStreamCheck c;
  odo::OdometryMessage out;
  const std::int64_t t = 123456789012345;  // the golden stamp
  EXPECT_EQ(c.on_datagram(std::span<const std::uint8_t>(kGolden.data(), 50), t, out), odo::OdometryFault::kMalformed);
  ASSERT_EQ(c.on_datagram(kGolden, t, out), odo::OdometryFault::kNone);
  odo::OdometryMessage nan = golden_message();
  nan.sequence += 1;
  nan.stamp_ns += 10 * kMs;
  nan.velocity[0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(c.on_datagram(bytes_of(nan), t + 10 * kMs, out), odo::OdometryFault::kNotFinite);
  odo::OdometryMessage q = golden_message();
  q.sequence += 2;
  q.stamp_ns += 20 * kMs;
  q.attitude = {0.1f, 0.0f, 0.0f, 0.0f};
  EXPECT_EQ(c.on_datagram(bytes_of(q), t + 20 * kMs, out), odo::OdometryFault::kBadValue);
  EXPECT_EQ(c.check_timeout(t + 150 * kMs), odo::OdometryFault::kNone);
  EXPECT_EQ(c.check_timeout(t + 250 * kMs), odo::OdometryFault::kTimeout);
  EXPECT_EQ(c.check_timeout(t + 300 * kMs), odo::OdometryFault::kTimeout);
  EXPECT_EQ(c.count(odo::OdometryFault::kTimeout), 1u);  // counted once per silence
  EXPECT_EQ(c.last_fault(), odo::OdometryFault::kTimeout);
  EXPECT_EQ(c.accepted(), 1u);
}

}  // namespace
