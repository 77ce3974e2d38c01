#include "irbl/hal/odometry_udp/odometry_auth.hpp"

#include <sodium.h>

namespace irbl::hal::odometry_udp {
namespace {

std::uint64_t le64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace

OdometryKey::~OdometryKey() { sodium_memzero(bytes.data(), bytes.size()); }

bool auth_init() { return sodium_init() >= 0; }

void hmac_sha256(std::span<const std::uint8_t> key, std::span<const std::uint8_t> data,
                 std::span<std::uint8_t, 32> out) {
  static_assert(crypto_auth_hmacsha256_BYTES == 32);
  crypto_auth_hmacsha256_state st;
  crypto_auth_hmacsha256_init(&st, key.data(), key.size());
  crypto_auth_hmacsha256_update(&st, data.data(), data.size());
  crypto_auth_hmacsha256_final(&st, out.data());
  sodium_memzero(&st, sizeof st);
}

Tag compute_tag(const OdometryKey& key, std::span<const std::uint8_t> data) {
  static_assert(kKeySize == crypto_auth_hmacsha256_KEYBYTES);
  std::array<std::uint8_t, crypto_auth_hmacsha256_BYTES> full{};
  crypto_auth_hmacsha256(full.data(), data.data(), data.size(), key.bytes.data());
  Tag t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = full[i];
  return t;
}

void seal(const OdometryKey& key, std::span<std::uint8_t, kSignedMessageSize> datagram) {
  const Tag t = compute_tag(key, std::span<const std::uint8_t>(datagram.data(), kTagOffset));
  for (std::size_t i = 0; i < kTagSize; ++i) datagram[kTagOffset + i] = t[i];
}

void encode_signed(const OdometryMessage& m, std::uint64_t counter, const OdometryKey& key,
                   std::span<std::uint8_t, kSignedMessageSize> out) {
  encode_unsealed(m, counter, out);
  seal(key, out);
}

std::uint64_t OdometryAuthenticator::rejected() const {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) n += counts_[i];
  return n;
}

AuthVerdict OdometryAuthenticator::verify(std::span<const std::uint8_t> d) {
  if (d.size() < kHeaderSize) return record(AuthVerdict::kTruncated);
  const std::uint32_t magic = static_cast<std::uint32_t>(d[0]) | static_cast<std::uint32_t>(d[1]) << 8 |
                              static_cast<std::uint32_t>(d[2]) << 16 | static_cast<std::uint32_t>(d[3]) << 24;
  if (magic != kMagic || d[4] != kVersion) return record(AuthVerdict::kMalformed);
  if ((d[5] & kFlagSigned) == 0) return record(AuthVerdict::kUnsigned);
  const std::size_t length = static_cast<std::size_t>(d[6]) | static_cast<std::size_t>(d[7]) << 8;
  if (length != kSignedMessageSize) return record(AuthVerdict::kMalformed);
  if (d.size() < kSignedMessageSize) return record(AuthVerdict::kTruncated);
  if (d.size() > kSignedMessageSize) return record(AuthVerdict::kMalformed);
  const Tag t = compute_tag(key_, d.first(kTagOffset));
  // Constant time: the comparison must not tell a forger how many leading bytes were right.
  if (sodium_memcmp(t.data(), d.data() + kTagOffset, kTagSize) != 0) return record(AuthVerdict::kBadMac);
  // Read only once authentic. Strictly increasing, no wrap: after 2^64 - 1 nothing more is taken.
  const std::uint64_t counter = le64(d.data() + kCounterOffset);
  if (have_counter_ && counter <= last_counter_) return record(AuthVerdict::kReplay);
  last_counter_ = counter;
  have_counter_ = true;
  return record(AuthVerdict::kOk);
}

}  // namespace irbl::hal::odometry_udp
