#pragma once
// Tail byte, the last data byte of every DroneCAN frame (spec: lidar-and-can-protocols.md sec. B3):
// bit 7 start_of_transfer, bit 6 end_of_transfer, bit 5 toggle, bits 4-0 transfer ID (0..31, one
// counter per transfer descriptor, wrapping). Single frame: SOT = EOT = 1, toggle 0. Multi-frame:
// toggle 0 on the first frame, then alternating.
#include <cstdint>

namespace irbl::dronecan {

inline constexpr std::uint8_t kTransferIdMask = 0x1F;
inline constexpr std::uint8_t kTransferIdCount = 32;

struct TailByte {
  bool start = false;
  bool end = false;
  bool toggle = false;
  std::uint8_t transfer_id = 0;

  [[nodiscard]] constexpr std::uint8_t encode() const {
    return static_cast<std::uint8_t>((start ? 0x80U : 0U) | (end ? 0x40U : 0U) | (toggle ? 0x20U : 0U) |
                                     (transfer_id & kTransferIdMask));
  }
  [[nodiscard]] static constexpr TailByte decode(std::uint8_t b) {
    return TailByte{(b & 0x80U) != 0, (b & 0x40U) != 0, (b & 0x20U) != 0,
                    static_cast<std::uint8_t>(b & kTransferIdMask)};
  }
};

/// Transfer IDs wrap modulo 32: how far `to` is ahead of `from` (0..31).
constexpr std::uint8_t transfer_id_distance(std::uint8_t from, std::uint8_t to) {
  return static_cast<std::uint8_t>((to - from) & kTransferIdMask);
}
constexpr std::uint8_t next_transfer_id(std::uint8_t tid) {
  return static_cast<std::uint8_t>((tid + 1U) & kTransferIdMask);
}

}  // namespace irbl::dronecan
