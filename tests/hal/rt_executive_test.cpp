// RtExecutive on real threads. Functional checks (bad groups and tasks refused, dividers, an
// overrunning task seen as consecutive deadline misses) hold on any host; the run count against the
// period is a wall-clock bound and sits in the RtExecutiveTiming suite (timing label, release only).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "irbl/hal/linux/rt_executive.hpp"

namespace {

using irbl::hal::RateGroupConfig;
using irbl::hal::linux_backend::RtExecutive;

struct CountingTask : irbl::hal::Task {
  std::atomic<std::uint64_t> runs{0};
  std::int64_t busy_ns = 0;
  void run(std::int64_t now_ns) override {
    runs.fetch_add(1);
    if (busy_ns > 0) {
      timespec ts{};
      do {
        clock_gettime(CLOCK_MONOTONIC, &ts);
      } while (static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec - now_ns < busy_ns);
    }
  }
};

TEST(RtExecutive, RefusesBadGroupsAndTasks) {
  RtExecutive ex;
  CountingTask t;
  EXPECT_EQ(ex.add_group(RateGroupConfig{"bad", 0, 0, 0, -1}), -1) << "a zero period";
  EXPECT_FALSE(ex.add_task(7, t, "bad", 1, 0)) << "a group that does not exist";
  const int g = ex.add_group(RateGroupConfig{"ok", 5'000'000, 4'000'000, 0, -1});
  ASSERT_GE(g, 0);
  EXPECT_FALSE(ex.add_task(g, t, "div0", 0, 0)) << "a divider of 0";
}

// Counts that follow from the executive's rules whatever the host's load: a divider-5 task runs
// on cycles 0, 5, 10, ...; a task that always overruns is a miss on every cycle it ran after the first.
TEST(RtExecutive, DividersAndOverrunsAreCounted) {
  RtExecutive ex;
  CountingTask fast, slow_div, overrun;
  overrun.busy_ns = 30'000'000;  // 30 ms work in a 10 ms period: every cycle misses
  const int g0 = ex.add_group(RateGroupConfig{"fast", 5'000'000, 4'000'000, 0, -1});
  const int g1 = ex.add_group(RateGroupConfig{"over", 10'000'000, 8'000'000, 0, -1});
  ASSERT_GE(g0, 0);
  ASSERT_GE(g1, 0);
  ASSERT_TRUE(ex.add_task(g0, fast, "fast", 1, 4'000'000));
  ASSERT_TRUE(ex.add_task(g0, slow_div, "fast/5", 5, 4'000'000));
  ASSERT_TRUE(ex.add_task(g1, overrun, "over", 1, 8'000'000));
  ex.start();
  while (overrun.runs.load() < 3 || fast.runs.load() < 10) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ex.stop();
  EXPECT_EQ(slow_div.runs.load(), (fast.runs.load() + 4) / 5);
  EXPECT_GE(ex.group(1).perf.missed_wakeups(), overrun.runs.load() - 1);
  EXPECT_GE(ex.consecutive_misses(1), overrun.runs.load() - 1);
  EXPECT_EQ(ex.deadline_misses(1), overrun.runs.load()) << "every cycle of it";
  EXPECT_EQ(ex.max_consecutive_misses(1), ex.consecutive_misses(1)) << "one run of misses, never broken";
  EXPECT_GE(ex.group(1).perf.overruns(), 1u);
  EXPECT_EQ(ex.group(0).tasks[0].perf.runs(), fast.runs.load());
}

// 600 ms at 5 ms: about 116 cycles after the start offset; the bounds allow a loaded host.
TEST(RtExecutiveTiming, RunCountFollowsThePeriod) {
  RtExecutive ex;
  CountingTask fast;
  const int g0 = ex.add_group(RateGroupConfig{"fast", 5'000'000, 4'000'000, 0, -1});
  ASSERT_GE(g0, 0);
  ASSERT_TRUE(ex.add_task(g0, fast, "fast", 1, 4'000'000));
  ex.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ex.stop();
  EXPECT_GT(fast.runs.load(), 60u);
  EXPECT_LT(fast.runs.load(), 130u);
}

}  // namespace
