#pragma once
// One classic CAN 2.0 frame as the HAL hands it around (SocketCAN backend, candump logs, the
// DroneCAN codec). Plain value type, no OS headers: the Linux backend converts to struct can_frame.
#include <array>
#include <cstdint>

namespace irbl::hal {

struct CanFrame {
  static constexpr std::uint8_t kExtended = 0x1;  ///< 29-bit identifier (CAN 2.0B)
  static constexpr std::uint8_t kRemote = 0x2;    ///< remote transmission request
  static constexpr std::uint8_t kError = 0x4;     ///< error frame reported by the controller/driver
  static constexpr std::uint32_t kMaxExtendedId = 0x1FFF'FFFF;
  static constexpr std::uint32_t kMaxStandardId = 0x7FF;

  std::int64_t stamp_ns = 0;  ///< receive time (CLOCK_MONOTONIC domain), 0 when unknown
  std::uint32_t id = 0;       ///< identifier without flag bits
  std::uint8_t flags = kExtended;
  std::uint8_t len = 0;       ///< 0..8 data bytes
  std::array<std::uint8_t, 8> data{};

  [[nodiscard]] bool extended() const { return (flags & kExtended) != 0; }
  [[nodiscard]] bool remote() const { return (flags & kRemote) != 0; }
  [[nodiscard]] bool error() const { return (flags & kError) != 0; }
  /// Same identifier, flags and bytes (the time stamp is not part of a frame's identity).
  [[nodiscard]] bool same_frame(const CanFrame& o) const {
    if (id != o.id || flags != o.flags || len != o.len) return false;
    for (std::uint8_t i = 0; i < len && i < 8; ++i)
      if (data[i] != o.data[i]) return false;
    return true;
  }
};

}  // namespace irbl::hal
