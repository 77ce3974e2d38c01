// Reassembler: every malformed-frame class gets its typed result and counter; good transfers
// around them still come through. Frames are built with the encoder, whose output is checked
// byte-exact against the spec's vectors in dronecan_vectors_test.cpp.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "irbl/dronecan/messages.hpp"
#include "irbl/dronecan/reassembler.hpp"
#include "irbl/dronecan/transfer_encoder.hpp"

namespace irbl::dronecan {
namespace {

constexpr std::int64_t kMs = 1'000'000;

std::vector<hal::CanFrame> status_frames(std::uint8_t src, std::uint8_t tid, std::size_t payload_len = kEscStatusSize,
                                         std::uint8_t fill = 0x5A) {
  std::vector<std::uint8_t> p(payload_len);
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = static_cast<std::uint8_t>(fill + i);
  std::array<hal::CanFrame, kMaxTransferFrames> f{};
  std::size_t n = 0;
  EXPECT_EQ(encode_transfer({CanId{16, TransferKind::kMessage, kEscStatusId, src, 0, 0}, tid, kEscStatusSignature}, p, f, n),
            EncodeError::kOk);
  return {f.begin(), f.begin() + static_cast<std::ptrdiff_t>(n)};
}

class ReassemblerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(rx.accept_type({TransferKind::kMessage, kEscStatusId, kEscStatusSignature, kEscStatusSize}));
    ASSERT_TRUE(rx.accept_type({TransferKind::kMessage, kRawCommandId, kRawCommandSignature, 35}));
  }
  RxResult feed(const std::vector<hal::CanFrame>& fs, std::int64_t t) {
    RxResult r = RxResult::kCount;
    for (const auto& f : fs) r = rx.accept(f, t);
    return r;
  }
  Reassembler rx{ReassemblerConfig{100 * kMs}};
};

TEST_F(ReassemblerTest, GoodMultiFrameTransfer) {
  const auto fs = status_frames(20, 0);
  ASSERT_EQ(fs.size(), 3U);
  EXPECT_EQ(rx.accept(fs[0], 0), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(fs[1], 1), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(fs[2], 2), RxResult::kComplete);
  ASSERT_EQ(rx.transfer().payload.size(), kEscStatusSize);
  EXPECT_EQ(rx.transfer().payload[0], 0x5A);
  EXPECT_EQ(rx.transfer().id.source_node, 20);
  EXPECT_EQ(rx.rejected_total(), 0U);
}

TEST_F(ReassemblerTest, NotDroneCanFrames) {
  hal::CanFrame f = status_frames(20, 0)[0];
  f.flags = 0;  // 11-bit
  EXPECT_EQ(rx.accept(f, 0), RxResult::kNotExtended);
  f.flags = hal::CanFrame::kExtended | hal::CanFrame::kRemote;
  EXPECT_EQ(rx.accept(f, 0), RxResult::kRemoteOrError);
  f.flags = hal::CanFrame::kExtended | hal::CanFrame::kError;
  EXPECT_EQ(rx.accept(f, 0), RxResult::kRemoteOrError);
  f.flags = hal::CanFrame::kExtended;
  f.len = 0;
  EXPECT_EQ(rx.accept(f, 0), RxResult::kEmptyFrame);
  f.len = 9;
  EXPECT_EQ(rx.accept(f, 0), RxResult::kWrongLength);
  f.len = 8;
  f.id = (16U << 24) | (1031U << 8) | 20U;  // RPMCommand: not accepted here
  EXPECT_EQ(rx.accept(f, 0), RxResult::kUnknownType);
  EXPECT_EQ(rx.count(RxResult::kNotExtended), 1U);
  EXPECT_EQ(rx.count(RxResult::kRemoteOrError), 2U);
  EXPECT_EQ(rx.count(RxResult::kEmptyFrame), 1U);
  EXPECT_EQ(rx.count(RxResult::kUnknownType), 1U);
  EXPECT_EQ(rx.slots_in_use(), 0U);  // rejected before a slot is taken
}

TEST_F(ReassemblerTest, AnonymousMultiFrameRejected) {
  auto fs = status_frames(20, 0);
  fs[0].id = (16U << 24) | (0x55U << 10) | ((kEscStatusId & 3U) << 8);  // anonymous, low 2 type bits
  ASSERT_TRUE(rx.accept_type({TransferKind::kMessage, static_cast<std::uint16_t>(kEscStatusId & 3U), 0, 7}));
  EXPECT_EQ(rx.accept(fs[0], 0), RxResult::kAnonymousMultiFrame);
}

TEST_F(ReassemblerTest, MissedStart) {
  const auto fs = status_frames(20, 0);
  EXPECT_EQ(rx.accept(fs[1], 0), RxResult::kMissedStart);
  EXPECT_EQ(rx.accept(fs[2], 0), RxResult::kMissedStart);
  EXPECT_EQ(rx.count(RxResult::kMissedStart), 2U);
}

TEST_F(ReassemblerTest, WrongTransferIdInTheMiddle) {
  const auto a = status_frames(20, 0), b = status_frames(20, 1);
  EXPECT_EQ(rx.accept(a[0], 0), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(b[1], 1), RxResult::kWrongTransferId);
  EXPECT_EQ(rx.accept(a[1], 2), RxResult::kMissedStart);  // the partial transfer was aborted
  EXPECT_EQ(rx.partial_dropped_error(), 1U);
}

TEST_F(ReassemblerTest, BadToggles) {
  auto fs = status_frames(20, 0);
  auto first = fs[0];
  first.data[7] |= 0x20;  // toggle 1 on the first frame
  EXPECT_EQ(rx.accept(first, 0), RxResult::kBadToggle);
  auto mid = fs[1];
  mid.data[7] &= static_cast<std::uint8_t>(~0x20);  // toggle 0 on the second frame
  EXPECT_EQ(rx.accept(fs[0], 1), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(mid, 2), RxResult::kBadToggle);
  // Repeated middle frame: second copy has the wrong toggle.
  const auto g = status_frames(20, 1);
  EXPECT_EQ(rx.accept(g[0], 3), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(g[1], 4), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(g[1], 5), RxResult::kBadToggle);
  // Single frame with toggle set.
  hal::CanFrame single;
  single.id = (16U << 24) | (kRawCommandId << 8) | 10U;
  single.len = 3;
  single.data = {1, 2, 0xE0 | 4};  // SOT EOT toggle tid 4
  EXPECT_EQ(rx.accept(single, 6), RxResult::kBadToggle);
  EXPECT_EQ(rx.count(RxResult::kBadToggle), 4U);
}

TEST_F(ReassemblerTest, WrongLengths) {
  auto fs = status_frames(20, 0);
  auto short_first = fs[0];
  short_first.len = 7;
  short_first.data[6] = fs[0].data[7];  // tail moved: a 7-byte first frame
  EXPECT_EQ(rx.accept(short_first, 0), RxResult::kWrongLength);
  auto short_mid = fs[1];
  short_mid.len = 5;
  short_mid.data[4] = fs[1].data[7];
  EXPECT_EQ(rx.accept(fs[0], 1), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(short_mid, 2), RxResult::kWrongLength);
  EXPECT_EQ(rx.count(RxResult::kWrongLength), 2U);
}

TEST_F(ReassemblerTest, TooLong) {
  // A 21-byte "Status" transfer (max 14): refused when the payload passes the maximum.
  const auto fs = status_frames(20, 0, 21);
  ASSERT_EQ(fs.size(), 4U);
  EXPECT_EQ(rx.accept(fs[0], 0), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(fs[1], 0), RxResult::kInProgress);  // 12 bytes so far
  EXPECT_EQ(rx.accept(fs[2], 0), RxResult::kTooLong);
  // A single frame longer than the type allows.
  ASSERT_TRUE(rx.accept_type({TransferKind::kMessage, kNodeStatusId, kNodeStatusSignature, 3}));
  hal::CanFrame f;
  f.id = (16U << 24) | (kNodeStatusId << 8) | 7U;
  f.len = 8;
  f.data[7] = 0xC0;
  EXPECT_EQ(rx.accept(f, 1), RxResult::kTooLong);
  EXPECT_EQ(rx.count(RxResult::kTooLong), 2U);
}

TEST_F(ReassemblerTest, BadCrc) {
  for (std::size_t frame = 0; frame < 3; ++frame) {
    for (std::size_t byte = 0; byte + 1 < 8; ++byte) {
      auto fs = status_frames(20, static_cast<std::uint8_t>(2 * (frame * 8 + byte) % 32));
      if (byte + 1 >= fs[frame].len) continue;
      fs[frame].data[byte] ^= 0x10;  // one bit of payload or CRC
      Reassembler r{ReassemblerConfig{100 * kMs}};
      ASSERT_TRUE(r.accept_type({TransferKind::kMessage, kEscStatusId, kEscStatusSignature, kEscStatusSize}));
      RxResult last = RxResult::kCount;
      for (const auto& f : fs) last = r.accept(f, 0);
      EXPECT_EQ(last, RxResult::kBadCrc) << frame << "/" << byte;
    }
  }
  // The signature is part of the CRC: a transfer encoded with another type's signature fails.
  std::array<std::uint8_t, kEscStatusSize> p{};
  std::array<hal::CanFrame, 3> f{};
  std::size_t n = 0;
  ASSERT_EQ(encode_transfer({CanId{16, TransferKind::kMessage, kEscStatusId, 20, 0, 0}, 0, kRawCommandSignature}, p, f, n),
            EncodeError::kOk);
  for (std::size_t i = 0; i < n; ++i) (void)rx.accept(f[i], 0);
  EXPECT_EQ(rx.count(RxResult::kBadCrc), 1U);
}

TEST_F(ReassemblerTest, DuplicateAndStaleTransferIds) {
  EXPECT_EQ(feed(status_frames(20, 5), 0), RxResult::kComplete);
  EXPECT_EQ(feed(status_frames(20, 5), 1 * kMs), RxResult::kMissedStart);  // first frame kDuplicate, rest missed
  EXPECT_EQ(rx.count(RxResult::kDuplicate), 1U);
  EXPECT_EQ(rx.accept(status_frames(20, 3)[0], 2 * kMs), RxResult::kStaleTransferId);  // 2 behind
  EXPECT_EQ(rx.accept(status_frames(20, 22)[0], 3 * kMs), RxResult::kStaleTransferId);  // 17 ahead = 15 behind
  EXPECT_EQ(feed(status_frames(20, 20), 4 * kMs), RxResult::kComplete);                 // 15 ahead: accepted
  EXPECT_EQ(feed(status_frames(20, 21), 5 * kMs), RxResult::kComplete);
  // After the timeout any transfer ID is accepted (the node may have restarted).
  EXPECT_EQ(feed(status_frames(20, 0), 500 * kMs), RxResult::kComplete);
}

TEST_F(ReassemblerTest, TimedOutPartialTransfer) {
  const auto fs = status_frames(20, 9);
  EXPECT_EQ(rx.accept(fs[0], 0), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(fs[1], 150 * kMs), RxResult::kTimedOut);  // silence 150 ms > 100 ms
  EXPECT_EQ(rx.accept(fs[2], 151 * kMs), RxResult::kMissedStart);
  EXPECT_EQ(rx.partial_dropped_timeout(), 1U);
  EXPECT_EQ(feed(status_frames(20, 9), 200 * kMs), RxResult::kComplete);  // and the stream recovers
}

TEST_F(ReassemblerTest, RestartAbandonsPartial) {
  const auto a = status_frames(20, 1), b = status_frames(20, 2);
  EXPECT_EQ(rx.accept(a[0], 0), RxResult::kInProgress);
  EXPECT_EQ(feed(b, 1), RxResult::kComplete);
  EXPECT_EQ(rx.partial_dropped_restart(), 1U);
}

TEST_F(ReassemblerTest, InterleavedSourcesAndSlots) {
  const auto a = status_frames(20, 0, kEscStatusSize, 0x10), b = status_frames(21, 0, kEscStatusSize, 0x20);
  EXPECT_EQ(rx.accept(a[0], 0), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(b[0], 0), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(a[1], 0), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(b[1], 0), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(b[2], 0), RxResult::kComplete);
  EXPECT_EQ(rx.transfer().payload[0], 0x20);
  EXPECT_EQ(rx.accept(a[2], 0), RxResult::kComplete);
  EXPECT_EQ(rx.transfer().payload[0], 0x10);
}

TEST_F(ReassemblerTest, NoFreeSlotThenReuseAfterTimeout) {
  for (std::uint8_t src = 1; src <= Reassembler::kSlots; ++src)
    ASSERT_EQ(rx.accept(status_frames(src, 0)[0], 0), RxResult::kInProgress);
  EXPECT_EQ(rx.accept(status_frames(100, 0)[0], 1), RxResult::kNoFreeSlot);
  EXPECT_EQ(rx.count(RxResult::kNoFreeSlot), 1U);
  // Once a stream is silent past the timeout its slot is taken over.
  EXPECT_EQ(feed(status_frames(100, 0), 200 * kMs), RxResult::kComplete);
  EXPECT_EQ(rx.partial_dropped_timeout(), 1U);
  rx.purge(400 * kMs);
  EXPECT_EQ(rx.slots_in_use(), 0U);
  EXPECT_EQ(rx.partial_dropped_timeout(), Reassembler::kSlots);
}

TEST_F(ReassemblerTest, RawCommandMultiFrame) {
  // 20 commands with TAO: 35 bytes -> 6 frames; through the reassembler and the decoder.
  RawCommand m;
  m.count = 20;
  for (std::size_t i = 0; i < 20; ++i) m.cmd[i] = static_cast<std::int16_t>(i * 400 - 4000);
  std::array<std::uint8_t, kRawCommandMaxSize> p{};
  std::size_t size = 0;
  ASSERT_EQ(encode_raw_command(m, p, size), CodecError::kOk);
  std::array<hal::CanFrame, kMaxTransferFrames> f{};
  std::size_t n = 0;
  ASSERT_EQ(encode_transfer({CanId{8, TransferKind::kMessage, kRawCommandId, 1, 0, 0}, 31, kRawCommandSignature},
                            std::span<const std::uint8_t>(p.data(), size), f, n),
            EncodeError::kOk);
  EXPECT_EQ(n, 6U);
  RxResult r = RxResult::kCount;
  for (std::size_t i = 0; i < n; ++i) r = rx.accept(f[i], 0);
  ASSERT_EQ(r, RxResult::kComplete);
  RawCommand back;
  ASSERT_EQ(decode_raw_command(rx.transfer().payload, back), CodecError::kOk);
  ASSERT_EQ(back.count, 20);
  for (std::size_t i = 0; i < 20; ++i) EXPECT_EQ(back.cmd[i], m.cmd[i]);
}

}  // namespace
}  // namespace irbl::dronecan

#include "alloc_guard.hpp"

namespace irbl::dronecan {
namespace {

TEST(DroneCanAlloc, EncodeAndReassembleNeverAllocate) {
  Reassembler rx;
  ASSERT_TRUE(rx.accept_type({TransferKind::kMessage, kEscStatusId, kEscStatusSignature, kEscStatusSize}));
  std::uint64_t complete = 0;
  IRBL_EXPECT_NO_HEAP_ALLOC({
    for (int k = 0; k < 2000; ++k) {
      EscStatus st{static_cast<std::uint32_t>(k), 16.F, 1.F, 300.F, k, 5, static_cast<std::uint8_t>(k % 4)};
      std::array<std::uint8_t, kEscStatusSize> p{};
      std::size_t size = 0;
      std::array<hal::CanFrame, kMaxTransferFrames> f{};
      std::size_t n = 0;
      (void)encode_esc_status(st, p, size);
      (void)encode_transfer({CanId{16, TransferKind::kMessage, kEscStatusId, static_cast<std::uint8_t>(20 + k % 4), 0, 0},
                             static_cast<std::uint8_t>((k / 4) & 31), kEscStatusSignature},
                            p, f, n);
      for (std::size_t i = 0; i < n; ++i) complete += rx.accept(f[i], k) == RxResult::kComplete;
      EscStatus back;
      (void)decode_esc_status(rx.transfer().payload, back);
    }
  });
  EXPECT_EQ(complete, 2000U);
}

}  // namespace
}  // namespace irbl::dronecan
