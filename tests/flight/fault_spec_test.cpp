// --fault SPEC parsing: every kind, its window and rate, and a typed message for each bad spec.
#include <gtest/gtest.h>

#include "fault_spec.hpp"

namespace irbl::app {
namespace {

TEST(FaultSpec, ParsesKindsWindowsAndRates) {
  FaultSpec f;
  ASSERT_EQ(parse_fault_spec("lidar-loss@3+2/0.3", f), "");
  EXPECT_EQ(f.kind, FaultKind::kLidarLoss);
  EXPECT_DOUBLE_EQ(f.start_s, 3.0);
  EXPECT_DOUBLE_EQ(f.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(f.rate, 0.3);
  EXPECT_FALSE(f.active_at(2.999));
  EXPECT_TRUE(f.active_at(3.0));
  EXPECT_TRUE(f.active_at(4.999));
  EXPECT_FALSE(f.active_at(5.0));

  ASSERT_EQ(parse_fault_spec("imu-silent@1.5", f), "");
  EXPECT_EQ(f.kind, FaultKind::kImuSilent);
  EXPECT_LT(f.duration_s, 0.0);
  EXPECT_TRUE(f.active_at(1e6)) << "no duration: to the end";

  ASSERT_EQ(parse_fault_spec("overrun-cell@4+0.5", f), "");
  EXPECT_EQ(f.kind, FaultKind::kOverrun);
  EXPECT_EQ(f.group, "cell");
  EXPECT_DOUBLE_EQ(f.rate, 2.0) << "default: two periods per cycle";
  ASSERT_EQ(parse_fault_spec("overrun-attitude@0/1.5", f), "");
  EXPECT_DOUBLE_EQ(f.rate, 1.5);

  ASSERT_EQ(parse_fault_spec("esc-silent@0/2", f), "");
  EXPECT_EQ(f.motor, 2);
  ASSERT_EQ(parse_fault_spec("esc-silent@7", f), "");
  EXPECT_EQ(f.motor, -1);
  for (const char* k : {"lidar-silent", "odometry-silent", "odometry-nan"}) {
    ASSERT_EQ(parse_fault_spec(std::string(k) + "@1", f), "") << k;
    EXPECT_STREQ(to_string(f.kind), k);
  }
}

TEST(FaultSpec, RefusesBadSpecsWithAReason) {
  FaultSpec f;
  f.start_s = 42.0;
  const std::pair<const char*, const char*> bad[] = {
      {"lidar-silent", "expected KIND@START"},
      {"gps-silent@1", "unknown fault"},
      {"overrun-radio@1", "no rate group"},
      {"overrun@1", "unknown fault"},
      {"lidar-silent@-1", "START must be"},
      {"lidar-silent@x", "START must be"},
      {"lidar-silent@nan", "START must be"},
      {"lidar-silent@1+0", "DURATION must be"},
      {"lidar-silent@1+", "DURATION must be"},
      {"lidar-loss@1", "needs /RATE"},
      {"lidar-corrupt@1/0", "needs /RATE"},
      {"odometry-jump@1", "needs /METRES"},
      {"odometry-stale@1/-2", "needs /SECONDS"},
      {"odometry-rate@1/0", "needs /HZ"},
      {"lidar-loss@1/1.5", "needs /RATE"},
      {"lidar-silent@1/0.5", "takes no /RATE"},
      {"esc-silent@1/9", "motor index"},
      {"esc-silent@1/1.5", "motor index"},
      {"overrun-map@1/0", "overrun RATE"},
      {"overrun-map@1/", "overrun RATE"},
      {"lidar-silent@1/", "takes no /RATE"},
      {"esc-silent@1/", "motor index"},
  };
  for (const auto& [spec, why] : bad) {
    const std::string e = parse_fault_spec(spec, f);
    EXPECT_NE(e.find(why), std::string::npos) << spec << ": " << e;
    EXPECT_NE(e.find(spec), std::string::npos) << "names the spec: " << e;
  }
  EXPECT_DOUBLE_EQ(f.start_s, 42.0) << "a refused spec leaves the output alone";
}

}  // namespace
}  // namespace irbl::app
