// LockstepExecutive on simulated time: exact run counts and times per period and divider, the
// order of cycles due at one instant, the clock at each deadline, and the RT executive's deadline
// accounting for an injected overrun (the oracle: the skip rule worked by hand in each comment).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "irbl/hal/sim/lockstep_executive.hpp"
#include "irbl/hal/sim/sim_clock.hpp"

namespace {

using irbl::hal::RateGroupConfig;
using irbl::hal::sim::LockstepExecutive;
using irbl::hal::sim::SimClock;

struct Recorder : irbl::hal::Task {
  Recorder(const SimClock& c, std::vector<std::string>* l, const char* n) : clock(&c), log(l), name(n) {}
  const SimClock* clock;
  std::vector<std::string>* log;
  const char* name;
  std::vector<std::int64_t> times;
  void run(std::int64_t now_ns) override {
    EXPECT_EQ(now_ns, clock->now_ns()) << "the clock stands at the deadline";
    times.push_back(now_ns);
    if (log) log->push_back(name + std::string("@") + std::to_string(now_ns / 1'000'000));
  }
};

TEST(LockstepExecutive, RunsEveryCycleAtItsDeadlineInAddOrder) {
  SimClock clock;
  LockstepExecutive ex(clock);
  std::vector<std::string> log;
  Recorder slow(clock, &log, "slow"), every(clock, &log, "fast"), div3(clock, &log, "fast/3");
  const int g_slow = ex.add_group(RateGroupConfig{"slow", 10'000'000, 0, 0, -1});
  const int g_fast = ex.add_group(RateGroupConfig{"fast", 5'000'000, 0, 0, -1});
  ASSERT_TRUE(ex.add_task(g_slow, slow, "slow", 1, 0));
  ASSERT_TRUE(ex.add_task(g_fast, every, "fast", 1, 0));
  ASSERT_TRUE(ex.add_task(g_fast, div3, "fast/3", 3, 0));
  EXPECT_FALSE(ex.add_task(5, slow, "bad", 1, 0));
  EXPECT_FALSE(ex.add_task(g_fast, slow, "bad", 0, 0));
  EXPECT_EQ(ex.add_group(RateGroupConfig{"bad", 0, 0, 0, -1}), -1);

  ex.run_until(20'000'000);
  EXPECT_EQ(clock.now_ns(), 20'000'000);
  // Deadlines 0, 10, 20 ms and 0, 5, ..., 20 ms, inclusive; the slow group (added first) leads on ties.
  const std::vector<std::string> want{"slow@0", "fast@0", "fast/3@0", "fast@5", "slow@10", "fast@10",
                                      "fast@15", "fast/3@15", "slow@20", "fast@20"};
  EXPECT_EQ(log, want);
  EXPECT_EQ(ex.task_perf(1, 1).runs(), 2u);
  EXPECT_EQ(ex.group_perf(1).runs(), 5u);
  // Continues where it stopped; once init is done it allocates nothing.
  log.reserve(1000);
  slow.times.reserve(1000);
  every.times.reserve(1000);
  div3.times.reserve(1000);
  {
    irbl::test::AllocGuard guard;
    ex.run_until(1'000'000'000);
    EXPECT_EQ(guard.allocations(), 0u);
  }
  EXPECT_EQ(every.times.size(), 201u);
  EXPECT_EQ(slow.times.size(), 101u);
  EXPECT_EQ(div3.times.size(), 67u);  // cycles 0, 3, ..., 198
  EXPECT_EQ(ex.consecutive_misses(0), 0u);
  EXPECT_EQ(ex.add_group(RateGroupConfig{"late", 1'000'000, 0, 0, -1}), -1) << "groups are fixed once running";
}

TEST(LockstepExecutive, InjectedOverrunMissesAndSkipsLikeTheRtExecutive) {
  SimClock clock;
  LockstepExecutive ex(clock);
  Recorder t(clock, nullptr, "t");
  const int g = ex.add_group(RateGroupConfig{"g", 10'000'000, 4'000'000, 0, -1});
  ASSERT_TRUE(ex.add_task(g, t, "t", 1, 4'000'000));
  // From 30 ms to 60 ms every cycle takes 25 ms: cycle 30 ends at 55, so the boundaries 40 and 50
  // are skipped (2 missed) and the next runs at 60; that one is outside the window, on time.
  ASSERT_TRUE(ex.inject_overrun(0, 30'000'000, 60'000'000, 25'000'000));
  EXPECT_FALSE(ex.inject_overrun(3, 0, 1, 1));
  ex.run_until(100'000'000);
  const std::vector<std::int64_t> want{0, 10'000'000, 20'000'000, 30'000'000, 60'000'000, 70'000'000,
                                       80'000'000, 90'000'000, 100'000'000};
  EXPECT_EQ(t.times, want);
  EXPECT_EQ(ex.deadline_misses(0), 1u);
  EXPECT_EQ(ex.consecutive_misses(0), 0u) << "good cycles reset the run";
  EXPECT_EQ(ex.group_perf(0).missed_wakeups(), 2u);
  EXPECT_EQ(ex.group_perf(0).overruns(), 1u);
  EXPECT_EQ(ex.group_perf(0).max_ns(), 25'000'000);

  // A cost inside the period but over the budget is a miss without a skip; in a row they add up.
  ASSERT_TRUE(ex.inject_overrun(0, 110'000'000, 140'000'000, 6'000'000));
  ex.run_until(130'000'000);
  EXPECT_EQ(ex.consecutive_misses(0), 3u);  // 110, 120, 130
  EXPECT_EQ(t.times.back(), 130'000'000);
  ex.run_until(140'000'000);
  EXPECT_EQ(ex.consecutive_misses(0), 0u);
  EXPECT_EQ(ex.deadline_misses(0), 1u + 3u);
  EXPECT_EQ(ex.max_consecutive_misses(0), 3u) << "the longest run is kept";
}

}  // namespace
