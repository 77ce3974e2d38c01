// Control frame (A2c): encode -> parse round trip, header CRC-16 checked against the
// independently computed CRC-16/CCITT-FALSE of bytes 0..17, corrupt frames rejected by type.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "irbl/hal/livox/control_frame.hpp"
#include "irbl/hal/livox/crc.hpp"

using namespace irbl::hal::livox;

TEST(LivoxControlFrame, DiscoveryRequestLayout) {
  std::array<std::uint8_t, 64> buf{};
  CommandFrame f;
  f.seq = 0x01020304;
  f.cmd_id = kCmdDiscovery;
  const std::size_t n = encode_command(f, buf);
  ASSERT_EQ(n, 24u);
  EXPECT_EQ(buf[0], 0xAA);
  EXPECT_EQ(buf[2], 24);
  EXPECT_EQ(buf[3], 0);
  EXPECT_EQ(buf[4], 0x04);
  EXPECT_EQ(buf[7], 0x01);
  // crc32 is 0 when there is no data (A2c)
  EXPECT_EQ(buf[20] | buf[21] | buf[22] | buf[23], 0);
  const std::uint16_t c16 = crc16_ccitt_false(std::span<const std::uint8_t>(buf.data(), 18));
  EXPECT_EQ(buf[18], c16 & 0xFF);
  EXPECT_EQ(buf[19], c16 >> 8);
  CommandFrame back;
  ASSERT_EQ(parse_command(std::span<const std::uint8_t>(buf.data(), n), back), CommandStatus::kOk);
  EXPECT_EQ(back.seq, f.seq);
  EXPECT_EQ(back.cmd_id, kCmdDiscovery);
  EXPECT_TRUE(back.data.empty());
}

TEST(LivoxControlFrame, ParamConfigRoundTripAndCorruption) {
  std::array<std::uint8_t, 64> body{};
  KeyValueWriter kv(body);
  const std::uint8_t ip[4] = {192, 168, 1, 5};
  ASSERT_TRUE(kv.add_host_ip(kKeyPointHostIpCfg, ip, kHostPointPort, kLidarPointPort));
  const std::uint8_t mode = kWorkModeSampling;
  ASSERT_TRUE(kv.add(kKeyWorkMode, std::span<const std::uint8_t>(&mode, 1)));
  ASSERT_EQ(kv.bytes().size(), 4u + 12u + 5u);
  EXPECT_EQ(kv.bytes()[0], 2);  // key_num
  EXPECT_EQ(kv.bytes()[4], 0x06);
  EXPECT_EQ(kv.bytes()[6], 8);  // value length
  std::array<std::uint8_t, 128> buf{};
  CommandFrame f;
  f.seq = 7;
  f.cmd_id = kCmdParamConfig;
  f.data = kv.bytes();
  const std::size_t n = encode_command(f, buf);
  ASSERT_EQ(n, 24u + 21u);
  std::vector<std::uint8_t> frame(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  CommandFrame back;
  ASSERT_EQ(parse_command(frame, back), CommandStatus::kOk);
  ASSERT_EQ(back.data.size(), 21u);
  EXPECT_EQ(back.data[8], 192);
  EXPECT_EQ(crc32(back.data), crc32(kv.bytes()));
  auto bad = frame;
  bad[30] ^= 1;
  EXPECT_EQ(parse_command(bad, back), CommandStatus::kBadDataCrc);
  bad = frame;
  bad[9] ^= 1;
  EXPECT_EQ(parse_command(bad, back), CommandStatus::kBadHeaderCrc);
  bad = frame;
  bad[0] = 0x55;
  EXPECT_EQ(parse_command(bad, back), CommandStatus::kBadSof);
  bad = frame;
  bad.pop_back();
  EXPECT_EQ(parse_command(bad, back), CommandStatus::kBadLength);
  EXPECT_EQ(parse_command(std::span<const std::uint8_t>(frame.data(), 5), back), CommandStatus::kBadLength);
  // The value writer refuses what does not fit.
  std::array<std::uint8_t, 10> tiny{};
  KeyValueWriter small(tiny);
  EXPECT_FALSE(small.add_host_ip(kKeyImuHostIpCfg, ip, 1, 2));
}
