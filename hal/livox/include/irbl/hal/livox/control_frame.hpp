#pragma once
// MID-360 control command frame (fact sheet A2c): 24-byte header with CRC-16/CCITT-FALSE over
// bytes 0..17 and CRC-32 over the data (0 when there is no data). Encoder and parser, pure.
// Also the key/value body of cmd 0x0100 (parameter configuration) used by the control client.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/hal/livox/protocol.hpp"

namespace irbl::hal::livox {

struct CommandFrame {
  std::uint32_t seq = 0;
  std::uint16_t cmd_id = 0;
  std::uint8_t cmd_type = kCmdTypeReq;
  std::uint8_t sender = kSenderHost;
  std::span<const std::uint8_t> data;  ///< view into the parsed buffer
};

enum class CommandStatus : std::uint8_t { kOk = 0, kBadLength, kBadSof, kBadVersion, kBadHeaderCrc, kBadDataCrc };
const char* to_string(CommandStatus s);

/// Returns the frame size written, 0 when `out` is too small or the frame would exceed 1400 B.
std::size_t encode_command(const CommandFrame& f, std::span<std::uint8_t> out);
[[nodiscard]] CommandStatus parse_command(std::span<const std::uint8_t> bytes, CommandFrame& out);

/// Builds a cmd 0x0100 body: key_num u16, rsvd u16, then {key u16, length u16, value} items
/// (Livox-SDK2 LivoxLidarKeyValueParam; see protocol.hpp on where the keys come from).
class KeyValueWriter {
 public:
  explicit KeyValueWriter(std::span<std::uint8_t> buf) : buf_(buf) {}
  bool add(std::uint16_t key, std::span<const std::uint8_t> value);
  /// Host address/port item of keys 0x0006/0x0007: ip[4], host_port u16, lidar_port u16.
  bool add_host_ip(std::uint16_t key, const std::uint8_t ip[4], std::uint16_t host_port, std::uint16_t lidar_port);
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return buf_.first(used_); }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  std::span<std::uint8_t> buf_;
  std::size_t used_ = 4;
  std::uint16_t count_ = 0;
  bool ok_ = true;
};

}  // namespace irbl::hal::livox
