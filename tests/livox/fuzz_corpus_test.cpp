// The packet fuzzer's seed corpus (tests/fuzz/corpus/livox_packet, made by tests/fuzz/gen_corpus.py
// with Python's struct + zlib, an independent encoder): the valid seeds parse to what their file
// name says (the generator names them by type and point count), the bad ones are rejected. The
// fuzz entry point itself replays the corpus in the ctest fuzz_livox_packet_corpus.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "irbl/hal/livox/packet_parser.hpp"

namespace fs = std::filesystem;
using namespace irbl::hal::livox;

namespace {
std::vector<std::uint8_t> read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

TEST(LivoxFuzzCorpus, ValidSeedsParseAndBadSeedsAreRejected) {
  const fs::path dir = IRBL_LIVOX_CORPUS_DIR;
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  std::size_t files = 0, valid = 0;
  auto pkt = std::make_unique<ParsedPacket>();
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::vector<std::uint8_t> b = read_all(e.path());
    ++files;
    const std::string name = e.path().filename().string();
    // valid_t<type>_n<count>_...: a well-formed packet with a correct CRC
    if (name.rfind("valid_t", 0) == 0) {
      ++valid;
      ASSERT_EQ(parse_packet(b, CrcMode::kRequire, *pkt), ParseStatus::kOk) << name;
      std::size_t end = 0;
      const unsigned long type = std::stoul(name.substr(7), &end);  // decimal: 17 is 0x11
      EXPECT_EQ(pkt->header.data_type, type) << name;
      const std::size_t n = std::stoul(name.substr(7 + end + 2));
      EXPECT_EQ(pkt->count, pkt->is_imu() ? 0u : n) << name;
    } else if (name.rfind("bad_", 0) == 0) {
      EXPECT_NE(parse_packet(b, CrcMode::kRequire, *pkt), ParseStatus::kOk) << name;
    }
  }
  EXPECT_GE(files, 10u);
  EXPECT_GE(valid, 4u);
}
