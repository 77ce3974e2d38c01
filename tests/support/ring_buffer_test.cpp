// RingBuffer against std::deque as the oracle.
#include "irbl/support/ring_buffer.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <random>

namespace {

using irbl::ContainerStatus;

TEST(RingBuffer, RandomOpsMatchStdDeque) {
  constexpr std::size_t kCap = 13;
  for (std::uint32_t seed = 1; seed <= 50; ++seed) {
    std::mt19937 rng(seed);
    irbl::RingBuffer<int, kCap> ring;
    std::deque<int> ref;
    std::uint64_t dropped = 0;
    for (int step = 0; step < 3000; ++step) {
      const int op = static_cast<int>(rng() % 4);
      const int v = static_cast<int>(rng());
      if (op == 0) {
        const ContainerStatus s = ring.push(v);
        if (ref.size() < kCap) {
          ASSERT_EQ(s, ContainerStatus::kOk);
          ref.push_back(v);
        } else {
          ASSERT_EQ(s, ContainerStatus::kFull);
        }
      } else if (op == 1) {
        ring.push_overwrite(v);
        if (ref.size() == kCap) {
          ref.pop_front();
          ++dropped;
        }
        ref.push_back(v);
      } else {
        int out = 0;
        const ContainerStatus s = ring.pop(out);
        if (ref.empty()) {
          ASSERT_EQ(s, ContainerStatus::kEmpty);
        } else {
          ASSERT_EQ(s, ContainerStatus::kOk);
          ASSERT_EQ(out, ref.front());
          ref.pop_front();
        }
      }
      ASSERT_EQ(ring.size(), ref.size());
      ASSERT_EQ(ring.overwritten(), dropped);
      for (std::size_t i = 0; i < ref.size(); ++i) ASSERT_EQ(*ring.at(i), ref[i]);
      ASSERT_EQ(ring.at(ref.size()), nullptr);
      if (!ref.empty()) {
        ASSERT_EQ(*ring.newest(), ref.back());
      }
    }
  }
}

}  // namespace
