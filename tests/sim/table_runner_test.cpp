// irbl-sim table: the --paper list, the longest-first order of the run pool, and its cost model.
#include "table_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "paper_tables.hpp"

namespace {

using irbl::simulator::estimated_run_cost;
using irbl::simulator::longest_first;
using irbl::simulator::paper_run_command;
using irbl::simulator::paper_table;
using irbl::simulator::parse_table_list;

TEST(TableRunner, PaperListTakesOneTableARangeOrAList) {
  std::vector<int> v;
  std::string err;
  ASSERT_TRUE(parse_table_list("3", &v, &err)) << err;
  EXPECT_EQ(v, (std::vector<int>{3}));
  ASSERT_TRUE(parse_table_list("1..4", &v, &err)) << err;
  EXPECT_EQ(v, (std::vector<int>{1, 2, 3, 4}));
  ASSERT_TRUE(parse_table_list("2..2", &v, &err)) << err;
  EXPECT_EQ(v, (std::vector<int>{2}));
  ASSERT_TRUE(parse_table_list("4,1,3", &v, &err)) << err;
  EXPECT_EQ(v, (std::vector<int>{4, 1, 3}));
  ASSERT_TRUE(parse_table_list("1..5", &v, &err)) << err;  // 5: the field experiments
  EXPECT_EQ(v, (std::vector<int>{1, 2, 3, 4, 5}));
  for (const char* bad : {"", "0", "6", "12", "a", "1..", "..4", "4..1", "1..6", "1,1", "1,", ",2", "1,,2", "1-4"}) {
    std::vector<int> keep{7};
    err.clear();
    EXPECT_FALSE(parse_table_list(bad, &keep, &err)) << bad;
    EXPECT_NE(err.find("want K"), std::string::npos) << "says what it takes: " << bad;
    EXPECT_EQ(keep, (std::vector<int>{7})) << "output untouched on failure: " << bad;
  }
}

// Makespan of list scheduling: each job in `order` goes to the worker that is free first.
double list_makespan(const std::vector<double>& costs, const std::vector<std::size_t>& order, int workers) {
  std::vector<double> free_at(static_cast<std::size_t>(workers), 0.0);
  for (const std::size_t j : order) *std::min_element(free_at.begin(), free_at.end()) += costs[j];
  return *std::max_element(free_at.begin(), free_at.end());
}

// Optimal makespan on 2 workers by brute force over every assignment.
double optimal_makespan_2(const std::vector<double>& costs) {
  const double total = std::accumulate(costs.begin(), costs.end(), 0.0);
  double best = total;
  for (std::uint32_t mask = 0; mask < (1u << costs.size()); ++mask) {
    double a = 0.0;
    for (std::size_t i = 0; i < costs.size(); ++i)
      if ((mask >> i) & 1u) a += costs[i];
    best = std::min(best, std::max(a, total - a));
  }
  return best;
}

TEST(TableRunner, LongestFirstIsASortedStablePermutationWithinGrahamsBound) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> n_of(1, 10);
  std::uniform_int_distribution<int> cost_of(1, 20);  // integers: ties happen
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<double> costs(static_cast<std::size_t>(n_of(rng)));
    for (double& c : costs) c = cost_of(rng);
    const std::vector<std::size_t> order = longest_first(costs);
    std::vector<std::size_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<std::size_t> identity(costs.size());
    std::iota(identity.begin(), identity.end(), std::size_t{0});
    ASSERT_EQ(sorted, identity) << "a permutation of the jobs";
    for (std::size_t i = 1; i < order.size(); ++i) {
      ASSERT_GE(costs[order[i - 1]], costs[order[i]]);
      if (costs[order[i - 1]] == costs[order[i]]) {
        ASSERT_LT(order[i - 1], order[i]) << "ties keep list order";
      }
    }
    // Graham (1969): LPT on m machines is within 4/3 - 1/(3m) of the optimum; m = 2: 7/6.
    const double ratio = list_makespan(costs, order, 2) / optimal_makespan_2(costs);
    ASSERT_LE(ratio, 7.0 / 6.0 + 1e-12) << "trial " << trial;
    worst_ratio = std::max(worst_ratio, ratio);
  }
  // The bound is tight on some instances (e.g. 3, 3, 2, 2, 2): the property is not vacuous.
  EXPECT_GT(worst_ratio, 1.0);
  EXPECT_DOUBLE_EQ(list_makespan({3, 3, 2, 2, 2}, longest_first(std::vector<double>{3, 3, 2, 2, 2}), 2), 7.0);
}

TEST(TableRunner, CostModelRanksTheTablesAsTheirRunsMeasured) {
  // Measured with 10 repeats and 2 jobs, the mean CPU of one run per table is Table 1 3.5 s, Table 2
  // 8.4 s, Table 4 17 s, Table 3 21 s (wall x 2 / runs). The model's per-table means keep that order.
  std::vector<double> mean(5, 0.0);
  for (int k = 1; k <= 4; ++k) {
    const auto* t = paper_table(k);
    ASSERT_NE(t, nullptr);
    for (const auto& row : t->rows) {
      const double c = estimated_run_cost(*t, row, 150.0);
      ASSERT_GT(c, 0.0);
      mean[static_cast<std::size_t>(k)] += c / static_cast<double>(t->rows.size());
    }
  }
  EXPECT_LT(mean[1], mean[2]);
  EXPECT_LT(mean[2], mean[4]);
  EXPECT_LT(mean[4], mean[3]);
  // A shorter limit caps the baseline's deadlocked runs.
  const auto* t3 = paper_table(3);
  const auto& rbl = t3->rows.back();
  ASSERT_EQ(rbl.method, "rbl");
  EXPECT_LT(estimated_run_cost(*t3, rbl, 60.0), estimated_run_cost(*t3, rbl, 150.0));
}

TEST(TableRunner, FieldRowsFlyTheirOwnTeamMissionAndPlatform) {
  // Table V (sec. VI): #1 forest 2 UAVs 40 m tau 3.10, #2 open 3 UAVs 80 m tau 16.02, #3 mixed
  // 3 UAVs 40 m tau 6.73; every platform delta 0.7, d_u 0.5, FoV {180, 59, -20}, LiDAR upside down.
  const auto* t5 = paper_table(5);
  ASSERT_NE(t5, nullptr);
  ASSERT_EQ(t5->rows.size(), 3u);
  const int robots[3] = {2, 3, 3};
  const double lengths[3] = {40.0, 80.0, 40.0};
  const double taus[3] = {3.10, 16.02, 6.73};
  irbl::simulator::TableArgs a;
  a.self = "irbl-sim";
  a.lidar_mount = "inverted";  // asked of the whole table as well: the option must not appear twice
  for (std::size_t r = 0; r < 3; ++r) {
    const auto& row = t5->rows[r];
    EXPECT_DOUBLE_EQ(row.tau, taus[r]);
    const std::string cmd = paper_run_command(a, *t5, row, 0, "out");
    const std::string want[] = {"--robots " + std::to_string(robots[r]),
                                "--path-length " + std::to_string(static_cast<int>(lengths[r])),
                                "--delta 0.7",
                                "--fov lim",
                                "--method irbl",
                                "'cell.d_u=0.5'"};
    for (const std::string& w : want) EXPECT_NE(cmd.find(w), std::string::npos) << w << " in " << cmd;
    const std::size_t mount = cmd.find("--lidar-mount inverted");
    ASSERT_NE(mount, std::string::npos) << cmd;
    EXPECT_EQ(cmd.find("--lidar-mount", mount + 1), std::string::npos) << "once: " << cmd;
  }
  // The published cells are the means of the UAVs' rows (scenario #2: 86.97, 91.02, 94.34 m).
  EXPECT_NEAR(t5->rows[1].l, (86.97 + 91.02 + 94.34) / 3.0, 1e-9);
  EXPECT_NEAR(t5->rows[1].v_max, (2.79 + 2.69 + 2.81) / 3.0, 1e-9);
  // The 80 m mission costs more than the 40 m one of the same team.
  EXPECT_GT(estimated_run_cost(*t5, t5->rows[1], 150.0), estimated_run_cost(*t5, t5->rows[2], 150.0));
}

}  // namespace
