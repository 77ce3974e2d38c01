// SensorClock: the first sample anchors the offset, latency inside the window passes, a lone late
// or corrupt stamp is suspect and moves nothing, `confirm` agreeing suspects are a step that keeps
// the latency seen before it, and stamps at the int64 ends neither overflow nor step.
#include <gtest/gtest.h>

#include <limits>

#include "irbl/hal/sensor_clock.hpp"

namespace irbl::hal {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr SensorClockLimits kLim{100 * kMs, 5 * kMs, 10 * kMs, 3};

TEST(SensorClock, FirstSampleAnchorsAndLatencyPasses) {
  SensorClock c(kLim);
  EXPECT_FALSE(c.anchored());
  EXPECT_EQ(c.observe(5'000 * kMs, 1'000 * kMs), SensorTime::kOk);
  EXPECT_EQ(c.offset_ns(), -4'000 * kMs);
  EXPECT_EQ(c.to_host(5'010 * kMs), 1'010 * kMs);
  EXPECT_EQ(c.observe(5'010 * kMs, 1'010 * kMs + 100 * kMs), SensorTime::kOk) << "exactly max_late";
  EXPECT_EQ(c.observe(5'020 * kMs, 1'020 * kMs - 5 * kMs), SensorTime::kOk) << "exactly max_early";
  EXPECT_EQ(c.steps(), 0U);
}

TEST(SensorClock, LoneLateStampIsSuspectAndMovesNothing) {
  SensorClock c(kLim, /*anchored=*/true, 0);
  EXPECT_EQ(c.observe(1'000 * kMs, 1'001 * kMs), SensorTime::kOk);
  EXPECT_EQ(c.observe(1'000 * kMs, 1'300 * kMs), SensorTime::kSuspect);
  EXPECT_EQ(c.observe(1'000 * kMs, 1'301 * kMs), SensorTime::kSuspect);
  EXPECT_EQ(c.observe(1'302 * kMs, 1'303 * kMs), SensorTime::kOk) << "back on the clock: the run is broken";
  EXPECT_EQ(c.observe(1'000 * kMs, 1'304 * kMs), SensorTime::kSuspect);
  EXPECT_EQ(c.offset_ns(), 0);
  EXPECT_EQ(c.steps(), 0U);
  EXPECT_EQ(c.suspects(), 3U);
}

TEST(SensorClock, SuspectsThatDisagreeAreNoStep) {
  SensorClock c(kLim, true, 0);
  EXPECT_EQ(c.observe(0, 1 * kMs), SensorTime::kOk);
  EXPECT_EQ(c.observe(2'000 * kMs, 10 * kMs), SensorTime::kSuspect);  // 2 s ahead
  EXPECT_EQ(c.observe(-3'000 * kMs, 12 * kMs), SensorTime::kSuspect);  // 3 s behind
  EXPECT_EQ(c.observe(2'000 * kMs + 14 * kMs, 14 * kMs), SensorTime::kSuspect);
  EXPECT_EQ(c.observe(2'000 * kMs + 16 * kMs, 16 * kMs), SensorTime::kSuspect);
  EXPECT_EQ(c.steps(), 0U) << "two in a row agree so far, three are needed";
}

// Forward: the sender's clock jumps 2 s ahead; the third message re-anchors with the 1 ms latency
// the stream had, and what follows maps back onto our clock.
TEST(SensorClock, ForwardStepReanchorsKeepingTheLatency) {
  SensorClock c(kLim, true, 0);
  for (int i = 0; i < 10; ++i) ASSERT_EQ(c.observe(i * 10 * kMs, i * 10 * kMs + kMs), SensorTime::kOk);
  const std::int64_t step = 2'000 * kMs;
  EXPECT_EQ(c.observe(100 * kMs + step, 101 * kMs), SensorTime::kSuspect);
  EXPECT_EQ(c.observe(110 * kMs + step, 111 * kMs), SensorTime::kSuspect);
  EXPECT_EQ(c.observe(120 * kMs + step, 121 * kMs), SensorTime::kStepped);
  EXPECT_EQ(c.steps(), 1U);
  EXPECT_EQ(c.last_step_ns(), step);
  EXPECT_EQ(c.offset_ns(), -step);
  EXPECT_EQ(c.observe(130 * kMs + step, 131 * kMs), SensorTime::kOk);
  EXPECT_EQ(c.to_host(130 * kMs + step), 130 * kMs);
}

TEST(SensorClock, BackwardStepReanchors) {
  SensorClock c(kLim, true, 0);
  ASSERT_EQ(c.observe(1'000 * kMs, 1'000 * kMs), SensorTime::kOk);
  const std::int64_t step = -300 * kMs;  // beyond max_late: 300 ms "old" at arrival
  EXPECT_EQ(c.observe(1'010 * kMs + step, 1'010 * kMs), SensorTime::kSuspect);
  EXPECT_EQ(c.observe(1'020 * kMs + step, 1'020 * kMs), SensorTime::kSuspect);
  EXPECT_EQ(c.observe(1'030 * kMs + step, 1'030 * kMs), SensorTime::kStepped);
  EXPECT_EQ(c.last_step_ns(), step);
  EXPECT_EQ(c.to_host(1'040 * kMs + step), 1'040 * kMs);
}

TEST(SensorClock, StampsAtTheInt64EndsNeitherOverflowNorStep) {
  SensorClock c(kLim, true, 0);
  ASSERT_EQ(c.observe(1'000 * kMs, 1'000 * kMs), SensorTime::kOk);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(c.observe(std::numeric_limits<std::int64_t>::min(), 1'000 * kMs), SensorTime::kSuspect);
  }
  EXPECT_EQ(c.steps(), 0U);
  SensorClock u(kLim);  // unanchored: a first stamp that cannot be anchored
  EXPECT_EQ(u.observe(std::numeric_limits<std::int64_t>::min(), 1'000 * kMs), SensorTime::kSuspect);
  EXPECT_FALSE(u.anchored());
  SensorClock far(kLim, true, std::numeric_limits<std::int64_t>::max() - 10);
  EXPECT_EQ(far.to_host(100), std::numeric_limits<std::int64_t>::max()) << "saturates";
}

}  // namespace
}  // namespace irbl::hal
