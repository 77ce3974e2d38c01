#include "irbl/support/init_arena.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>

namespace {

using irbl::ArenaStatus;
using irbl::InitArena;

TEST(InitArena, AlignsAndRefusesWhenExhaustedOrSealed) {
  alignas(64) static std::array<std::byte, 1024> block{};
  InitArena arena{block};
  auto* c = arena.allocate<char>(3);
  ASSERT_NE(c, nullptr);
  auto* d = arena.allocate<double>(10);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(d) % alignof(double), 0u);
  EXPECT_EQ(d[9], 0.0);  // value-initialised
  EXPECT_GE(arena.used(), 3u + 80u);
  EXPECT_EQ(arena.allocate<double>(1000), nullptr);
  EXPECT_EQ(arena.last_status(), ArenaStatus::kExhausted);
  EXPECT_EQ(arena.allocate_bytes(8, 3), nullptr);
  EXPECT_EQ(arena.last_status(), ArenaStatus::kBadAlignment);
  arena.seal();
  EXPECT_EQ(arena.allocate<int>(1), nullptr);
  EXPECT_EQ(arena.last_status(), ArenaStatus::kSealed);
  EXPECT_EQ(arena.failures(), 3u);
}

TEST(InitArena, NoOverlapBetweenBlocks) {
  alignas(16) static std::array<std::byte, 4096> block{};
  InitArena arena{block};
  std::uint32_t* prev = nullptr;
  for (int i = 0; i < 10; ++i) {
    auto* p = arena.allocate<std::uint32_t>(25);
    ASSERT_NE(p, nullptr);
    if (prev) {
      EXPECT_GE(reinterpret_cast<std::byte*>(p), reinterpret_cast<std::byte*>(prev + 25));
    }
    for (int k = 0; k < 25; ++k) p[k] = static_cast<std::uint32_t>(i);
    prev = p;
  }
}

}  // namespace
