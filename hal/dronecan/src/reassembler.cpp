#include "irbl/dronecan/reassembler.hpp"

#include "irbl/dronecan/crc16.hpp"
#include "irbl/dronecan/tail_byte.hpp"

namespace irbl::dronecan {

const char* to_string(RxResult r) {
  switch (r) {
    case RxResult::kComplete: return "complete";
    case RxResult::kInProgress: return "in progress";
    case RxResult::kNotExtended: return "not a 29-bit frame";
    case RxResult::kRemoteOrError: return "remote or error frame";
    case RxResult::kEmptyFrame: return "empty frame";
    case RxResult::kUnknownType: return "unknown data type";
    case RxResult::kAnonymousMultiFrame: return "anonymous multi-frame";
    case RxResult::kMissedStart: return "missed start of transfer";
    case RxResult::kWrongTransferId: return "wrong transfer ID";
    case RxResult::kBadToggle: return "bad toggle";
    case RxResult::kWrongLength: return "wrong frame length";
    case RxResult::kTooLong: return "transfer too long";
    case RxResult::kBadCrc: return "bad transfer CRC";
    case RxResult::kDuplicate: return "duplicate transfer";
    case RxResult::kStaleTransferId: return "stale transfer ID";
    case RxResult::kTimedOut: return "transfer timed out";
    case RxResult::kNoFreeSlot: return "no free slot";
    case RxResult::kCount: break;
  }
  return "?";
}

bool Reassembler::accept_type(const AcceptedType& t) {
  if (type_count_ >= kMaxTypes || t.max_payload > kMaxTransferPayload) return false;
  types_[type_count_++] = t;
  return true;
}

const AcceptedType* Reassembler::find_type(TransferKind kind, std::uint16_t dtid) const {
  for (std::size_t i = 0; i < type_count_; ++i)
    if (types_[i].kind == kind && types_[i].data_type_id == dtid) return &types_[i];
  return nullptr;
}

Reassembler::Slot* Reassembler::find_or_take_slot(std::uint32_t descriptor, std::int64_t now_ns) {
  Slot* free_slot = nullptr;
  Slot* oldest = nullptr;
  for (Slot& s : slots_) {
    if (s.used && s.descriptor == descriptor) return &s;
    if (!s.used && free_slot == nullptr) free_slot = &s;
    if (s.used && (oldest == nullptr || s.last_ns < oldest->last_ns)) oldest = &s;
  }
  Slot* take = free_slot;
  if (take == nullptr && oldest != nullptr && now_ns - oldest->last_ns > cfg_.transfer_timeout_ns) {
    if (oldest->in_progress) ++partial_dropped_timeout_;  // a silent stream's slot is reused
    take = oldest;
  }
  if (take == nullptr) return nullptr;
  *take = Slot{};
  take->used = true;
  take->descriptor = descriptor;
  take->last_ns = now_ns;
  return take;
}

void Reassembler::purge(std::int64_t now_ns) {
  for (Slot& s : slots_) {
    if (!s.used || now_ns - s.last_ns <= cfg_.transfer_timeout_ns) continue;
    if (s.in_progress) ++partial_dropped_timeout_;
    s = Slot{};
  }
}

RxResult Reassembler::complete(Slot& s, const CanId& id, std::int64_t now_ns) {
  s.in_progress = false;
  s.have_last_tid = true;
  s.last_tid = s.tid;
  s.last_ns = now_ns;
  done_ = RxTransfer{id, s.tid, s.start_stamp_ns, std::span<const std::uint8_t>(s.buf.data(), s.len)};
  return count_and_return(RxResult::kComplete);
}

RxResult Reassembler::accept(const hal::CanFrame& frame, std::int64_t now_ns) {
  // DroneCAN uses 29-bit data frames only (B3).
  if (!frame.extended()) return count_and_return(RxResult::kNotExtended);
  if (frame.remote() || frame.error()) return count_and_return(RxResult::kRemoteOrError);
  if (frame.len == 0) return count_and_return(RxResult::kEmptyFrame);
  if (frame.len > 8) return count_and_return(RxResult::kWrongLength);
  const CanId id = decode_can_id(frame.id);
  const AcceptedType* type = find_type(id.kind, id.data_type_id);
  if (type == nullptr) return count_and_return(RxResult::kUnknownType);

  const TailByte tb = TailByte::decode(frame.data[frame.len - 1U]);
  const std::size_t n = frame.len - 1U;  // payload bytes in this frame

  // Anonymous transfers are single-frame only (B3); no transfer-ID tracking (no node identity).
  if (id.kind == TransferKind::kMessage && id.source_node == 0) {
    if (!(tb.start && tb.end)) return count_and_return(RxResult::kAnonymousMultiFrame);
    if (tb.toggle) return count_and_return(RxResult::kBadToggle);
    if (n > type->max_payload) return count_and_return(RxResult::kTooLong);
    for (std::size_t i = 0; i < n; ++i) anon_buf_[i] = frame.data[i];
    done_ = RxTransfer{id, tb.transfer_id, frame.stamp_ns, std::span<const std::uint8_t>(anon_buf_.data(), n)};
    return count_and_return(RxResult::kComplete);
  }

  Slot* sp = find_or_take_slot(transfer_descriptor(frame.id), now_ns);
  if (sp == nullptr) return count_and_return(RxResult::kNoFreeSlot);
  Slot& s = *sp;

  // Silence longer than the transfer timeout: the partial transfer is stale, the TID history too.
  bool stale_partial = false;
  if (now_ns - s.last_ns > cfg_.transfer_timeout_ns) {
    if (s.in_progress) {
      stale_partial = true;
      ++partial_dropped_timeout_;
    }
    s.in_progress = false;
    s.have_last_tid = false;
  }

  if (tb.start) {
    if (s.in_progress) {  // a new start abandons the unfinished transfer
      s.in_progress = false;
      ++partial_dropped_restart_;
    }
    if (s.have_last_tid) {
      const std::uint8_t d = transfer_id_distance(s.last_tid, tb.transfer_id);
      if (d == 0) return count_and_return(RxResult::kDuplicate);
      if (d >= kTransferIdCount / 2) return count_and_return(RxResult::kStaleTransferId);
    }
    if (tb.toggle) return count_and_return(RxResult::kBadToggle);  // first frame: toggle 0
    s.tid = tb.transfer_id;
    s.start_stamp_ns = frame.stamp_ns;
    if (tb.end) {  // single frame
      if (n > type->max_payload) return count_and_return(RxResult::kTooLong);
      for (std::size_t i = 0; i < n; ++i) s.buf[i] = frame.data[i];
      s.len = n;
      return complete(s, id, now_ns);
    }
    // First of several: 8 bytes, CRC low byte first, then 5 payload bytes (B3).
    if (frame.len != 8) return count_and_return(RxResult::kWrongLength);
    if (n - 2 > type->max_payload) return count_and_return(RxResult::kTooLong);
    s.crc_expected = static_cast<std::uint16_t>(frame.data[0] | (frame.data[1] << 8));
    for (std::size_t i = 2; i < n; ++i) s.buf[i - 2] = frame.data[i];
    s.len = n - 2;
    s.in_progress = true;
    s.toggle = true;
    s.last_ns = now_ns;
    return count_and_return(RxResult::kInProgress);
  }

  // Continuation frame.
  if (stale_partial) return count_and_return(RxResult::kTimedOut);
  if (!s.in_progress) return count_and_return(RxResult::kMissedStart);
  auto abort_with = [&](RxResult r) {
    s.in_progress = false;
    ++partial_dropped_error_;
    return count_and_return(r);
  };
  if (tb.transfer_id != s.tid) return abort_with(RxResult::kWrongTransferId);
  if (tb.toggle != s.toggle) return abort_with(RxResult::kBadToggle);
  if (!tb.end && frame.len != 8) return abort_with(RxResult::kWrongLength);
  if (s.len + n > type->max_payload) return abort_with(RxResult::kTooLong);
  for (std::size_t i = 0; i < n; ++i) s.buf[s.len + i] = frame.data[i];
  s.len += n;
  s.toggle = !s.toggle;
  s.last_ns = now_ns;
  if (!tb.end) return count_and_return(RxResult::kInProgress);
  const std::uint16_t crc = transfer_crc(type->signature, std::span<const std::uint8_t>(s.buf.data(), s.len));
  if (crc != s.crc_expected) return abort_with(RxResult::kBadCrc);
  return complete(s, id, now_ns);
}

std::uint64_t Reassembler::rejected_total() const {
  std::uint64_t t = 0;
  for (std::size_t i = static_cast<std::size_t>(RxResult::kNotExtended); i < counters_.size(); ++i) t += counters_[i];
  return t;
}

std::size_t Reassembler::slots_in_use() const {
  std::size_t n = 0;
  for (const Slot& s : slots_) n += s.used ? 1U : 0U;
  return n;
}

}  // namespace irbl::dronecan
