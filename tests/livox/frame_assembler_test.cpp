// Frame assembler: 100 ms windows aligned in sensor time, pool exhaustion and late points are
// counted, and the gyro de-skew undoes a known constant-rate rotation (analytic oracle).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "alloc_guard.hpp"
#include "irbl/hal/livox/frame_assembler.hpp"

using namespace irbl::hal::livox;
using irbl::hal::LidarFrame;

namespace {
constexpr std::int64_t kMs = 1'000'000;
Point pt(std::int64_t t, float x = 1.0f) { return Point{x, 2.0f, 3.0f, 9, 1, t}; }
}  // namespace

TEST(LivoxFrameAssembler, WindowsAlignedInSensorTime) {
  auto fa = std::make_unique<FrameAssembler>(100 * kMs);
  std::vector<Point> pts;
  for (int i = 0; i < 250; ++i) pts.push_back(pt(1'050 * kMs + i * kMs));  // 1.050 .. 1.299 s
  fa->add_points(pts);
  // 1.05-1.1 (50 pts) and 1.1-1.2 (100 pts) are complete; 1.2-1.3 is open.
  const LidarFrame* f = fa->acquire_next_frame();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->stamp_ns, 1'000 * kMs);
  EXPECT_EQ(f->count, 50u);
  EXPECT_EQ(f->points[0].dt_ns, 50 * kMs);
  fa->release_frame(f);
  f = fa->acquire_next_frame();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->stamp_ns, 1'100 * kMs);
  EXPECT_EQ(f->count, 100u);
  EXPECT_EQ(f->points[99].dt_ns, 99 * kMs);
  EXPECT_FLOAT_EQ(f->points[5].y, 2.0f);
  EXPECT_EQ(f->points[5].reflectivity, 9);
  fa->release_frame(f);
  EXPECT_EQ(fa->acquire_next_frame(), nullptr);
  fa->flush();
  f = fa->acquire_frame();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->count, 100u);
  fa->release_frame(f);
  EXPECT_EQ(fa->counters().frames_published, 3u);
}

TEST(LivoxFrameAssembler, TimeOffsetMapsStamps) {
  auto fa = std::make_unique<FrameAssembler>(100 * kMs);
  fa->set_time_offset(-5);
  const Point p[2] = {pt(0), pt(100 * kMs)};
  fa->add_points(p);
  const LidarFrame* f = fa->acquire_frame();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->stamp_ns, -5);
  fa->release_frame(f);
}

TEST(LivoxFrameAssembler, PoolExhaustionAndLatePointsAreCounted) {
  auto fa = std::make_unique<FrameAssembler>(100 * kMs);
  // Consumer never releases: pool of kPool frames, then windows find no buffer.
  for (std::size_t w = 0; w < FrameAssembler::kPool + 3; ++w) {
    const Point p[2] = {pt(static_cast<std::int64_t>(w) * 100 * kMs), pt(static_cast<std::int64_t>(w) * 100 * kMs + 1)};
    fa->add_points(p);
  }
  const AssemblerCounters& c = fa->counters();
  // Window kPool+2 is open without a buffer; kPool .. kPool+2 found none.
  EXPECT_EQ(c.frames_published, FrameAssembler::kPool);
  EXPECT_EQ(c.frames_no_buffer, 3u);
  EXPECT_EQ(c.points_no_buffer, 6u);
  // Release one: the next window gets it back.
  const LidarFrame* f = fa->acquire_next_frame();
  ASSERT_NE(f, nullptr);
  fa->release_frame(f);
  const Point next[1] = {pt(static_cast<std::int64_t>(FrameAssembler::kPool + 3) * 100 * kMs)};
  fa->add_points(next);
  // 0.5 s behind the open window: late, not a reset (that takes more than 1 s)
  const Point late[1] = {pt(static_cast<std::int64_t>(FrameAssembler::kPool + 3) * 100 * kMs - 500 * kMs)};
  fa->add_points(late);
  EXPECT_EQ(c.points_late, 1u);
  fa->flush();
  EXPECT_EQ(c.frames_published, FrameAssembler::kPool + 1);
  // acquire_frame returns the newest and recycles the others.
  f = fa->acquire_frame();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->stamp_ns, static_cast<std::int64_t>(FrameAssembler::kPool + 3) * 100 * kMs);
  EXPECT_EQ(c.frames_superseded, FrameAssembler::kPool - 1);
  fa->release_frame(f);
}

TEST(LivoxFrameAssembler, FullFrameCountsDrops) {
  auto fa = std::make_unique<FrameAssembler>(100 * kMs);
  std::vector<Point> pts(irbl::cap::kMaxScanPoints + 10, pt(0));
  fa->add_points(pts);
  fa->flush();
  const LidarFrame* f = fa->acquire_frame();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->count, irbl::cap::kMaxScanPoints);
  EXPECT_EQ(f->dropped, 10u);
  EXPECT_EQ(fa->counters().points_frame_full, 10u);
  fa->release_frame(f);
}

TEST(LivoxFrameAssembler, BackwardTimeJumpResets) {
  auto fa = std::make_unique<FrameAssembler>(100 * kMs);
  const Point a[1] = {pt(10'000 * kMs)};
  const Point b[1] = {pt(1 * kMs)};
  fa->add_points(a);
  fa->add_points(b);
  EXPECT_EQ(fa->counters().time_resets, 1u);
  EXPECT_EQ(fa->counters().frames_published, 1u);
}

// The sensor clock runs 4 s ahead of ours and its packets (one point each, every 10 ms) arrive 1 ms
// after their stamp; at packet 20 it steps by S (a PTP or GPS re-sync). The first packet anchors
// the offset; packets 20 and 21 are suspect (dropped, counted); packet 22 confirms the step: the
// open frame is published as it was, the offset re-anchored, and the frames go on stamped on our
// clock, one window after the other, nothing late, nothing reset.
TEST(LivoxFrameAssembler, SensorClockStepIsReanchoredAndCounted) {
  for (const std::int64_t step : {2'000 * kMs, -2'000 * kMs, -300 * kMs, 300 * kMs}) {
    auto fa = std::make_unique<FrameAssembler>(100 * kMs);
    std::vector<std::int64_t> stamps;
    std::uint64_t points = 0;
    for (int i = 0; i < 60; ++i) {
      const std::int64_t host = 1'000 * kMs + i * 10 * kMs;
      const std::int64_t sensor = host + 4'000 * kMs + (i >= 20 ? step : 0);
      if (!fa->check_time(sensor, host + kMs)) continue;
      const Point p[1] = {pt(sensor)};
      fa->add_points(p);
      while (const LidarFrame* f = fa->acquire_next_frame()) {
        stamps.push_back(f->stamp_ns);
        points += f->count;
        fa->release_frame(f);
      }
    }
    const AssemblerCounters& c = fa->counters();
    EXPECT_EQ(c.time_steps, 1U) << step;
    EXPECT_EQ(c.last_time_step_ns, step);
    EXPECT_EQ(c.packets_time_suspect, 2U);
    EXPECT_EQ(c.points_late, 0U);
    EXPECT_EQ(c.time_resets, 0U);
    // Our clock: windows of 100 ms from 1.0 s, 1 ms late (the anchor takes the first packet's
    // arrival as its stamp).
    const std::vector<std::int64_t> want{1'001 * kMs, 1'101 * kMs, 1'201 * kMs, 1'301 * kMs, 1'401 * kMs};
    EXPECT_EQ(stamps, want) << step;
    EXPECT_EQ(points, 50U - 2U) << "packets 0..49 published but the two suspects";
  }
}

TEST(LivoxFrameAssembler, ALoneOffStampIsDroppedNotAStep) {
  auto fa = std::make_unique<FrameAssembler>(100 * kMs);
  ASSERT_TRUE(fa->check_time(5'000 * kMs, 1'000 * kMs));
  EXPECT_FALSE(fa->check_time(9'000 * kMs, 1'010 * kMs));  // one wild stamp
  EXPECT_TRUE(fa->check_time(5'020 * kMs, 1'020 * kMs));
  EXPECT_EQ(fa->counters().time_steps, 0U);
  EXPECT_EQ(fa->counters().packets_time_suspect, 1U);
  EXPECT_EQ(fa->time_offset(), -4'000 * kMs);
}

TEST(LivoxFrameAssembler, AssemblyDoesNotAllocate) {
  auto fa = std::make_unique<FrameAssembler>(100 * kMs);
  std::vector<Point> pts;
  for (int i = 0; i < 5000; ++i) pts.push_back(pt(i * 100'000));
  irbl::test::AllocGuard guard;
  fa->add_points(pts);
  while (const LidarFrame* f = fa->acquire_next_frame()) fa->release_frame(f);
  EXPECT_EQ(guard.allocations(), 0u);
}

TEST(LivoxGyroDeskew, UndoesConstantYawRate) {
  // Sensor yawing at w = 2 rad/s: a static world point p0 (in the frame-start sensor frame) is
  // seen dt later at Rz(-w dt) p0. De-skew must return p0.
  const double w = 2.0;
  GyroDeskew dk(100 * kMs);
  auto fa = std::make_unique<FrameAssembler>(100 * kMs, &dk);
  for (int k = 0; k < 20; ++k) fa->add_imu(ImuRecord{k * 5 * kMs, {0.0f, 0.0f, static_cast<float>(w)}, {}});
  std::vector<Point> pts;
  const double p0x = 10.0, p0y = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double dt = i * 1e-3;
    const double a = -w * dt;
    pts.push_back(Point{static_cast<float>(std::cos(a) * p0x - std::sin(a) * p0y),
                        static_cast<float>(std::sin(a) * p0x + std::cos(a) * p0y), 1.0f, 0, 0, i * kMs});
  }
  fa->add_points(pts);
  fa->flush();
  const LidarFrame* f = fa->acquire_frame();
  ASSERT_NE(f, nullptr);
  for (std::uint32_t i = 0; i < f->count; ++i) {
    EXPECT_NEAR(f->points[i].x, p0x, 1e-4) << i;
    EXPECT_NEAR(f->points[i].y, p0y, 1e-4) << i;
    EXPECT_NEAR(f->points[i].z, 1.0, 1e-6);
  }
  // The skew was real: the last raw point is 0.198 rad off.
  EXPECT_GT(std::abs(pts.back().y), 1.5f);
  fa->release_frame(f);
  EXPECT_EQ(dk.frames_without_imu(), 0u);
}
