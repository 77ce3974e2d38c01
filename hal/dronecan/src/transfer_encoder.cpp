#include "irbl/dronecan/transfer_encoder.hpp"

#include "irbl/dronecan/crc16.hpp"
#include "irbl/dronecan/tail_byte.hpp"

namespace irbl::dronecan {

// Frame layout: lidar-and-can-protocols.md sec. B3 (see transfer_encoder.hpp).
EncodeError encode_transfer(const TransferHeader& h, std::span<const std::uint8_t> payload,
                            std::span<hal::CanFrame> out, std::size_t& count) {
  std::uint32_t can_id = 0;
  if (encode_can_id(h.id, can_id) != CanIdError::kOk) return EncodeError::kBadId;
  if (payload.size() > kMaxTransferPayload) return EncodeError::kPayloadTooLong;
  const bool anonymous = h.id.kind == TransferKind::kMessage && h.id.source_node == 0;
  const std::size_t frames = frames_for_payload(payload.size());
  if (anonymous && frames > 1) return EncodeError::kPayloadTooLong;  // anonymous: single frame only
  if (out.size() < frames) return EncodeError::kOutputTooSmall;
  const auto tid = static_cast<std::uint8_t>(h.transfer_id & kTransferIdMask);

  if (frames == 1) {
    hal::CanFrame& f = out[0];
    f = hal::CanFrame{};
    f.id = can_id;
    for (std::size_t i = 0; i < payload.size(); ++i) f.data[i] = payload[i];
    f.data[payload.size()] = TailByte{true, true, false, tid}.encode();
    f.len = static_cast<std::uint8_t>(payload.size() + 1);
    count = 1;
    return EncodeError::kOk;
  }
  // Multi-frame: the byte stream is CRC (low, high) + payload, cut into 7-byte pieces.
  const std::uint16_t crc = transfer_crc(h.signature, payload);
  const std::size_t total = payload.size() + 2;
  auto stream_byte = [&](std::size_t k) -> std::uint8_t {
    if (k == 0) return static_cast<std::uint8_t>(crc & 0xFFU);
    if (k == 1) return static_cast<std::uint8_t>(crc >> 8);
    return payload[k - 2];
  };
  std::size_t k = 0;
  bool toggle = false;
  for (std::size_t fi = 0; fi < frames; ++fi) {
    hal::CanFrame& f = out[fi];
    f = hal::CanFrame{};
    f.id = can_id;
    std::size_t n = 0;
    while (n < kFramePayload && k < total) f.data[n++] = stream_byte(k++);
    f.data[n] = TailByte{fi == 0, fi + 1 == frames, toggle, tid}.encode();
    f.len = static_cast<std::uint8_t>(n + 1);
    toggle = !toggle;
  }
  count = frames;
  return EncodeError::kOk;
}

}  // namespace irbl::dronecan
