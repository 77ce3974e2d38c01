// irbl-sim table --scale: its list options, default time limits and run directories.
#include "scale_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace {

using irbl::simulator::parse_int_list;
using irbl::simulator::scale_run_dir;
using irbl::simulator::scale_time_limit;

TEST(ScaleTable, IntListTakesOneNumberARangeOrAList) {
  std::vector<int> v;
  std::string err;
  ASSERT_TRUE(parse_int_list("10,20,30,50", 1, 64, &v, &err)) << err;
  EXPECT_EQ(v, (std::vector<int>{10, 20, 30, 50}));
  ASSERT_TRUE(parse_int_list("1..10", 1, 64, &v, &err)) << err;
  EXPECT_EQ(v, (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  ASSERT_TRUE(parse_int_list("64", 1, 64, &v, &err)) << err;
  EXPECT_EQ(v, (std::vector<int>{64}));
  for (const char* bad : {"", "0", "65", "a", "1..", "..4", "5..3", "1,1", "1,", ",2", "1,,2", "-3", "1-4", "2.5"}) {
    std::vector<int> keep{7};
    err.clear();
    EXPECT_FALSE(parse_int_list(bad, 1, 64, &keep, &err)) << bad;
    EXPECT_NE(err.find("want K"), std::string::npos) << "says what it takes: " << bad;
    EXPECT_EQ(keep, (std::vector<int>{7})) << "output untouched on failure: " << bad;
  }
}

TEST(ScaleTable, TimeLimitGrowsWithTheLongestPath) {
  // Oracle: the layouts' geometry. Spacing s = 2 pi 17 / 10 m; swarm path = the diameter
  // N s / pi; swap path at most the grid's diagonal s hypot(columns - 1, rows - 1).
  const double s = 2.0 * std::numbers::pi * 17.0 / 10.0;
  EXPECT_EQ(scale_time_limit("swarm", 10), 150.0);  // 34 m: the paper tables' limit
  EXPECT_EQ(scale_time_limit("swarm", 50), 60.0 + 170.0);
  EXPECT_EQ(scale_time_limit("swarm-forest", 64), std::ceil(60.0 + 64.0 * s / std::numbers::pi));
  EXPECT_EQ(scale_time_limit("swap", 50), std::ceil(60.0 + s * std::hypot(7.0, 6.0)));  // 8 columns, 7 rows
  EXPECT_EQ(scale_time_limit("swap", 10), 150.0);
  for (int n = 1; n < 64; ++n) EXPECT_LE(scale_time_limit("swarm", n), scale_time_limit("swarm", n + 1));
}

TEST(ScaleTable, RunDirectoriesAreDistinctPerCellAndSeed) {
  std::vector<std::string> dirs;
  for (const int n : {10, 20})
    for (const char* fov : {"full", "half"})
      for (const double d : {0.2, 0.3})
        for (const int seed : {1, 10}) dirs.push_back(scale_run_dir("OUT", "swarm", n, fov, d, seed));
  EXPECT_EQ(dirs.front(), "OUT/runs/swarm_n10_full_d0.2_s1");
  for (std::size_t i = 0; i < dirs.size(); ++i)
    for (std::size_t j = i + 1; j < dirs.size(); ++j) EXPECT_NE(dirs[i], dirs[j]);
}

}  // namespace
