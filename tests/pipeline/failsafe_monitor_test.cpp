// FailsafeMonitor against hand-worked timelines.
#include <gtest/gtest.h>

#include "irbl/pipeline/failsafe_monitor.hpp"

namespace {

using irbl::pipeline::FailsafeConfig;
using irbl::pipeline::FailsafeMonitor;
using irbl::pipeline::FailsafeReason;
using irbl::pipeline::Sensor;
using irbl::pipeline::VehicleMode;

constexpr std::int64_t kMs = 1'000'000;

TEST(FailsafeMonitor, LidarSilenceHoversThenLands) {
  FailsafeConfig cfg;
  cfg.lidar_silence_ns = 500 * kMs;
  cfg.hover_before_land_ns = 2000 * kMs;
  cfg.land_duration_ns = 5000 * kMs;
  FailsafeMonitor fm(cfg);
  fm.arm(0);
  std::int64_t t = 0;
  for (; t <= 1000 * kMs; t += 10 * kMs) {  // every sensor healthy for 1 s
    for (Sensor s : {Sensor::kLidar, Sensor::kImu, Sensor::kOdometry, Sensor::kEsc}) fm.on_sensor(s, t);
    EXPECT_EQ(fm.update(t), VehicleMode::kNominal);
  }
  const std::int64_t lidar_stop = t - 10 * kMs;
  for (; t <= 10'000 * kMs; t += 10 * kMs) {
    for (Sensor s : {Sensor::kImu, Sensor::kOdometry, Sensor::kEsc}) fm.on_sensor(s, t);
    fm.update(t);
    if (t - lidar_stop <= 500 * kMs) {
      ASSERT_EQ(fm.mode(), VehicleMode::kNominal) << t;
    }
  }
  ASSERT_EQ(fm.events().size(), 3u);
  EXPECT_EQ(fm.events().at(0)->mode, VehicleMode::kHover);
  EXPECT_EQ(fm.events().at(0)->reason, FailsafeReason::kLidarSilent);
  EXPECT_EQ(fm.events().at(0)->stamp_ns, lidar_stop + 510 * kMs);  // first cycle past 500 ms
  EXPECT_EQ(fm.events().at(1)->mode, VehicleMode::kLand);
  EXPECT_EQ(fm.events().at(1)->stamp_ns, lidar_stop + 2510 * kMs);
  EXPECT_EQ(fm.events().at(2)->mode, VehicleMode::kLanded);
  EXPECT_EQ(fm.mode(), VehicleMode::kLanded);
}

TEST(FailsafeMonitor, ConsecutiveDeadlineMissesTrigger) {
  FailsafeConfig cfg;
  cfg.max_consecutive_misses = 3;
  FailsafeMonitor fm(cfg);
  fm.on_group_cycle(1, true, 1);
  fm.on_group_cycle(1, true, 2);
  fm.on_group_cycle(1, false, 3);  // a good cycle resets the run
  fm.on_group_cycle(1, true, 4);
  fm.on_group_cycle(1, true, 5);
  EXPECT_EQ(fm.mode(), VehicleMode::kNominal);
  fm.on_group_cycle(1, true, 6);
  EXPECT_EQ(fm.mode(), VehicleMode::kHover);
  ASSERT_EQ(fm.events().size(), 1u);
  EXPECT_EQ(fm.events().at(0)->reason, FailsafeReason::kDeadlineMisses);
  EXPECT_EQ(fm.events().at(0)->source, 1);
}

TEST(FailsafeMonitor, PolledMissCountTriggersOnlyAtTheLimit) {
  FailsafeConfig cfg;
  cfg.max_consecutive_misses = 4;
  FailsafeMonitor fm(cfg);
  for (int i = 0; i < 100; ++i) fm.on_group_misses(3, 3, i);  // polled often: the count is what matters
  EXPECT_EQ(fm.mode(), VehicleMode::kNominal);
  fm.on_group_misses(3, 4, 101);
  EXPECT_EQ(fm.mode(), VehicleMode::kHover);
  EXPECT_EQ(fm.events().at(0)->source, 3);
}

TEST(FailsafeMonitor, ImuLossLandsImmediatelyAndIsLatched) {
  FailsafeMonitor fm;
  fm.arm(0);
  fm.update(100 * kMs);  // IMU limit is 50 ms by default
  EXPECT_EQ(fm.mode(), VehicleMode::kLand);
  EXPECT_EQ(fm.events().at(0)->reason, FailsafeReason::kImuSilent);
  for (Sensor s : {Sensor::kLidar, Sensor::kImu, Sensor::kOdometry, Sensor::kEsc}) fm.on_sensor(s, 200 * kMs);
  fm.update(200 * kMs);
  EXPECT_NE(fm.mode(), VehicleMode::kNominal);  // latched
}

TEST(FailsafeMonitor, NotArmedNoSilenceFailsafe) {
  FailsafeMonitor fm;
  EXPECT_EQ(fm.update(100'000 * kMs), VehicleMode::kNominal);
  fm.command_failsafe(1);
  EXPECT_EQ(fm.mode(), VehicleMode::kHover);
}

}  // namespace
