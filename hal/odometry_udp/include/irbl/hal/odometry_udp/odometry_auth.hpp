#pragma once
// Authentication of the external odometry message, after MAVLink 2 message signing: a signed
// datagram (odometry_message.hpp: flag bit 1, 196 bytes) carries a 64-bit counter that must rise
// strictly from one accepted message to the next (a replay or an older message is refused) and a
// tag, HMAC-SHA256 (libsodium crypto_auth_hmacsha256) under a 32-byte shared key of bytes 0..179.
// The tag is the first 16 bytes of the HMAC (truncation as RFC 2104 section 5 allows, RFC 4231
// test case 5): a forger has a 2^-128 chance per try, and at most one try per datagram.
// libsodium neither allocates nor locks here, so verify() runs on the receive path. No OS headers.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/hal/odometry_udp/odometry_message.hpp"

namespace irbl::hal::odometry_udp {

inline constexpr std::size_t kKeySize = 32;

/// The shared key. Wiped when destroyed.
struct OdometryKey {
  std::array<std::uint8_t, kKeySize> bytes{};
  OdometryKey() = default;
  OdometryKey(const OdometryKey&) = default;
  OdometryKey& operator=(const OdometryKey&) = default;
  ~OdometryKey();
};

using Tag = std::array<std::uint8_t, kTagSize>;

/// libsodium's one-time setup (idempotent, thread-safe). False when it fails; call it at init.
bool auth_init();
/// Full HMAC-SHA256 with a key of any length (the RFC 4231 vectors use 4 to 131 bytes).
void hmac_sha256(std::span<const std::uint8_t> key, std::span<const std::uint8_t> data,
                 std::span<std::uint8_t, 32> out);
/// The message's tag: HMAC-SHA256 of `data` under `key`, first kTagSize bytes.
Tag compute_tag(const OdometryKey& key, std::span<const std::uint8_t> data);
/// Writes the tag of an unsealed signed datagram (encode_unsealed) into its last 16 bytes.
void seal(const OdometryKey& key, std::span<std::uint8_t, kSignedMessageSize> datagram);
/// encode_unsealed + seal.
void encode_signed(const OdometryMessage& m, std::uint64_t counter, const OdometryKey& key,
                   std::span<std::uint8_t, kSignedMessageSize> out);

/// Why a datagram was refused when a key is configured.
enum class AuthVerdict : std::uint8_t {
  kOk = 0,
  kUnsigned,   ///< no signed flag: an unsigned message (or not one of ours at all)
  kTruncated,  ///< shorter than the header, or flagged signed and shorter than 196 bytes
  kMalformed,  ///< bad magic or version, or flagged signed with another length
  kBadMac,     ///< the tag does not match (wrong key, or any byte changed)
  kReplay,     ///< authentic, but its counter is not above the last accepted one
  kCount
};
const char* to_string(AuthVerdict v);  ///< "ok", "unsigned", "truncated", "malformed", "bad_mac", "replay"

/// Checks each datagram's tag and counter; counts every verdict. A datagram with kOk still goes
/// through decode() and the stream checks.
class OdometryAuthenticator {
 public:
  explicit OdometryAuthenticator(const OdometryKey& key) : key_(key) {}

  AuthVerdict verify(std::span<const std::uint8_t> datagram);

  [[nodiscard]] std::uint64_t count(AuthVerdict v) const { return counts_[static_cast<std::size_t>(v)]; }
  [[nodiscard]] std::uint64_t rejected() const;
  [[nodiscard]] bool has_counter() const { return have_counter_; }
  [[nodiscard]] std::uint64_t last_counter() const { return last_counter_; }

 private:
  AuthVerdict record(AuthVerdict v) {
    ++counts_[static_cast<std::size_t>(v)];
    return v;
  }

  OdometryKey key_;
  std::uint64_t last_counter_ = 0;
  bool have_counter_ = false;
  std::array<std::uint64_t, static_cast<std::size_t>(AuthVerdict::kCount)> counts_{};
};

}  // namespace irbl::hal::odometry_udp
