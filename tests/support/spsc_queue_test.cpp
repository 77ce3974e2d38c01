// Two-thread stress of the SPSC queue: every item arrives exactly once and in order.
#include "irbl/support/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

namespace {

using irbl::ContainerStatus;

struct Item {
  std::uint64_t seq;
  std::uint64_t check;  // derived from seq, catches torn or stale slots
};

TEST(SpscQueue, TwoThreadsEveryItemOnceInOrder) {
  constexpr std::uint64_t kItems = 300000;
  static irbl::SpscQueue<Item, 64> q;  // static: 64-byte-aligned members, off the test's stack
  std::atomic<bool> start{false};
  std::uint64_t full_seen = 0;

  std::thread producer([&] {
    while (!start.load()) {
    }
    for (std::uint64_t i = 0; i < kItems;) {
      if (q.try_push(Item{i, i * 2654435761u + 7}) == ContainerStatus::kOk) {
        ++i;
      } else {
        ++full_seen;
        std::this_thread::yield();
      }
    }
  });

  start.store(true);
  std::uint64_t expected = 0;
  std::uint64_t errors = 0;
  while (expected < kItems) {
    Item it{};
    if (q.try_pop(it) == ContainerStatus::kOk) {
      if (it.seq != expected || it.check != it.seq * 2654435761u + 7) ++errors;
      ++expected;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
  Item extra{};
  EXPECT_EQ(q.try_pop(extra), ContainerStatus::kEmpty);
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(expected, kItems);
}

TEST(SpscQueue, FullAndEmptyAreTyped) {
  irbl::SpscQueue<int, 4> q;
  int out = 0;
  EXPECT_EQ(q.try_pop(out), ContainerStatus::kEmpty);
  for (int i = 0; i < 4; ++i) ASSERT_EQ(q.try_push(i), ContainerStatus::kOk);  // all N slots usable
  EXPECT_EQ(q.try_push(99), ContainerStatus::kFull);
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(q.try_pop(out), ContainerStatus::kOk);
    EXPECT_EQ(out, i);
  }
  EXPECT_EQ(q.try_pop(out), ContainerStatus::kEmpty);
}

}  // namespace
