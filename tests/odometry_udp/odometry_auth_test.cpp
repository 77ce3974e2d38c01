// Signed odometry messages (odometry_auth.hpp). Oracles: the RFC 4231 HMAC-SHA256 test vectors
// (cases 1-7, case 5 truncated to 128 bits as our tag is) for the primitive, and a signed datagram
// written by an independent encoder (golden_vector.py --signed: struct, zlib and Python's
// hmac/hashlib, i.e. OpenSSL rather than libsodium). Then round trips, every bit flip, replays,
// counters going backwards or wrapping, and every truncation, each with its typed verdict.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "irbl/hal/odometry_udp/odometry_auth.hpp"
#include "irbl/hal/odometry_udp/odometry_message.hpp"

namespace odo = irbl::hal::odometry_udp;
using odo::AuthVerdict;

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes hex(const std::string& h) {
  Bytes b;
  for (std::size_t i = 0; i + 1 < h.size(); i += 2) b.push_back(static_cast<std::uint8_t>(std::stoul(h.substr(i, 2), nullptr, 16)));
  return b;
}
Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

std::string hmac_hex(const Bytes& key, const Bytes& data, std::size_t bytes = 32) {
  std::array<std::uint8_t, 32> out{};
  odo::hmac_sha256(key, data, out);
  std::string s;
  char b[3];
  for (std::size_t i = 0; i < bytes; ++i) {
    std::snprintf(b, sizeof b, "%02x", out[i]);
    s += b;
  }
  return s;
}

// golden_vector.py KEY, SIGNED_COUNTER, SIGNED_GOLDEN
odo::OdometryKey test_key() {
  odo::OdometryKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(0xA0 + i);
  return k;
}
constexpr std::uint64_t kGoldenCounter = 1'700'000'000'123'456'789ull;
const Bytes kSignedGolden = {0x49, 0x52, 0x42, 0x4f, 0x01, 0x03, 0xc4, 0x00, 0x04, 0x03, 0x02, 0x01, 0x79, 0xdf, 0x0d, 0x86, 0x48, 0x70, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x3f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x02, 0xc0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x09, 0x40, 0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x80, 0xbe, 0x00, 0x00, 0x00, 0x3e, 0xf3, 0x04, 0x35, 0x3f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf3, 0x04, 0x35, 0x3f, 0x0a, 0xd7, 0x23, 0x3c, 0x0a, 0xd7, 0xa3, 0x3c, 0x00, 0x00, 0x00, 0xbf, 0x0a, 0xd7, 0x23, 0x3c, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x0a, 0xd7, 0xa3, 0x3c, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x8f, 0xc2, 0xf5, 0x3c, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x6f, 0x12, 0x83, 0x3a, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x6f, 0x12, 0x03, 0x3b, 0x00, 0x00, 0x00, 0x00, 0xa6, 0x9b, 0x44, 0x3b, 0x6e, 0xd4, 0x0a, 0x50, 0x15, 0xcd, 0x85, 0x3d, 0xfe, 0x9c, 0x97, 0x17, 0xf9, 0x20, 0xd7, 0xc2, 0x8c, 0xfc, 0x9a, 0x9a, 0x28, 0x6e, 0xb6, 0x80, 0x93, 0x83, 0xf1, 0xa8};

odo::OdometryMessage golden_message() {  // as odometry_message_test.cpp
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

Bytes signed_bytes(const odo::OdometryMessage& m, std::uint64_t counter, const odo::OdometryKey& key = test_key()) {
  Bytes b(odo::kSignedMessageSize);
  odo::encode_signed(m, counter, key, std::span<std::uint8_t, odo::kSignedMessageSize>(b.data(), b.size()));
  return b;
}

class OdometryAuth : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(odo::auth_init()); }
};

}  // namespace

TEST_F(OdometryAuth, HmacSha256MatchesRfc4231) {
  EXPECT_EQ(hmac_hex(Bytes(20, 0x0b), text("Hi There")),
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  EXPECT_EQ(hmac_hex(text("Jefe"), text("what do ya want for nothing?")),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  EXPECT_EQ(hmac_hex(Bytes(20, 0xaa), Bytes(50, 0xdd)),
            "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe");
  EXPECT_EQ(hmac_hex(hex("0102030405060708090a0b0c0d0e0f10111213141516171819"), Bytes(50, 0xcd)),
            "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b");
  // Case 5: truncation to 128 bits, the tag length used on the wire.
  EXPECT_EQ(hmac_hex(Bytes(20, 0x0c), text("Test With Truncation"), 16), "a3b6167473100ee06e0c796c2955552b");
  EXPECT_EQ(hmac_hex(Bytes(131, 0xaa), text("Test Using Larger Than Block-Size Key - Hash Key First")),
            "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54");
  EXPECT_EQ(hmac_hex(Bytes(131, 0xaa), text("This is a test using a larger than block-size key and a larger than "
                                            "block-size data. The key needs to be hashed before being used by the "
                                            "HMAC algorithm.")),
            "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2");
}

TEST_F(OdometryAuth, TagIsTheTruncatedHmacOfTheFirst180Bytes) {
  const odo::OdometryKey k = test_key();
  const Bytes data(odo::kTagOffset, 0x5a);
  std::array<std::uint8_t, 32> full{};
  odo::hmac_sha256(k.bytes, data, full);
  const odo::Tag t = odo::compute_tag(k, data);
  EXPECT_EQ(std::memcmp(t.data(), full.data(), t.size()), 0);
}

TEST_F(OdometryAuth, EncodeMatchesIndependentEncoder) {
  ASSERT_EQ(kSignedGolden.size(), odo::kSignedMessageSize);
  EXPECT_EQ(signed_bytes(golden_message(), kGoldenCounter), kSignedGolden);
}

TEST_F(OdometryAuth, SignedGoldenDecodesAndVerifies) {
  odo::OdometryMessage m;
  odo::Framing f;
  ASSERT_EQ(odo::decode(kSignedGolden, m, &f), odo::DecodeError::kOk);
  EXPECT_TRUE(f.is_signed);
  EXPECT_EQ(f.counter, kGoldenCounter);
  EXPECT_EQ(m.sequence, 0x01020304u);
  EXPECT_EQ(m.position[1], -2.25);
  EXPECT_TRUE(m.covariance_valid);
  odo::OdometryAuthenticator a(test_key());
  EXPECT_EQ(a.verify(kSignedGolden), AuthVerdict::kOk);
  EXPECT_EQ(a.last_counter(), kGoldenCounter);
}

TEST_F(OdometryAuth, UnsignedStillDecodesButIsRefusedWithAKey) {
  Bytes u(odo::kMessageSize);
  odo::encode(golden_message(), std::span<std::uint8_t, odo::kMessageSize>(u.data(), u.size()));
  odo::OdometryMessage m;
  odo::Framing f;
  ASSERT_EQ(odo::decode(u, m, &f), odo::DecodeError::kOk);  // wire compatible: version 1, 172 bytes
  EXPECT_FALSE(f.is_signed);
  odo::OdometryAuthenticator a(test_key());
  EXPECT_EQ(a.verify(u), AuthVerdict::kUnsigned);
  EXPECT_EQ(a.count(AuthVerdict::kUnsigned), 1u);
  EXPECT_FALSE(a.has_counter());
}

TEST_F(OdometryAuth, RoundTrip) {
  odo::OdometryAuthenticator a(test_key());
  for (std::uint64_t c = 1; c <= 50; ++c) {
    odo::OdometryMessage m = golden_message();
    m.sequence += static_cast<std::uint32_t>(c);
    m.position[0] += 0.01 * static_cast<double>(c);
    m.covariance_valid = (c % 2) == 0;
    const Bytes b = signed_bytes(m, c * 1000);
    ASSERT_EQ(a.verify(b), AuthVerdict::kOk) << c;
    odo::OdometryMessage out;
    odo::Framing f;
    ASSERT_EQ(odo::decode(b, out, &f), odo::DecodeError::kOk);
    EXPECT_EQ(out.sequence, m.sequence);
    EXPECT_EQ(out.position, m.position);
    EXPECT_EQ(out.covariance_valid, m.covariance_valid);
    EXPECT_EQ(f.counter, c * 1000);
  }
  EXPECT_EQ(a.count(AuthVerdict::kOk), 50u);
  EXPECT_EQ(a.rejected(), 0u);
}

TEST_F(OdometryAuth, EveryBitFlipIsRejected) {
  for (std::size_t i = 0; i < kSignedGolden.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes b = kSignedGolden;
      b[i] = static_cast<std::uint8_t>(b[i] ^ (1u << bit));
      odo::OdometryAuthenticator a(test_key());
      const AuthVerdict v = a.verify(b);
      ASSERT_NE(v, AuthVerdict::kOk) << "byte " << i << " bit " << bit;
      EXPECT_FALSE(a.has_counter());
      // Header flips may turn it into another kind of datagram; every other byte is covered by the tag.
      if (i >= odo::kHeaderSize) {
        EXPECT_EQ(v, AuthVerdict::kBadMac) << "byte " << i << " bit " << bit;
      }
    }
  }
}

TEST_F(OdometryAuth, WrongKeyIsBadMac) {
  odo::OdometryKey other = test_key();
  other.bytes[31] ^= 1;
  odo::OdometryAuthenticator a(other);
  EXPECT_EQ(a.verify(kSignedGolden), AuthVerdict::kBadMac);
  EXPECT_EQ(a.count(AuthVerdict::kBadMac), 1u);
}

TEST_F(OdometryAuth, ReplayAndOlderCountersAreRejected) {
  odo::OdometryAuthenticator a(test_key());
  const Bytes first = signed_bytes(golden_message(), 100);
  ASSERT_EQ(a.verify(first), AuthVerdict::kOk);
  EXPECT_EQ(a.verify(first), AuthVerdict::kReplay);                            // the same datagram again
  EXPECT_EQ(a.verify(signed_bytes(golden_message(), 100)), AuthVerdict::kReplay);  // same counter
  EXPECT_EQ(a.verify(signed_bytes(golden_message(), 99)), AuthVerdict::kReplay);   // backwards
  EXPECT_EQ(a.verify(signed_bytes(golden_message(), 0)), AuthVerdict::kReplay);
  EXPECT_EQ(a.verify(signed_bytes(golden_message(), 101)), AuthVerdict::kOk);
  EXPECT_EQ(a.verify(first), AuthVerdict::kReplay);                            // an old one, later
  EXPECT_EQ(a.count(AuthVerdict::kReplay), 5u);
  EXPECT_EQ(a.last_counter(), 101u);
  // A forged counter (any authentic datagram with its counter raised) fails the tag, and does not
  // move the counter: the counter is read only once the tag matched.
  Bytes forged = signed_bytes(golden_message(), 102);
  forged[odo::kCounterOffset + 7] = 0x7f;
  EXPECT_EQ(a.verify(forged), AuthVerdict::kBadMac);
  EXPECT_EQ(a.last_counter(), 101u);
}

TEST_F(OdometryAuth, CounterDoesNotWrap) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  odo::OdometryAuthenticator a(test_key());
  ASSERT_EQ(a.verify(signed_bytes(golden_message(), kMax - 1)), AuthVerdict::kOk);
  ASSERT_EQ(a.verify(signed_bytes(golden_message(), kMax)), AuthVerdict::kOk);
  EXPECT_EQ(a.verify(signed_bytes(golden_message(), 0)), AuthVerdict::kReplay);  // wrapped
  EXPECT_EQ(a.verify(signed_bytes(golden_message(), 1)), AuthVerdict::kReplay);
  EXPECT_EQ(a.verify(signed_bytes(golden_message(), kMax)), AuthVerdict::kReplay);
  EXPECT_EQ(a.last_counter(), kMax);
}

TEST_F(OdometryAuth, TruncatedAndOversizedAreTyped) {
  odo::OdometryAuthenticator a(test_key());
  odo::OdometryMessage m;
  for (std::size_t n = 0; n < kSignedGolden.size(); ++n) {
    const std::span<const std::uint8_t> d(kSignedGolden.data(), n);
    EXPECT_EQ(a.verify(d), AuthVerdict::kTruncated) << n;
    EXPECT_EQ(odo::decode(d, m), odo::DecodeError::kTruncated) << n;
  }
  Bytes longer = kSignedGolden;
  longer.push_back(0);
  EXPECT_EQ(a.verify(longer), AuthVerdict::kMalformed);
  EXPECT_EQ(odo::decode(longer, m), odo::DecodeError::kBadLength);
  Bytes short_length = kSignedGolden;  // signed flag, but the length field says 172
  short_length[6] = 172;
  EXPECT_EQ(a.verify(short_length), AuthVerdict::kMalformed);
  Bytes garbage(odo::kSignedMessageSize, 0x55);
  EXPECT_EQ(a.verify(garbage), AuthVerdict::kMalformed);
  EXPECT_EQ(a.count(AuthVerdict::kTruncated), kSignedGolden.size());
  EXPECT_FALSE(a.has_counter());
  for (AuthVerdict v : {AuthVerdict::kOk, AuthVerdict::kUnsigned, AuthVerdict::kTruncated, AuthVerdict::kMalformed,
                        AuthVerdict::kBadMac, AuthVerdict::kReplay}) {
    EXPECT_STRNE(odo::to_string(v), "unknown");
  }
  EXPECT_STREQ(odo::to_string(AuthVerdict::kBadMac), "bad_mac");
}

TEST_F(OdometryAuth, VerifyDoesNotAllocate) {
  odo::OdometryAuthenticator a(test_key());
  std::vector<Bytes> stream;
  for (std::uint64_t c = 1; c <= 200; ++c) stream.push_back(signed_bytes(golden_message(), c));
  const Bytes bad = signed_bytes(golden_message(), 1, odo::OdometryKey{});
  IRBL_EXPECT_NO_HEAP_ALLOC({
    for (const Bytes& b : stream) (void)a.verify(b);
    (void)a.verify(bad);
    (void)a.verify(stream.front());
  });
  EXPECT_EQ(a.count(AuthVerdict::kOk), 200u);
  EXPECT_EQ(a.count(AuthVerdict::kBadMac), 1u);
  EXPECT_EQ(a.count(AuthVerdict::kReplay), 1u);
}
