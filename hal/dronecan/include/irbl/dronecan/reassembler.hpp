#pragma once
// Receive side of DroneCAN transfers (spec: lidar-and-can-protocols.md sec. B3): frames in,
// complete transfers out. Fixed slots, one per transfer descriptor (CAN ID without priority), no
// allocation. Every rejected frame gets a typed reason and is counted.
//
// Rules (ours, from B3 where it speaks):
// - only 29-bit data frames; the tail byte must be present;
// - a transfer's frames carry the same transfer ID; toggle 0 on the first, then alternating;
// - every frame but the last of a multi-frame transfer carries 8 bytes (7 payload + tail);
// - a multi-frame transfer must match its CRC (seeded with the type signature) and must not exceed
//   the type's maximum payload; anonymous transfers are single-frame only;
// - a transfer is stale when its frames stop for longer than `transfer_timeout_ns` (the partial
//   transfer is dropped and counted when it is noticed); a new transfer whose transfer ID equals
//   the last completed one within that time is a duplicate; one whose ID is "behind" the last
//   completed one (distance 16..31 mod 32) within that time is a stale transfer ID. After the
//   timeout any transfer ID is accepted (a node that restarted counts from 0 again).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/dronecan/can_id.hpp"
#include "irbl/dronecan/transfer_encoder.hpp"
#include "irbl/hal/can_frame.hpp"

namespace irbl::dronecan {

enum class RxResult : std::uint8_t {
  kComplete = 0,       ///< a transfer is ready (Reassembler::transfer())
  kInProgress,         ///< frame accepted, transfer not finished
  kNotExtended,        ///< 11-bit frame: not DroneCAN
  kRemoteOrError,      ///< RTR or error frame
  kEmptyFrame,         ///< no tail byte
  kUnknownType,        ///< data type not in the accepted list (ignored, counted)
  kAnonymousMultiFrame,
  kMissedStart,        ///< continuation frame without a transfer in progress
  kWrongTransferId,    ///< continuation frame of another transfer ID
  kBadToggle,
  kWrongLength,        ///< non-final frame not 8 bytes, or single-frame toggle set
  kTooLong,            ///< transfer exceeds the type's maximum payload
  kBadCrc,
  kDuplicate,          ///< transfer ID equal to the last completed one, within the timeout
  kStaleTransferId,    ///< transfer ID behind the last completed one, within the timeout
  kTimedOut,           ///< a partial transfer went silent; dropped (counted once, on this frame)
  kNoFreeSlot,
  kCount
};
const char* to_string(RxResult r);

/// One data type the receiver accepts.
struct AcceptedType {
  TransferKind kind = TransferKind::kMessage;
  std::uint16_t data_type_id = 0;
  std::uint64_t signature = 0;
  std::size_t max_payload = 0;  ///< <= kMaxTransferPayload
};

struct RxTransfer {
  CanId id;
  std::uint8_t transfer_id = 0;
  std::int64_t stamp_ns = 0;               ///< first frame's stamp
  std::span<const std::uint8_t> payload;   ///< valid until the next accept()
};

struct ReassemblerConfig {
  std::int64_t transfer_timeout_ns = 2'000'000'000;  ///< a transfer's frames must follow within this
};

class Reassembler {
 public:
  static constexpr std::size_t kSlots = 24;
  static constexpr std::size_t kMaxTypes = 8;

  explicit Reassembler(const ReassemblerConfig& cfg = {}) : cfg_(cfg) {}

  /// Registers an accepted type; false when full or max_payload too large.
  bool accept_type(const AcceptedType& t);
  /// Feeds one frame received at `now_ns` (the frame's own stamp is only copied into the result).
  RxResult accept(const hal::CanFrame& frame, std::int64_t now_ns);
  /// The transfer completed by the last accept() that returned kComplete.
  [[nodiscard]] const RxTransfer& transfer() const { return done_; }

  [[nodiscard]] std::uint64_t count(RxResult r) const { return counters_[static_cast<std::size_t>(r)]; }
  [[nodiscard]] std::uint64_t rejected_total() const;
  [[nodiscard]] std::size_t slots_in_use() const;
  /// Unfinished transfers dropped: went silent past the timeout / restarted by a new start frame /
  /// aborted by a bad continuation frame (toggle, transfer ID, length, CRC).
  [[nodiscard]] std::uint64_t partial_dropped_timeout() const { return partial_dropped_timeout_; }
  [[nodiscard]] std::uint64_t partial_dropped_restart() const { return partial_dropped_restart_; }
  [[nodiscard]] std::uint64_t partial_dropped_error() const { return partial_dropped_error_; }
  /// Frees the slots of streams silent for longer than the transfer timeout.
  void purge(std::int64_t now_ns);

 private:
  struct Slot {
    bool used = false;
    std::uint32_t descriptor = 0;
    std::int64_t last_ns = 0;        ///< last accepted frame of this stream
    bool have_last_tid = false;      ///< a transfer completed (for duplicate detection)
    std::uint8_t last_tid = 0;
    bool in_progress = false;
    std::uint8_t tid = 0;
    bool toggle = false;             ///< expected on the next frame
    std::uint16_t crc_expected = 0;
    std::int64_t start_stamp_ns = 0;
    std::size_t len = 0;
    std::array<std::uint8_t, kMaxTransferPayload> buf{};
  };

  RxResult count_and_return(RxResult r) {
    ++counters_[static_cast<std::size_t>(r)];
    return r;
  }
  const AcceptedType* find_type(TransferKind kind, std::uint16_t dtid) const;
  Slot* find_or_take_slot(std::uint32_t descriptor, std::int64_t now_ns);
  RxResult complete(Slot& s, const CanId& id, std::int64_t now_ns);

  ReassemblerConfig cfg_;
  std::array<AcceptedType, kMaxTypes> types_{};
  std::size_t type_count_ = 0;
  std::array<Slot, kSlots> slots_{};
  std::array<std::uint64_t, static_cast<std::size_t>(RxResult::kCount)> counters_{};
  RxTransfer done_{};
  std::array<std::uint8_t, kMaxTransferPayload> anon_buf_{};
  std::uint64_t partial_dropped_timeout_ = 0, partial_dropped_restart_ = 0, partial_dropped_error_ = 0;
};

}  // namespace irbl::dronecan
