// RapidCheck properties of the DroneCAN codec. Oracle for the byte layout: a reference packer
// written here from the spec's serialization rule (sec. B: chunks of 8 bits from the LSB, each
// MSB first, zero padding) on a std::vector<bool>, independent of BitWriter; plus round trips
// through encoder -> frames -> reassembler -> decoder.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "irbl/dronecan/crc16.hpp"
#include "irbl/dronecan/float16.hpp"
#include "irbl/dronecan/messages.hpp"
#include "irbl/dronecan/reassembler.hpp"
#include "irbl/dronecan/transfer_encoder.hpp"

namespace irbl::dronecan {
namespace {

struct RefPacker {
  std::vector<bool> bits;
  void put(std::uint64_t v, unsigned n) {
    for (unsigned done = 0; done < n; done += 8) {
      const unsigned w = n - done < 8 ? n - done : 8;
      for (unsigned k = w; k-- > 0;) bits.push_back(((v >> (done + k)) & 1U) != 0);
    }
  }
  std::vector<std::uint8_t> bytes() const {
    std::vector<std::uint8_t> out((bits.size() + 7) / 8, 0);
    for (std::size_t i = 0; i < bits.size(); ++i)
      if (bits[i]) out[i / 8] = static_cast<std::uint8_t>(out[i / 8] | (0x80U >> (i % 8)));
    return out;
  }
};

RC_GTEST_PROP(DroneCanProperty, RawCommandMatchesReferencePackerAndRoundTrips, ()) {
  const auto n = *rc::gen::inRange<std::size_t>(0, kRawCommandMaxCmds + 1);
  const auto tao = *rc::gen::arbitrary<bool>();
  RawCommand m;
  m.count = static_cast<std::uint8_t>(n);
  RefPacker ref;
  if (!tao) ref.put(n, 5);
  for (std::size_t i = 0; i < n; ++i) {
    m.cmd[i] = *rc::gen::inRange<std::int16_t>(-8192, 8192);
    ref.put(static_cast<std::uint64_t>(static_cast<std::int64_t>(m.cmd[i])) & 0x3FFFU, 14);
  }
  std::array<std::uint8_t, kRawCommandMaxSize> p{};
  std::size_t size = 0;
  RC_ASSERT(encode_raw_command(m, p, size, tao) == CodecError::kOk);
  RC_ASSERT(std::vector<std::uint8_t>(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(size)) == ref.bytes());
  RawCommand back;
  RC_ASSERT(decode_raw_command(std::span<const std::uint8_t>(p.data(), size), back, tao) == CodecError::kOk);
  RC_ASSERT(back.count == m.count);
  for (std::size_t i = 0; i < n; ++i) RC_ASSERT(back.cmd[i] == m.cmd[i]);
}

RC_GTEST_PROP(DroneCanProperty, StatusMatchesReferencePackerAndRoundTrips, ()) {
  EscStatus m;
  m.error_count = *rc::gen::arbitrary<std::uint32_t>();
  // Halves drawn as bit patterns (not NaN) so the float fields are exact after a round trip.
  auto half = [] {
    return *rc::gen::suchThat(rc::gen::arbitrary<std::uint16_t>(),
                              [](std::uint16_t h) { return (h & 0x7C00U) != 0x7C00U || (h & 0x3FFU) == 0; });
  };
  const std::uint16_t hv = half(), hc = half(), ht = half();
  m.voltage = half_to_float(hv);
  m.current = half_to_float(hc);
  m.temperature = half_to_float(ht);
  m.rpm = *rc::gen::inRange<std::int32_t>(-(1 << 17), 1 << 17);
  m.power_rating_pct = *rc::gen::inRange<std::uint8_t>(0, 128);
  m.esc_index = *rc::gen::inRange<std::uint8_t>(0, 32);
  RefPacker ref;
  ref.put(m.error_count, 32);
  ref.put(hv, 16);
  ref.put(hc, 16);
  ref.put(ht, 16);
  ref.put(static_cast<std::uint64_t>(static_cast<std::int64_t>(m.rpm)) & 0x3FFFFU, 18);
  ref.put(m.power_rating_pct, 7);
  ref.put(m.esc_index, 5);
  std::array<std::uint8_t, kEscStatusSize> p{};
  std::size_t size = 0;
  RC_ASSERT(encode_esc_status(m, p, size) == CodecError::kOk);
  RC_ASSERT(std::vector<std::uint8_t>(p.begin(), p.end()) == ref.bytes());
  EscStatus b;
  RC_ASSERT(decode_esc_status(p, b) == CodecError::kOk);
  RC_ASSERT(b.error_count == m.error_count);
  RC_ASSERT(float_to_half(b.voltage) == hv);
  RC_ASSERT(float_to_half(b.current) == hc);
  RC_ASSERT(float_to_half(b.temperature) == ht);
  RC_ASSERT(b.rpm == m.rpm);
  RC_ASSERT(b.power_rating_pct == m.power_rating_pct);
  RC_ASSERT(b.esc_index == m.esc_index);
}

RC_GTEST_PROP(DroneCanProperty, NodeStatusRoundTrips, ()) {
  NodeStatus m;
  m.uptime_sec = *rc::gen::arbitrary<std::uint32_t>();
  m.health = static_cast<NodeHealth>(*rc::gen::inRange(0, 4));
  m.mode = static_cast<NodeMode>(*rc::gen::inRange(0, 8));
  m.sub_mode = *rc::gen::inRange<std::uint8_t>(0, 8);
  m.vendor_specific_status_code = *rc::gen::arbitrary<std::uint16_t>();
  std::array<std::uint8_t, kNodeStatusSize> p{};
  std::size_t size = 0;
  RC_ASSERT(encode_node_status(m, p, size) == CodecError::kOk);
  NodeStatus b;
  RC_ASSERT(decode_node_status(p, b) == CodecError::kOk);
  RC_ASSERT(b.uptime_sec == m.uptime_sec && b.health == m.health && b.mode == m.mode && b.sub_mode == m.sub_mode &&
            b.vendor_specific_status_code == m.vendor_specific_status_code);
}

// Several sources send random payloads at once; their frames interleave in a random order that
// keeps each stream's own order (the bus keeps same-ID frames in queue order, B3). Every transfer
// comes out whole, once, with its payload; nothing is rejected.
RC_GTEST_PROP(DroneCanProperty, InterleavedTransfersReassemble, ()) {
  const auto streams = *rc::gen::inRange<std::size_t>(1, 6);
  struct Stream {
    std::vector<std::vector<std::uint8_t>> payloads;
    std::vector<hal::CanFrame> frames;
    std::size_t next = 0;
  };
  std::vector<Stream> ss(streams);
  std::size_t total_frames = 0;
  for (std::size_t s = 0; s < streams; ++s) {
    const auto transfers = *rc::gen::inRange<std::size_t>(1, 5);
    std::uint8_t tid = *rc::gen::inRange<std::uint8_t>(0, 32);
    for (std::size_t t = 0; t < transfers; ++t) {
      auto p = *rc::gen::container<std::vector<std::uint8_t>>(*rc::gen::inRange<std::size_t>(0, kMaxTransferPayload + 1),
                                                              rc::gen::arbitrary<std::uint8_t>());
      std::array<hal::CanFrame, kMaxTransferFrames> f{};
      std::size_t n = 0;
      RC_ASSERT(encode_transfer({CanId{*rc::gen::inRange<std::uint8_t>(0, 32), TransferKind::kMessage, kEscStatusId,
                                       static_cast<std::uint8_t>(s + 1), 0, 0},
                                 tid, kEscStatusSignature},
                                p, f, n) == EncodeError::kOk);
      RC_ASSERT(n == frames_for_payload(p.size()));
      ss[s].frames.insert(ss[s].frames.end(), f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n));
      ss[s].payloads.push_back(std::move(p));
      tid = static_cast<std::uint8_t>((tid + 1) % 32);
      total_frames += n;
    }
  }
  Reassembler rx;
  RC_ASSERT(rx.accept_type({TransferKind::kMessage, kEscStatusId, kEscStatusSignature, kMaxTransferPayload}));
  std::vector<std::size_t> got(streams, 0);
  for (std::size_t k = 0; k < total_frames; ++k) {
    std::vector<std::size_t> live;
    for (std::size_t s = 0; s < streams; ++s)
      if (ss[s].next < ss[s].frames.size()) live.push_back(s);
    const std::size_t s = *rc::gen::elementOf(live);
    const RxResult r = rx.accept(ss[s].frames[ss[s].next++], static_cast<std::int64_t>(k));
    RC_ASSERT(r == RxResult::kComplete || r == RxResult::kInProgress);
    if (r == RxResult::kComplete) {
      const auto& want = ss[s].payloads[got[s]++];
      RC_ASSERT(rx.transfer().id.source_node == s + 1);
      RC_ASSERT(std::vector<std::uint8_t>(rx.transfer().payload.begin(), rx.transfer().payload.end()) == want);
    }
  }
  for (std::size_t s = 0; s < streams; ++s) RC_ASSERT(got[s] == ss[s].payloads.size());
  RC_ASSERT(rx.rejected_total() == 0U);
}

// Any single-bit error in the data bytes of a multi-frame transfer (CRC or payload, not the tail)
// is caught: CRC-16 detects every single-bit error.
RC_GTEST_PROP(DroneCanProperty, SingleBitErrorsNeverDeliver, ()) {
  auto p = *rc::gen::container<std::vector<std::uint8_t>>(*rc::gen::inRange<std::size_t>(8, kMaxTransferPayload + 1),
                                                          rc::gen::arbitrary<std::uint8_t>());
  std::array<hal::CanFrame, kMaxTransferFrames> f{};
  std::size_t n = 0;
  RC_ASSERT(encode_transfer({CanId{16, TransferKind::kMessage, kEscStatusId, 9, 0, 0}, 3, kEscStatusSignature}, p, f, n) ==
            EncodeError::kOk);
  const auto fi = *rc::gen::inRange<std::size_t>(0, n);
  const auto bi = *rc::gen::inRange<std::size_t>(0, f[fi].len - 1U);
  const auto bit = *rc::gen::inRange(0, 8);
  f[fi].data[bi] = static_cast<std::uint8_t>(f[fi].data[bi] ^ (1U << bit));
  Reassembler rx;
  RC_ASSERT(rx.accept_type({TransferKind::kMessage, kEscStatusId, kEscStatusSignature, kMaxTransferPayload}));
  RxResult last = RxResult::kCount;
  for (std::size_t i = 0; i < n; ++i) last = rx.accept(f[i], 0);
  RC_ASSERT(last == RxResult::kBadCrc);
}

// Random frames (any ID, length, bytes, flags, time) never crash the reassembler, every frame gets
// exactly one counted result, and a delivered payload never exceeds the type's maximum.
RC_GTEST_PROP(DroneCanProperty, GarbageFramesAreCountedNeverCrash, ()) {
  Reassembler rx{ReassemblerConfig{50'000'000}};
  RC_ASSERT(rx.accept_type({TransferKind::kMessage, kEscStatusId, kEscStatusSignature, kEscStatusSize}));
  RC_ASSERT(rx.accept_type({TransferKind::kMessage, kRawCommandId, kRawCommandSignature, 35}));
  const auto count = *rc::gen::inRange(1, 200);
  std::int64_t t = 0;
  for (int i = 0; i < count; ++i) {
    hal::CanFrame f;
    // Mostly IDs of accepted types from a few sources, to reach the deep paths.
    const bool ours = *rc::gen::arbitrary<bool>();
    f.id = ours ? ((*rc::gen::inRange<std::uint32_t>(0, 32) << 24) |
                   ((*rc::gen::arbitrary<bool>() ? kEscStatusId : kRawCommandId) << 8U) | *rc::gen::inRange<std::uint32_t>(0, 4))
                : (*rc::gen::arbitrary<std::uint32_t>() & hal::CanFrame::kMaxExtendedId);
    f.flags = static_cast<std::uint8_t>(*rc::gen::inRange(0, 8));
    f.len = *rc::gen::inRange<std::uint8_t>(0, 10);
    for (auto& b : f.data) b = *rc::gen::arbitrary<std::uint8_t>();
    t += *rc::gen::inRange<std::int64_t>(0, 30'000'000);
    const RxResult r = rx.accept(f, t);
    RC_ASSERT(r < RxResult::kCount);
    if (r == RxResult::kComplete) RC_ASSERT(rx.transfer().payload.size() <= 35U);
  }
  std::uint64_t sum = 0;
  for (std::size_t r = 0; r < static_cast<std::size_t>(RxResult::kCount); ++r) sum += rx.count(static_cast<RxResult>(r));
  RC_ASSERT(sum == static_cast<std::uint64_t>(count));
}

}  // namespace
}  // namespace irbl::dronecan
