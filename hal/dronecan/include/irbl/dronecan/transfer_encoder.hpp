#pragma once
// Splits one transfer's payload into classic CAN frames (spec: lidar-and-can-protocols.md sec. B3):
// up to 7 bytes -> one frame (SOT = EOT = 1, toggle 0); longer -> the first frame starts with the
// 2-byte transfer CRC (low byte first), every frame but the last carries 7 payload bytes, toggle
// 0 on the first frame and alternating; each frame ends with its tail byte.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/dronecan/can_id.hpp"
#include "irbl/hal/can_frame.hpp"

namespace irbl::dronecan {

inline constexpr std::size_t kFramePayload = 7;  ///< classic CAN: 8 bytes minus the tail byte (B3)
/// Largest transfer payload this codec handles (RawCommand without TAO: 36 bytes; B1/B2).
inline constexpr std::size_t kMaxTransferPayload = 64;

/// Frames a payload of `size` bytes takes.
constexpr std::size_t frames_for_payload(std::size_t size) {
  return size <= kFramePayload ? 1 : (size + 2 + kFramePayload - 1) / kFramePayload;
}
inline constexpr std::size_t kMaxTransferFrames = frames_for_payload(kMaxTransferPayload);

enum class EncodeError : std::uint8_t { kOk = 0, kBadId, kPayloadTooLong, kOutputTooSmall };

struct TransferHeader {
  CanId id;
  std::uint8_t transfer_id = 0;  ///< 0..31
  std::uint64_t signature = 0;   ///< data type signature (CRC seed, multi-frame only)
};

/// Writes the frames into `out` (stamps 0, extended flag set); `count` = frames written.
[[nodiscard]] EncodeError encode_transfer(const TransferHeader& h, std::span<const std::uint8_t> payload,
                                          std::span<hal::CanFrame> out, std::size_t& count);

}  // namespace irbl::dronecan
