#pragma once
// DroneCAN (UAVCAN v0) 29-bit CAN identifier layout (spec: lidar-and-can-protocols.md sec. B3,
// "CAN frame format"; bit positions as in pydronecan transport.py `prio<<24 | dtid<<8 | service<<7 | src`):
//   message:   bits 28-24 priority, 23-8 data type ID (16 bit), 7 = 0, 6-0 source node ID (1..127)
//   anonymous: bits 23-10 discriminator, 9-8 low 2 bits of the type ID, 7 = 0, 6-0 source = 0
//   service:   bits 23-16 service type ID (8 bit), 15 request_not_response, 14-8 destination, 7 = 1
#include <cstdint>

namespace irbl::dronecan {

inline constexpr std::uint8_t kMaxPriority = 31;  ///< 0 highest .. 31 lowest (B3)
inline constexpr std::uint8_t kMaxNodeId = 127;   ///< node IDs 1..127, 0 = anonymous (B3)

enum class TransferKind : std::uint8_t { kMessage = 0, kServiceRequest, kServiceResponse };

struct CanId {
  std::uint8_t priority = 16;
  TransferKind kind = TransferKind::kMessage;
  std::uint16_t data_type_id = 0;  ///< 16 bit for messages, 8 bit for services
  std::uint8_t source_node = 0;    ///< 0 = anonymous (messages only)
  std::uint8_t dest_node = 0;      ///< services only
  std::uint16_t discriminator = 0; ///< anonymous messages only (14 bit)

  friend bool operator==(const CanId&, const CanId&) = default;
};

enum class CanIdError : std::uint8_t { kOk = 0, kBadPriority, kBadNode, kBadTypeId };

/// Builds the 29-bit identifier; a field out of its range is refused, not truncated.
[[nodiscard]] CanIdError encode_can_id(const CanId& id, std::uint32_t& out);
/// Splits a 29-bit identifier (any 29-bit value is a valid layout).
[[nodiscard]] CanId decode_can_id(std::uint32_t id);

/// Identity of a transfer stream for reassembly and transfer-ID tracking: the identifier without
/// its priority bits (a node may change a message's priority; the stream stays the same).
constexpr std::uint32_t transfer_descriptor(std::uint32_t can_id) { return can_id & 0x00FF'FFFFU; }

}  // namespace irbl::dronecan
