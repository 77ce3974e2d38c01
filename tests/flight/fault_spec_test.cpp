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
  ASSERT_EQ(parse_fault_spec("can-bus-off@3+0.5", f), "");
  EXPECT_EQ(f.kind, FaultKind::kCanBusOff);
  EXPECT_DOUBLE_EQ(f.duration_s, 0.5);
  ASSERT_EQ(parse_fault_spec("can-enobufs@3+2/0.25", f), "");
  EXPECT_EQ(f.kind, FaultKind::kCanEnobufs);
  EXPECT_DOUBLE_EQ(f.rate, 0.25);
  ASSERT_EQ(parse_fault_spec("clock-step@3/-2.5", f), "");
  EXPECT_EQ(f.kind, FaultKind::kClockStep);
  EXPECT_DOUBLE_EQ(f.rate, -2.5) << "signed: a backward step";
  EXPECT_LT(f.duration_s, 0.0) << "a step stays";
  ASSERT_EQ(parse_fault_spec("cpu-hog@3+0.2", f), "");
  EXPECT_EQ(f.kind, FaultKind::kCpuHog);
  EXPECT_DOUBLE_EQ(f.duration_s, 0.2);
  EXPECT_EQ(fault_executive(FaultKind::kCpuHog), FaultExecutive::kRealTimeOnly);
  EXPECT_EQ(fault_executive(FaultKind::kOverrun), FaultExecutive::kLockstepOnly);
  EXPECT_EQ(fault_executive(FaultKind::kClockStep), FaultExecutive::kAny);
  for (const char* k : {"lidar-silent", "odometry-silent", "odometry-nan", "can-bus-off", "cpu-hog"}) {
    ASSERT_EQ(parse_fault_spec(std::string(k) + "@1+1", f), "") << k;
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
      {"lidar-silent@1/0.5", "takes no /VALUE"},
      {"esc-silent@1/9", "motor index"},
      {"esc-silent@1/1.5", "motor index"},
      {"overrun-map@1/0", "overrun RATE"},
      {"overrun-map@1/", "overrun RATE"},
      {"lidar-silent@1/", "takes no /VALUE"},
      {"esc-silent@1/", "motor index"},
      {"can-bus-off@1/0.5", "takes no /VALUE"},
      {"can-enobufs@1+2", "needs /RATE"},
      {"can-enobufs@1/0", "needs /RATE"},
      {"clock-step@1", "needs /SECONDS"},
      {"clock-step@1/0", "needs /SECONDS"},
      {"clock-step@1/1e6", "needs /SECONDS"},
      {"clock-step@1+2/1", "takes no +DURATION"},
      {"cpu-hog@1", "needs +DURATION"},
      {"cpu-hog@1+11", "needs +DURATION, at most 10 s"},
      {"cpu-hog@1+1/2", "takes no /VALUE"},
  };
  for (const auto& [spec, why] : bad) {
    const std::string e = parse_fault_spec(spec, f);
    EXPECT_NE(e.find(why), std::string::npos) << spec << ": " << e;
    EXPECT_NE(e.find(spec), std::string::npos) << "names the spec: " << e;
  }
  EXPECT_DOUBLE_EQ(f.start_s, 42.0) << "a refused spec leaves the output alone";
}

// The help lists every kind the parser knows, with its value.
TEST(FaultSpec, HelpListsEveryKind) {
  const std::string h = fault_kinds_help();
  for (const char* k : {"lidar-silent", "lidar-loss/RATE", "esc-silent[/MOTOR]", "overrun-GROUP[/PERIODS]",
                        "odometry-jump/METRES", "can-bus-off", "can-enobufs/RATE", "clock-step/SECONDS",
                        "cpu-hog +DURATION"}) {
    EXPECT_NE(h.find(k), std::string::npos) << k << " in:\n" << h;
  }
}

}  // namespace
}  // namespace irbl::app
