// candump log lines: the format can-utils documents and writes ("(sec.usec) iface ID#DATA", 8 hex
// digits for 29-bit IDs, 3 for 11-bit, #R for remote), round trips, and every malformed class.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "irbl/hal/replay/candump_log.hpp"

namespace irbl::hal {
namespace {

TEST(CandumpLog, ParsesCanUtilsLines) {
  CandumpRecord r;
  ASSERT_EQ(parse_candump_line("(1436509052.249713) vcan0 12345678#DEADBEEF\n", r), CandumpError::kOk);
  EXPECT_EQ(r.stamp_us, 1436509052249713LL);
  EXPECT_EQ(r.iface, "vcan0");
  EXPECT_TRUE(r.frame.extended());
  EXPECT_EQ(r.frame.id, 0x12345678U);
  ASSERT_EQ(r.frame.len, 4);
  EXPECT_EQ(r.frame.data[0], 0xDE);
  EXPECT_EQ(r.frame.data[3], 0xEF);
  ASSERT_EQ(parse_candump_line("(0000000001.000001) can1 123#", r), CandumpError::kOk);
  EXPECT_FALSE(r.frame.extended());
  EXPECT_EQ(r.frame.len, 0);
  ASSERT_EQ(parse_candump_line("(0000000001.000001) can1 7FF#R", r), CandumpError::kOk);
  EXPECT_TRUE(r.frame.remote());
  ASSERT_EQ(parse_candump_line("(0000000001.000001) can1 20000040#0000000000000000", r), CandumpError::kOk);
  EXPECT_TRUE(r.frame.error());
  EXPECT_EQ(r.frame.id, 0x40U);  // CAN_ERR_BUSOFF class
}

TEST(CandumpLog, FormatsLikeCandump) {
  CanFrame f;
  f.id = 0x1004060A;
  f.len = 8;
  f.data = {0xe8, 0x0f, 0x40, 0x7b, 0x82, 0xe8, 0x0f, 0xc0};
  std::array<char, kCandumpMaxLine> buf{};
  std::size_t len = 0;
  ASSERT_EQ(format_candump_line(1436509052249713LL, "vcan0", f, buf, len), CandumpError::kOk);
  EXPECT_EQ(std::string(buf.data(), len), "(1436509052.249713) vcan0 1004060A#E80F407B82E80FC0\n");
  CanFrame s;
  s.flags = 0;
  s.id = 0x12;
  s.len = 1;
  s.data[0] = 0x5;
  ASSERT_EQ(format_candump_line(7, "can0", s, buf, len), CandumpError::kOk);
  EXPECT_EQ(std::string(buf.data(), len), "(0000000000.000007) can0 012#05\n");
}

TEST(CandumpLog, RoundTripsEveryLength) {
  for (std::uint8_t n = 0; n <= 8; ++n) {
    CanFrame f;
    f.id = 0x1ABCDEF0U + n;
    f.len = n;
    for (std::uint8_t i = 0; i < n; ++i) f.data[i] = static_cast<std::uint8_t>(0x11 * i + n);
    std::array<char, kCandumpMaxLine> buf{};
    std::size_t len = 0;
    ASSERT_EQ(format_candump_line(123456789, "vcan0", f, buf, len), CandumpError::kOk);
    CandumpRecord r;
    ASSERT_EQ(parse_candump_line(std::string_view(buf.data(), len), r), CandumpError::kOk);
    EXPECT_TRUE(r.frame.same_frame(f));
    EXPECT_EQ(r.stamp_us, 123456789);
  }
}

TEST(CandumpLog, StampsPastTheNanosecondRangeAreRefused) {
  // The frame's stamp is in ns (int64): the last second that fits is 9223372036 (2262-04-11).
  CandumpRecord r;
  ASSERT_EQ(parse_candump_line("(9223372036.854775) can0 123#00", r), CandumpError::kOk);
  EXPECT_EQ(r.frame.stamp_ns, 9223372036854775000);
  EXPECT_EQ(parse_candump_line("(9223372036.854776) can0 123#00", r), CandumpError::kBadTimestamp);
  EXPECT_EQ(parse_candump_line("(9223372037.000000) can0 123#00", r), CandumpError::kBadTimestamp);
  EXPECT_EQ(parse_candump_line("(999999999999999999.999999) can0 123#00", r), CandumpError::kBadTimestamp);
}

TEST(CandumpLog, MalformedLinesAreTyped) {
  CandumpRecord r;
  EXPECT_EQ(parse_candump_line("", r), CandumpError::kEmpty);
  EXPECT_EQ(parse_candump_line("# comment", r), CandumpError::kEmpty);
  EXPECT_EQ(parse_candump_line("1436509052.249713 vcan0 123#00", r), CandumpError::kBadTimestamp);
  EXPECT_EQ(parse_candump_line("(1436509052.2497) vcan0 123#00", r), CandumpError::kBadTimestamp);
  EXPECT_EQ(parse_candump_line("(14365x9052.249713) vcan0 123#00", r), CandumpError::kBadTimestamp);
  EXPECT_EQ(parse_candump_line("(1436509052.249713)vcan0 123#00", r), CandumpError::kBadInterface);
  EXPECT_EQ(parse_candump_line("(1436509052.249713) vcan0", r), CandumpError::kBadInterface);
  EXPECT_EQ(parse_candump_line("(1436509052.249713) vcan0 1234#00", r), CandumpError::kBadId);
  EXPECT_EQ(parse_candump_line("(1436509052.249713) vcan0 8FF#00", r), CandumpError::kBadId);
  EXPECT_EQ(parse_candump_line("(1436509052.249713) vcan0 1G3#00", r), CandumpError::kBadId);
  EXPECT_EQ(parse_candump_line("(1436509052.249713) vcan0 123 00", r), CandumpError::kBadId);
  EXPECT_EQ(parse_candump_line("(1436509052.249713) vcan0 123#0", r), CandumpError::kBadData);
  EXPECT_EQ(parse_candump_line("(1436509052.249713) vcan0 123#0Z", r), CandumpError::kBadData);
  EXPECT_EQ(parse_candump_line("(1436509052.249713) vcan0 123#000102030405060708", r), CandumpError::kBadData);
  EXPECT_EQ(parse_candump_line("(1436509052.249713) vcan0 123##1AA", r), CandumpError::kCanFd);
  std::array<char, 10> small{};
  std::size_t len = 0;
  EXPECT_EQ(format_candump_line(0, "vcan0", CanFrame{}, small, len), CandumpError::kOutputTooSmall);
}

}  // namespace
}  // namespace irbl::hal
