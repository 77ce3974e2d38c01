#include "irbl/dronecan/can_id.hpp"

namespace irbl::dronecan {

// Layout: lidar-and-can-protocols.md sec. B3 (see can_id.hpp).
CanIdError encode_can_id(const CanId& id, std::uint32_t& out) {
  if (id.priority > kMaxPriority) return CanIdError::kBadPriority;
  const std::uint32_t prio = static_cast<std::uint32_t>(id.priority) << 24;
  if (id.kind == TransferKind::kMessage) {
    if (id.source_node == 0) {  // anonymous: 14-bit discriminator + low 2 bits of the type ID
      if (id.data_type_id > 3U) return CanIdError::kBadTypeId;
      if (id.discriminator > 0x3FFFU) return CanIdError::kBadTypeId;
      out = prio | (static_cast<std::uint32_t>(id.discriminator) << 10) | (static_cast<std::uint32_t>(id.data_type_id) << 8);
      return CanIdError::kOk;
    }
    if (id.source_node > kMaxNodeId) return CanIdError::kBadNode;
    out = prio | (static_cast<std::uint32_t>(id.data_type_id) << 8) | id.source_node;
    return CanIdError::kOk;
  }
  if (id.data_type_id > 0xFFU) return CanIdError::kBadTypeId;
  if (id.source_node == 0 || id.source_node > kMaxNodeId || id.dest_node == 0 || id.dest_node > kMaxNodeId)
    return CanIdError::kBadNode;
  const std::uint32_t req = id.kind == TransferKind::kServiceRequest ? 1U : 0U;
  out = prio | (static_cast<std::uint32_t>(id.data_type_id) << 16) | (req << 15) |
        (static_cast<std::uint32_t>(id.dest_node) << 8) | 0x80U | id.source_node;
  return CanIdError::kOk;
}

CanId decode_can_id(std::uint32_t raw) {
  CanId id;
  id.priority = static_cast<std::uint8_t>((raw >> 24) & 0x1FU);
  id.source_node = static_cast<std::uint8_t>(raw & 0x7FU);
  if ((raw & 0x80U) == 0) {
    id.kind = TransferKind::kMessage;
    if (id.source_node == 0) {
      id.data_type_id = static_cast<std::uint16_t>((raw >> 8) & 0x3U);
      id.discriminator = static_cast<std::uint16_t>((raw >> 10) & 0x3FFFU);
    } else {
      id.data_type_id = static_cast<std::uint16_t>((raw >> 8) & 0xFFFFU);
    }
    return id;
  }
  id.kind = ((raw >> 15) & 1U) != 0 ? TransferKind::kServiceRequest : TransferKind::kServiceResponse;
  id.data_type_id = static_cast<std::uint16_t>((raw >> 16) & 0xFFU);
  id.dest_node = static_cast<std::uint8_t>((raw >> 8) & 0x7FU);
  return id;
}

}  // namespace irbl::dronecan
