// PerfCounter percentiles against an exact sort of the same samples (the oracle).
#include "irbl/support/perf_counter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "alloc_guard.hpp"

namespace {

TEST(PerfCounter, PercentilesWithinOneBinOfExactSort) {
  std::mt19937 rng(42);
  std::lognormal_distribution<double> dist(4.0, 1.0);  // ~55 us median, long tail
  irbl::PerfCounter pc("t", 10'000'000, 200'000);
  std::vector<std::int64_t> samples;
  for (int i = 0; i < 20000; ++i) {
    const auto ns = static_cast<std::int64_t>(dist(rng) * 1000.0);
    samples.push_back(ns);
  }
  {
    irbl::test::AllocGuard guard;
    for (auto ns : samples) pc.record(ns, 0, 0);
    EXPECT_EQ(guard.allocations(), 0u);
  }
  std::sort(samples.begin(), samples.end());
  for (double q : {0.5, 0.9, 0.99}) {
    const std::int64_t exact = samples[static_cast<std::size_t>(q * static_cast<double>(samples.size() - 1))];
    const std::int64_t got = pc.percentile_ns(q);
    const std::int64_t bin = exact < 1'024'000 ? 1000 : 64'000;
    EXPECT_GE(got, exact) << q;
    EXPECT_LE(got, exact + bin) << q;
  }
  EXPECT_EQ(pc.max_ns(), samples.back());
  EXPECT_EQ(pc.min_ns(), samples.front());
  const auto over = std::count_if(samples.begin(), samples.end(), [](std::int64_t s) { return s > 200'000; });
  EXPECT_EQ(pc.overruns(), static_cast<std::uint64_t>(over));
}

TEST(PerfCounter, CountsMissedWakeupsAndJitter) {
  irbl::PerfCounter pc("t", 1'000'000, 500'000);
  pc.record(100'000, -3'000, 0);
  pc.record(900'000, 12'000, 2);
  EXPECT_EQ(pc.runs(), 2u);
  EXPECT_EQ(pc.overruns(), 1u);
  EXPECT_EQ(pc.missed_wakeups(), 2u);
  EXPECT_EQ(pc.max_jitter_ns(), 12'000);
  EXPECT_EQ(pc.mean_ns(), 500'000);
  EXPECT_EQ(pc.percentile_ns(0.0), 101'000);
}

// Wake-up latency percentiles (as cyclictest reports them) against an exact sort of |latency|:
// late and early wake-ups count by their size, independently of the execution times.
TEST(PerfCounter, WakeLatencyPercentilesWithinOneBinOfExactSort) {
  std::mt19937 rng(7);
  std::exponential_distribution<double> late(1.0 / 30.0);  // ~30 us mean latency, some spikes
  std::uniform_int_distribution<int> sign(0, 9);
  irbl::PerfCounter pc("t", 2'500'000, 1'000'000);
  std::vector<std::int64_t> lat;
  for (int i = 0; i < 20000; ++i) {
    auto ns = static_cast<std::int64_t>(late(rng) * 1000.0);
    if (i % 997 == 0) ns += 3'000'000;  // a rare multi-millisecond stall
    const std::int64_t signed_ns = sign(rng) == 0 ? -ns : ns;
    pc.record(50'000, signed_ns, 0);
    lat.push_back(ns);
  }
  std::sort(lat.begin(), lat.end());
  for (double q : {0.5, 0.99, 0.999}) {
    const std::int64_t exact = lat[static_cast<std::size_t>(q * static_cast<double>(lat.size() - 1))];
    const std::int64_t got = pc.wake_percentile_ns(q);
    const std::int64_t bin = exact < 1'024'000 ? 1000 : 64'000;
    EXPECT_GE(got, exact) << q;
    EXPECT_LE(got, exact + bin) << q;
  }
  EXPECT_EQ(pc.max_jitter_ns(), lat.back());
  EXPECT_EQ(pc.wake_percentile_ns(1.0), lat.back());
  EXPECT_EQ(pc.percentile_ns(0.5), 50'000);  // the execution histogram is a separate one
}

}  // namespace
