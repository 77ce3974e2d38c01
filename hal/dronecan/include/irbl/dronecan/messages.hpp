#pragma once
// Payload codecs of the DroneCAN messages the ESC bus uses. Pure functions on byte spans, no
// allocation. Facts: lidar-and-can-protocols.md sec. B1/B2 (types, IDs, signatures, fields) and
// "Serialization rules" (bit order, TAO); NodeStatus from its DSDL (below).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace irbl::dronecan {

// --- uavcan.equipment.esc.RawCommand (B1/B2) ---------------------------------------------------
inline constexpr std::uint16_t kRawCommandId = 1030;
inline constexpr std::uint64_t kRawCommandSignature = 0x217F5C87D7EC951DULL;
inline constexpr std::size_t kRawCommandMaxCmds = 20;        ///< int14[<=20]
inline constexpr std::int32_t kRawCommandMin = -8192;        ///< int14 range
inline constexpr std::int32_t kRawCommandMax = 8191;
inline constexpr std::size_t kRawCommandMaxSize = 36;        ///< 5-bit length + 20 x 14 bits
inline constexpr unsigned kRawCommandBits = 14;
inline constexpr unsigned kRawCommandLengthBits = 5;         ///< ceil(log2(20 + 1)), without TAO

struct RawCommand {
  std::uint8_t count = 0;
  std::array<std::int16_t, kRawCommandMaxCmds> cmd{};
};

// --- uavcan.equipment.esc.Status (B1/B2) -------------------------------------------------------
inline constexpr std::uint16_t kEscStatusId = 1034;
inline constexpr std::uint64_t kEscStatusSignature = 0xA9AF28AEA2FBB254ULL;
inline constexpr std::size_t kEscStatusSize = 14;            ///< 110 bits + 2 pad

struct EscStatus {
  std::uint32_t error_count = 0;
  float voltage = 0;       ///< V
  float current = 0;       ///< A, may be negative
  float temperature = 0;   ///< K
  std::int32_t rpm = 0;    ///< int18
  std::uint8_t power_rating_pct = 0;  ///< uint7, 0..127
  std::uint8_t esc_index = 0;         ///< uint5, matches RawCommand.cmd[] index
};

// --- uavcan.protocol.NodeStatus ----------------------------------------------------------------
// DSDL uavcan/protocol/341.NodeStatus.uavcan (default ID 341, signature 0x0F0868D0C1A7C6F1, 56 bits:
// uint32 uptime_sec, uint2 health, uint3 mode, uint3 sub_mode, uint16 vendor_specific_status_code;
// publication period 2..1000 ms, offline after 3000 ms), as quoted in jdefrance7/SeniorDesignProject
// Arduino/libraries/formatting/Node_Status.h. Not in the project's spec sheet: see the tests.
inline constexpr std::uint16_t kNodeStatusId = 341;
inline constexpr std::uint64_t kNodeStatusSignature = 0x0F0868D0C1A7C6F1ULL;
inline constexpr std::size_t kNodeStatusSize = 7;
inline constexpr std::int64_t kNodeStatusOfflineTimeoutNs = 3'000'000'000;

enum class NodeHealth : std::uint8_t { kOk = 0, kWarning = 1, kError = 2, kCritical = 3 };
enum class NodeMode : std::uint8_t { kOperational = 0, kInitialization = 1, kMaintenance = 2, kSoftwareUpdate = 3, kOffline = 7 };

struct NodeStatus {
  std::uint32_t uptime_sec = 0;
  NodeHealth health = NodeHealth::kOk;
  NodeMode mode = NodeMode::kOperational;
  std::uint8_t sub_mode = 0;  ///< uint3
  std::uint16_t vendor_specific_status_code = 0;
};

enum class CodecError : std::uint8_t {
  kOk = 0,
  kBufferTooSmall,  ///< output span cannot hold the encoding
  kValueOutOfRange, ///< a field does not fit its DSDL width (refused, never truncated)
  kTooShort,        ///< payload shorter than the type's fixed size
  kTooLong,         ///< payload longer than the type allows
  kBadArrayLength,  ///< explicit array length field > capacity
};
const char* to_string(CodecError e);

/// RawCommand payload. `tail_array_optimisation` = true on classic CAN (the length field is omitted
/// and the receiver infers the count from the payload length), false on CAN FD (B, TAO).
[[nodiscard]] CodecError encode_raw_command(const RawCommand& m, std::span<std::uint8_t> out, std::size_t& size,
                                            bool tail_array_optimisation = true);
[[nodiscard]] CodecError decode_raw_command(std::span<const std::uint8_t> payload, RawCommand& m,
                                            bool tail_array_optimisation = true);

[[nodiscard]] CodecError encode_esc_status(const EscStatus& m, std::span<std::uint8_t> out, std::size_t& size);
[[nodiscard]] CodecError decode_esc_status(std::span<const std::uint8_t> payload, EscStatus& m);

[[nodiscard]] CodecError encode_node_status(const NodeStatus& m, std::span<std::uint8_t> out, std::size_t& size);
[[nodiscard]] CodecError decode_node_status(std::span<const std::uint8_t> payload, NodeStatus& m);

/// Normalised throttle 0..1 -> RawCommand value 0..8191 (the mixer's convention,
/// core/include/irbl/control/mixer.hpp); NaN and negatives give 0 (stop), > 1 gives 8191.
[[nodiscard]] std::int16_t throttle_to_raw(float throttle);

}  // namespace irbl::dronecan
