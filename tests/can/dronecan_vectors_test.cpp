// DroneCAN codec against the frame-level test vectors of lidar-and-can-protocols.md sec. B3
// ("Test vectors", generated with pydronecan 08cda37 + DSDL b4653c7), the CRC check values of
// sec. A2b/B3, and hand derivations from the serialization rules of sec. B.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "irbl/dronecan/bit_stream.hpp"
#include "irbl/dronecan/can_id.hpp"
#include "irbl/dronecan/crc16.hpp"
#include "irbl/dronecan/messages.hpp"
#include "irbl/dronecan/reassembler.hpp"
#include "irbl/dronecan/transfer_encoder.hpp"

namespace irbl::dronecan {
namespace {

std::vector<std::uint8_t> bytes_of(const hal::CanFrame& f) { return {f.data.begin(), f.data.begin() + f.len}; }

TEST(DroneCanCrc, CheckValues) {
  constexpr std::string_view s9 = "123456789", s3 = "123";
  auto span_of = [](std::string_view s) {
    return std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  };
  EXPECT_EQ(crc16_add(kCrcInit, span_of(s9)), 0x29B1);  // A2b / B3
  EXPECT_EQ(crc16_add(kCrcInit, span_of(s3)), 0x5BCE);  // B3, libcanard tests/test_crc.cpp
}

TEST(DroneCanCrc, SignatureSeeds) {  // B3: "Seeds: RawCommand 0xE4B8, Status 0x1591"
  EXPECT_EQ(crc16_signature_seed(kRawCommandSignature), 0xE4B8);
  EXPECT_EQ(crc16_signature_seed(kEscStatusSignature), 0x1591);
}

TEST(DroneCanBits, HandCheckOfSpec) {
  // B: "1000 = 0x3E8 -> first byte 0xE8 (low 8 bits), then the high 6 bits 000011 fill the top of byte 2".
  std::array<std::uint8_t, 2> buf{0xAA, 0xAA};
  BitWriter w(buf);
  ASSERT_TRUE(w.write(1000, 14));
  EXPECT_EQ(buf[0], 0xE8);
  EXPECT_EQ(buf[1], 0b0000'1100);  // 000011 then two zero padding bits
  EXPECT_EQ(w.bytes(), 2U);
  EXPECT_FALSE(w.write(0, 3));  // 14 + 3 bits do not fit in 2 bytes: refused
  BitReader r(buf);
  std::uint64_t v = 0;
  ASSERT_TRUE(r.read(14, v));
  EXPECT_EQ(v, 1000U);
  EXPECT_FALSE(r.read(3, v));
}

TEST(DroneCanId, VectorIds) {  // B3 test vectors: CAN ID column
  std::uint32_t id = 0;
  ASSERT_EQ(encode_can_id(CanId{16, TransferKind::kMessage, kRawCommandId, 10, 0, 0}, id), CanIdError::kOk);
  EXPECT_EQ(id, 0x1004060AU);
  ASSERT_EQ(encode_can_id(CanId{16, TransferKind::kMessage, kEscStatusId, 20, 0, 0}, id), CanIdError::kOk);
  EXPECT_EQ(id, 0x10040A14U);
  ASSERT_EQ(encode_can_id(CanId{16, TransferKind::kMessage, kEscStatusId, 21, 0, 0}, id), CanIdError::kOk);
  EXPECT_EQ(id, 0x10040A15U);
  const CanId d = decode_can_id(0x10040A15U);
  EXPECT_EQ(d.priority, 16);
  EXPECT_EQ(d.kind, TransferKind::kMessage);
  EXPECT_EQ(d.data_type_id, kEscStatusId);
  EXPECT_EQ(d.source_node, 21);
}

TEST(DroneCanId, ServiceAndAnonymousLayout) {
  // B3 table: service = prio 28-24, type 23-16, request 15, destination 14-8, bit 7 = 1, source 6-0.
  std::uint32_t id = 0;
  ASSERT_EQ(encode_can_id(CanId{30, TransferKind::kServiceRequest, 0xAB, 5, 0x42, 0}, id), CanIdError::kOk);
  EXPECT_EQ(id, (30U << 24) | (0xABU << 16) | (1U << 15) | (0x42U << 8) | 0x80U | 5U);
  EXPECT_EQ(decode_can_id(id), (CanId{30, TransferKind::kServiceRequest, 0xAB, 5, 0x42, 0}));
  ASSERT_EQ(encode_can_id(CanId{1, TransferKind::kServiceResponse, 7, 9, 3, 0}, id), CanIdError::kOk);
  EXPECT_EQ(decode_can_id(id), (CanId{1, TransferKind::kServiceResponse, 7, 9, 3, 0}));
  // Anonymous: discriminator 23-10, low 2 bits of the type 9-8, source 0.
  ASSERT_EQ(encode_can_id(CanId{0, TransferKind::kMessage, 2, 0, 0, 0x1234}, id), CanIdError::kOk);
  EXPECT_EQ(id, (0x1234U << 10) | (2U << 8));
  EXPECT_EQ(decode_can_id(id), (CanId{0, TransferKind::kMessage, 2, 0, 0, 0x1234}));
  // Out-of-range fields are refused.
  EXPECT_EQ(encode_can_id(CanId{32, TransferKind::kMessage, 1030, 10, 0, 0}, id), CanIdError::kBadPriority);
  EXPECT_EQ(encode_can_id(CanId{16, TransferKind::kMessage, 1030, 128, 0, 0}, id), CanIdError::kBadNode);
  EXPECT_EQ(encode_can_id(CanId{16, TransferKind::kServiceRequest, 256, 1, 2, 0}, id), CanIdError::kBadTypeId);
  EXPECT_EQ(encode_can_id(CanId{16, TransferKind::kServiceRequest, 1, 1, 0, 0}, id), CanIdError::kBadNode);
  EXPECT_EQ(encode_can_id(CanId{16, TransferKind::kMessage, 1030, 0, 0, 0}, id), CanIdError::kBadTypeId);
}

struct RawVector {
  std::vector<std::int16_t> cmd;
  std::uint8_t tid;
  std::vector<std::uint8_t> frame;
};

TEST(DroneCanRawCommand, SpecVectorsByteExact) {
  const std::vector<RawVector> vectors = {
      {{1000, 2000, 3000, 4000}, 0, {0xe8, 0x0f, 0x40, 0x7b, 0x82, 0xe8, 0x0f, 0xc0}},
      {{0, 0, 0, 0}, 1, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xc1}},
      {{8191, -8192, 1}, 2, {0xff, 0x7c, 0x02, 0x00, 0x10, 0x00, 0xc2}},
  };
  for (const RawVector& v : vectors) {
    RawCommand m;
    m.count = static_cast<std::uint8_t>(v.cmd.size());
    for (std::size_t i = 0; i < v.cmd.size(); ++i) m.cmd[i] = v.cmd[i];
    std::array<std::uint8_t, kRawCommandMaxSize> payload{};
    std::size_t size = 0;
    ASSERT_EQ(encode_raw_command(m, payload, size), CodecError::kOk);
    std::array<hal::CanFrame, 4> frames{};
    std::size_t n = 0;
    ASSERT_EQ(encode_transfer({CanId{16, TransferKind::kMessage, kRawCommandId, 10, 0, 0}, v.tid, kRawCommandSignature},
                              std::span<const std::uint8_t>(payload.data(), size), frames, n),
              EncodeError::kOk);
    ASSERT_EQ(n, 1U);
    EXPECT_EQ(frames[0].id, 0x1004060AU);
    EXPECT_TRUE(frames[0].extended());
    EXPECT_EQ(bytes_of(frames[0]), v.frame);

    // And back through the reassembler and the decoder.
    Reassembler rx;
    ASSERT_TRUE(rx.accept_type({TransferKind::kMessage, kRawCommandId, kRawCommandSignature, kRawCommandMaxSize}));
    hal::CanFrame f;
    f.id = 0x1004060AU;
    f.len = static_cast<std::uint8_t>(v.frame.size());
    for (std::size_t i = 0; i < v.frame.size(); ++i) f.data[i] = v.frame[i];
    ASSERT_EQ(rx.accept(f, 1), RxResult::kComplete);
    EXPECT_EQ(rx.transfer().transfer_id, v.tid);
    RawCommand back;
    ASSERT_EQ(decode_raw_command(rx.transfer().payload, back), CodecError::kOk);
    ASSERT_EQ(back.count, v.cmd.size());
    for (std::size_t i = 0; i < v.cmd.size(); ++i) EXPECT_EQ(back.cmd[i], v.cmd[i]);
  }
}

TEST(DroneCanRawCommand, WithoutTaoHasLengthPrefix) {
  // B: without TAO the 5-bit length (ceil(log2(21))) comes first: 4 commands -> 5 + 56 bits = 8 bytes.
  RawCommand m;
  m.count = 4;
  m.cmd = {1000, 2000, 3000, 4000};
  std::array<std::uint8_t, kRawCommandMaxSize> p{};
  std::size_t size = 0;
  ASSERT_EQ(encode_raw_command(m, p, size, false), CodecError::kOk);
  EXPECT_EQ(size, 8U);
  EXPECT_EQ(p[0] >> 3, 4);  // the 5-bit length field, MSB first
  RawCommand back;
  ASSERT_EQ(decode_raw_command(std::span<const std::uint8_t>(p.data(), size), back, false), CodecError::kOk);
  EXPECT_EQ(back.count, 4);
  EXPECT_EQ(back.cmd[3], 4000);
  // 20 commands: 285 bits -> 36 bytes, the spec's maximum size (B1/B2).
  m.count = 20;
  ASSERT_EQ(encode_raw_command(m, p, size, false), CodecError::kOk);
  EXPECT_EQ(size, kRawCommandMaxSize);
  ASSERT_EQ(encode_raw_command(m, p, size, true), CodecError::kOk);
  EXPECT_EQ(size, 35U);  // TAO: 280 bits
}

struct StatusVector {
  EscStatus m;
  float temperature_as_half;  // the float16 value the temperature rounds to
  std::uint8_t src, tid;
  std::uint32_t can_id;
  std::vector<std::uint8_t> payload;
  std::uint16_t crc;
  std::vector<std::vector<std::uint8_t>> frames;
};

TEST(DroneCanStatus, SpecVectorsByteExact) {
  const std::vector<StatusVector> vectors = {
      {{5, 16.0F, 2.5F, 300.0F, 12000, 50, 1}, 300.0F, 20, 0, 0x10040A14U,
       {0x05, 0x00, 0x00, 0x00, 0x00, 0x4c, 0x00, 0x41, 0xb0, 0x5c, 0xe0, 0x2e, 0x19, 0x04}, 0x2A33,
       {{0x33, 0x2a, 0x05, 0x00, 0x00, 0x00, 0x00, 0x80}, {0x4c, 0x00, 0x41, 0xb0, 0x5c, 0xe0, 0x2e, 0x20}, {0x19, 0x04, 0x40}}},
      {{0, 12.5F, -1.0F, 298.15F, -1000, 0, 3}, 298.25F, 21, 7, 0x10040A15U,
       {0x00, 0x00, 0x00, 0x00, 0x40, 0x4a, 0x00, 0xbc, 0xa9, 0x5c, 0x18, 0xfc, 0xc0, 0x0c}, 0x2C5C,
       {{0x5c, 0x2c, 0x00, 0x00, 0x00, 0x00, 0x40, 0x87}, {0x4a, 0x00, 0xbc, 0xa9, 0x5c, 0x18, 0xfc, 0x27}, {0xc0, 0x0c, 0x47}}},
  };
  for (const StatusVector& v : vectors) {
    std::array<std::uint8_t, kEscStatusSize> p{};
    std::size_t size = 0;
    ASSERT_EQ(encode_esc_status(v.m, p, size), CodecError::kOk);
    ASSERT_EQ(size, kEscStatusSize);
    EXPECT_EQ(std::vector<std::uint8_t>(p.begin(), p.end()), v.payload);
    EXPECT_EQ(transfer_crc(kEscStatusSignature, p), v.crc);

    std::array<hal::CanFrame, kMaxTransferFrames> frames{};
    std::size_t n = 0;
    ASSERT_EQ(encode_transfer({CanId{16, TransferKind::kMessage, kEscStatusId, v.src, 0, 0}, v.tid, kEscStatusSignature},
                              p, frames, n),
              EncodeError::kOk);
    ASSERT_EQ(n, v.frames.size());
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(frames[i].id, v.can_id);
      EXPECT_EQ(bytes_of(frames[i]), v.frames[i]) << "frame " << i;
    }

    Reassembler rx;
    ASSERT_TRUE(rx.accept_type({TransferKind::kMessage, kEscStatusId, kEscStatusSignature, kEscStatusSize}));
    for (std::size_t i = 0; i < n; ++i) {
      hal::CanFrame f;
      f.id = v.can_id;
      f.len = static_cast<std::uint8_t>(v.frames[i].size());
      for (std::size_t k = 0; k < f.len; ++k) f.data[k] = v.frames[i][k];
      ASSERT_EQ(rx.accept(f, 10 + static_cast<std::int64_t>(i)), i + 1 < n ? RxResult::kInProgress : RxResult::kComplete);
    }
    EscStatus back;
    ASSERT_EQ(decode_esc_status(rx.transfer().payload, back), CodecError::kOk);
    EXPECT_EQ(back.error_count, v.m.error_count);
    EXPECT_EQ(back.voltage, v.m.voltage);
    EXPECT_EQ(back.current, v.m.current);
    EXPECT_EQ(back.temperature, v.temperature_as_half);
    EXPECT_EQ(back.rpm, v.m.rpm);
    EXPECT_EQ(back.power_rating_pct, v.m.power_rating_pct);
    EXPECT_EQ(back.esc_index, v.m.esc_index);
  }
}

TEST(DroneCanNodeStatus, CapturedFrame) {
  // A NodeStatus frame captured from a libcanard node (jdefrance7/SeniorDesignProject
  // Arduino/UAVCAN_Receiver_Test_v0/README.md): uptime 28 s, health 0, mode 0, TID 0 ->
  // data 1C 00 00 00 00 00 00 C0.
  NodeStatus m;
  m.uptime_sec = 28;
  std::array<std::uint8_t, kNodeStatusSize> p{};
  std::size_t size = 0;
  ASSERT_EQ(encode_node_status(m, p, size), CodecError::kOk);
  std::array<hal::CanFrame, 1> f{};
  std::size_t n = 0;
  ASSERT_EQ(encode_transfer({CanId{0, TransferKind::kMessage, kNodeStatusId, 22, 0, 0}, 0, kNodeStatusSignature}, p, f, n),
            EncodeError::kOk);
  EXPECT_EQ(bytes_of(f[0]), (std::vector<std::uint8_t>{0x1C, 0, 0, 0, 0, 0, 0, 0xC0}));
  EXPECT_EQ(decode_can_id(f[0].id).data_type_id, 341);
}

TEST(DroneCanNodeStatus, HandDerivedBitFields) {
  // uint2 health, uint3 mode, uint3 sub_mode share byte 4 MSB first (sec. B bit order):
  // health 2 = 10, mode 1 = 001, sub_mode 5 = 101 -> 1000 1101 = 0x8D; vendor 0x1234 LSB first.
  NodeStatus m{0x01020304, NodeHealth::kError, NodeMode::kInitialization, 5, 0x1234};
  std::array<std::uint8_t, kNodeStatusSize> p{};
  std::size_t size = 0;
  ASSERT_EQ(encode_node_status(m, p, size), CodecError::kOk);
  EXPECT_EQ(std::vector<std::uint8_t>(p.begin(), p.end()), (std::vector<std::uint8_t>{0x04, 0x03, 0x02, 0x01, 0x8D, 0x34, 0x12}));
  NodeStatus back;
  ASSERT_EQ(decode_node_status(p, back), CodecError::kOk);
  EXPECT_EQ(back.uptime_sec, m.uptime_sec);
  EXPECT_EQ(back.health, m.health);
  EXPECT_EQ(back.mode, m.mode);
  EXPECT_EQ(back.sub_mode, 5);
  EXPECT_EQ(back.vendor_specific_status_code, 0x1234);
}

TEST(DroneCanCodec, RefusesOutOfRangeAndWrongSizes) {
  RawCommand r;
  r.count = 21;
  std::array<std::uint8_t, 64> p{};
  std::size_t size = 0;
  EXPECT_EQ(encode_raw_command(r, p, size), CodecError::kValueOutOfRange);
  r.count = 1;
  r.cmd[0] = 8192;
  EXPECT_EQ(encode_raw_command(r, p, size), CodecError::kValueOutOfRange);
  r.cmd[0] = 1;
  EXPECT_EQ(encode_raw_command(r, std::span<std::uint8_t>(p.data(), 1), size), CodecError::kBufferTooSmall);
  EXPECT_EQ(decode_raw_command(std::span<const std::uint8_t>(p.data(), 36), r), CodecError::kTooLong);
  p[0] = 0xF8;  // explicit length 31 > 20
  EXPECT_EQ(decode_raw_command(std::span<const std::uint8_t>(p.data(), 8), r, false), CodecError::kBadArrayLength);
  p[0] = 0x20;  // explicit length 4 needs 8 bytes
  EXPECT_EQ(decode_raw_command(std::span<const std::uint8_t>(p.data(), 5), r, false), CodecError::kTooShort);
  EXPECT_EQ(decode_raw_command(std::span<const std::uint8_t>(p.data(), 9), r, false), CodecError::kTooLong);

  EscStatus s;
  s.rpm = 1 << 17;
  EXPECT_EQ(encode_esc_status(s, p, size), CodecError::kValueOutOfRange);
  s.rpm = 0;
  s.power_rating_pct = 128;
  EXPECT_EQ(encode_esc_status(s, p, size), CodecError::kValueOutOfRange);
  s.power_rating_pct = 0;
  s.esc_index = 32;
  EXPECT_EQ(encode_esc_status(s, p, size), CodecError::kValueOutOfRange);
  EXPECT_EQ(decode_esc_status(std::span<const std::uint8_t>(p.data(), 13), s), CodecError::kTooShort);
  EXPECT_EQ(decode_esc_status(std::span<const std::uint8_t>(p.data(), 15), s), CodecError::kTooLong);

  NodeStatus ns;
  ns.sub_mode = 8;
  EXPECT_EQ(encode_node_status(ns, p, size), CodecError::kValueOutOfRange);
  EXPECT_EQ(decode_node_status(std::span<const std::uint8_t>(p.data(), 6), ns), CodecError::kTooShort);
  EXPECT_EQ(decode_node_status(std::span<const std::uint8_t>(p.data(), 8), ns), CodecError::kTooLong);
}

TEST(DroneCanCodec, ThrottleToRaw) {  // mixer convention: round(command * 8191)
  EXPECT_EQ(throttle_to_raw(0.0F), 0);
  EXPECT_EQ(throttle_to_raw(-0.5F), 0);
  EXPECT_EQ(throttle_to_raw(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(throttle_to_raw(1.0F), 8191);
  EXPECT_EQ(throttle_to_raw(7.0F), 8191);
  EXPECT_EQ(throttle_to_raw(0.5F), 4096);  // 4095.5 rounds up
}

}  // namespace
}  // namespace irbl::dronecan
