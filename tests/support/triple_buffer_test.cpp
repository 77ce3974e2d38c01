// TripleBuffer: a reader in another thread never sees a torn value and sees values in order.
#include "irbl/support/triple_buffer.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>

namespace {

struct Payload {
  std::uint64_t seq = 0;
  std::uint64_t words[15] = {};  // all equal to seq when not torn
};

TEST(TripleBuffer, LatestValueNeverTornAndMonotonic) {
  static irbl::TripleBuffer<Payload> tb;
  constexpr std::uint64_t kWrites = 200000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kWrites; ++i) {
      Payload& p = tb.write_slot();
      p.seq = i;
      for (auto& w : p.words) w = i;
      tb.publish();
    }
    done.store(true);
  });
  std::uint64_t last = 0, torn = 0, backwards = 0, reads = 0;
  for (;;) {
    const bool finished = done.load();  // read before update(): a final publish is still seen
    if (tb.update()) {
      const Payload& p = tb.read();
      ++reads;
      for (auto w : p.words) torn += (w != p.seq);
      backwards += (p.seq <= last);
      last = p.seq;
    } else if (finished) {
      break;
    }
  }
  writer.join();
  EXPECT_EQ(last, kWrites);  // the final value is always delivered
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_GT(reads, 0u);
}

TEST(TripleBuffer, UpdateReportsFreshness) {
  irbl::TripleBuffer<int> tb;
  EXPECT_FALSE(tb.update());
  EXPECT_EQ(tb.read(), 0);
  tb.write_slot() = 5;
  tb.publish();
  tb.write_slot() = 6;
  tb.publish();
  EXPECT_TRUE(tb.update());
  EXPECT_EQ(tb.read(), 6);  // latest wins
  EXPECT_FALSE(tb.update());
  EXPECT_EQ(tb.read(), 6);
}

}  // namespace
