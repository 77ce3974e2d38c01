// Metrics on synthetic trajectories with hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <nlohmann/json.hpp>
#include <vector>

#include "metrics.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::sim;
using irbl::models::Obstacle;
using irbl::models::World;

TEST(Metrics, HandComputedStraightLineAndPassingPair) {
  // Robot 0: (0,0,1) -> (+x) at 2 m/s, sampled every 0.1 s; goal (10,0,1), radius 0.5: reached
  // at x = 9.6 (first sample within 0.5 m: x >= 9.5 -> x = 9.6 at t = 4.8 s), l = 9.6, v = 2.
  // Robot 1: (10,1,1) -> (-x) at 1 m/s, goal (0,1,1): not reached within 6 s (x = 4 at the end).
  // d_min: the pair is closest when |x0 - x1| is smallest: x0 = 2t, x1 = 10 - t; equal at
  // t = 10/3, not a sample; the samples t = 3.3 (x0 = 6.6, x1 = 6.7) and 3.4 (6.8 vs 6.6) give
  // dx = 0.1 -> d_min = sqrt(0.1^2 + 1) at t = 3.3. A trunk of radius 0.5 at (5, -2): robot 0's
  // closest pass is at x = 5: d_obs = 2 - 0.5 = 1.5; robot 1 (y = 1): 3 - 0.5 = 2.5.
  World w;
  w.add(Obstacle::cylinder(5.0, -2.0, 0.0, 10.0, 0.5));
  w.build_index();
  MetricsConfig cfg;
  cfg.csv_period = 0.0;
  MetricsRecorder rec(cfg, {Vec3(10, 0, 1), Vec3(0, 1, 1)}, {0.2, 0.2}, &w);
  for (int k = 0; k <= 60; ++k) {
    const double t = 0.1 * k;
    RobotSample s[2];
    s[0].position = Vec3(std::min(2.0 * t, 10.0), 0, 1);
    s[0].velocity = Vec3(2.0 * t < 10.0 ? 2.0 : 0.0, 0, 0);
    s[0].has_acceleration = true;  // step at the start is not in the samples: a = 0
    s[1].position = Vec3(10.0 - t, 1, 1);
    s[1].velocity = Vec3(-1, 0, 0);
    rec.record(t, s);
  }
  const auto& m = rec.robots();
  EXPECT_TRUE(m[0].reached);
  EXPECT_NEAR(m[0].t, 4.8, 1e-9);
  EXPECT_NEAR(m[0].l, 9.6, 1e-9);
  EXPECT_NEAR(m[0].v_mean, 2.0, 1e-9);
  EXPECT_NEAR(m[0].v_max, 2.0, 1e-12);
  EXPECT_FALSE(m[1].reached);
  EXPECT_TRUE(std::isnan(m[1].t));
  EXPECT_NEAR(m[1].l, 6.0, 1e-9);
  const double dmin = std::sqrt(0.1 * 0.1 + 1.0);
  EXPECT_NEAR(m[0].d_min, dmin, 1e-9);
  EXPECT_NEAR(m[1].d_min, dmin, 1e-9);
  EXPECT_NEAR(m[0].d_obs_min, 1.5, 1e-9);
  EXPECT_NEAR(m[1].d_obs_min, 2.5, 1e-9);
  EXPECT_TRUE(m[0].safe && m[1].safe && m[0].acc_ok && m[1].acc_ok);
  const RunSummary s = rec.summary();
  EXPECT_NEAR(s.l, 9.6, 1e-9);  // only the robot that reached
  EXPECT_NEAR(s.t, 4.8, 1e-9);
  EXPECT_NEAR(s.d_min, dmin, 1e-9);
  EXPECT_NEAR(s.d_obs_min, 1.5, 1e-9);
  EXPECT_EQ(s.sr[1], 0.5);
  EXPECT_EQ(s.sr[0], 1.0);
  EXPECT_EQ(s.collisions, 0u);
  EXPECT_EQ(rec.rows().size(), 122u);
}

TEST(Metrics, AccelerationCollisionsAndSafety) {
  // Finite-difference acceleration: velocity jumps 0 -> 1 m/s in 0.2 s = 5 m/s^2 > 4 + 0.5.
  // Robots 0 and 1 meet twice (|d| < 0.4 at two separate episodes): 2 collisions, and both are
  // unsafe (robot contact); robot 0 also comes 0.1 m from a box face (delta 0.2): 1 obstacle
  // collision.
  World w;
  w.add(Obstacle::box(Vec3(0, 5, 0), Vec3(1, 6, 3)));
  w.build_index();
  MetricsRecorder rec(MetricsConfig{}, {Vec3(100, 0, 1), Vec3(100, 0, 1)}, {0.2, 0.2}, &w);
  const double y0[] = {0, 0, 4.9, 0, 0, 0};
  const double y1[] = {3, 0.3, 3, 3, 0.1, 3};
  for (int k = 0; k < 6; ++k) {
    RobotSample s[2];
    s[0].position = Vec3(0.5, y0[k], 1);
    s[0].velocity = Vec3(k >= 1 ? 1.0 : 0.0, 0, 0);
    s[1].position = Vec3(0.5, y1[k], 1);
    rec.record(0.2 * k, s);
  }
  const auto& m = rec.robots();
  EXPECT_FALSE(m[0].acc_ok);
  EXPECT_NEAR(m[0].a_max, 5.0, 1e-9);
  EXPECT_TRUE(m[1].acc_ok);
  EXPECT_NEAR(m[0].d_obs_min, 0.1, 1e-9);
  EXPECT_FALSE(m[0].safe);
  EXPECT_EQ(m[0].obstacle_collisions, 1u);
  EXPECT_EQ(m[0].robot_collisions, 2u);
  EXPECT_GT(m[1].d_obs_min, m[1].d_min);  // robot 1 is clear of the box: unsafe by the contact alone
  EXPECT_GE(m[1].d_obs_min, 0.2);
  EXPECT_FALSE(m[1].safe);
  const RunSummary s = rec.summary();
  EXPECT_EQ(s.collisions, 3u);
  EXPECT_EQ(s.robot_collisions, 2u);
  EXPECT_EQ(s.obstacle_collisions, 1u);
  EXPECT_NEAR(s.d_min, 0.1, 1e-9);
  EXPECT_EQ(s.sr[0], 0.5);
  EXPECT_EQ(s.sr[2], 0.0);
  // Aggregation over runs: defined values averaged, sr averaged, collisions summed.
  RunSummary a = s, b = s;
  a.l = 10.0;
  b.l = kNaN;
  b.sr = {1.0, 1.0, 1.0};
  const RunSummary agg = aggregate_runs(std::vector<RunSummary>{a, b});
  EXPECT_EQ(agg.l, 10.0);
  EXPECT_EQ(agg.sr[0], 0.75);
  EXPECT_EQ(agg.collisions, 6u);
}

TEST(Metrics, JsonAndCsvWriters) {
  MetricsRecorder rec(MetricsConfig{}, {Vec3(1, 0, 0)}, {0.2}, nullptr);
  RobotSample s;
  s.has_acceleration = true;  // a = 0 given: the 0 -> 5 m/s jump is not an acceleration here
  rec.record(0.0, std::span(&s, 1));
  s.position = Vec3(1, 0, 0);
  s.velocity = Vec3(3, 4, 0);
  rec.record(0.5, std::span(&s, 1));
  RunInfo info;
  info.scenario = "single";
  info.method = "irbl";
  info.robots = 1;
  info.fov_deg = {180, 59, -20};
  info.seed = 7;
  info.wall_s = 0.25;
  info.sim_s = 0.5;
  const auto j = nlohmann::json::parse(metrics_json(info, rec.config(), rec.robots(), rec.summary()));
  EXPECT_EQ(j["scenario"], "single");
  EXPECT_EQ(j["fov"][2], -20.0);
  EXPECT_TRUE(j["tau"].is_null());
  EXPECT_EQ(j["realtime_factor"], 2.0);
  EXPECT_EQ(j["per_robot"][0]["t"], 0.5);
  EXPECT_EQ(j["per_robot"][0]["l"], 1.0);
  EXPECT_EQ(j["per_robot"][0]["v_max"], 5.0);
  EXPECT_TRUE(j["per_robot"][0]["d_obs_min"].is_null());  // no world: +inf -> null
  EXPECT_EQ(j["summary"]["sr"], nlohmann::json::parse("[1.0, 1.0, 1.0]"));
  EXPECT_EQ(j["sensing"]["lidar_mount"], "upright");
  EXPECT_TRUE(j["sensing"]["band_deg"].is_null());
  info.band_deg = {-6.75, 52.0};
  EXPECT_EQ(nlohmann::json::parse(metrics_json(info, rec.config(), rec.robots(), rec.summary()))["sensing"]["band_deg"],
            nlohmann::json::parse("[-6.75, 52.0]"));
  info.include_wall_time = false;
  EXPECT_TRUE(nlohmann::json::parse(metrics_json(info, rec.config(), rec.robots(), rec.summary()))["wall_s"].is_null());
  EXPECT_EQ(trajectories_csv(rec.rows()),
            "robot,t,x,y,z,vx,vy,vz,speed\n"
            "0,0.000,0.0000,0.0000,0.0000,0.0000,0.0000,0.0000,0.0000\n"
            "0,0.500,1.0000,0.0000,0.0000,3.0000,4.0000,0.0000,5.0000\n");
}

TEST(Metrics, RobotContactMakesBothRobotsUnsafe) {
  // Robots 0 and 1 (delta 0.2 and 0.3) fly toward each other along y = 0 and y = 0.4 and pass
  // with centre distance 0.4 < 0.5 = delta_0 + delta_1; robot 2 flies 50 m away. The only
  // obstacle, a pole at (0, 40), stays > 30 m from every robot. Oracle: brute force over the
  // samples of min_k |p_i - p_j| - (delta_i + delta_j) and of d_obs.
  World w;
  w.add(Obstacle::cylinder(0.0, 40.0, 0.0, 10.0, 0.3));
  w.build_index();
  const std::vector<double> deltas = {0.2, 0.3, 0.2};
  const std::vector<Vec3> goals = {Vec3(10, 0, 2), Vec3(-10, 0.4, 2), Vec3(10, -50, 2)};
  std::vector<std::vector<Vec3>> traj(3);
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    traj[0].push_back(Vec3(-10.0 + 2.0 * t, 0.0, 2.0));
    traj[1].push_back(Vec3(10.0 - 2.0 * t, 0.4, 2.0));
    traj[2].push_back(Vec3(-10.0 + 2.0 * t, -50.0, 2.0));
  }
  for (const std::size_t n : {std::size_t{2}, std::size_t{3}}) {
    MetricsRecorder rec(MetricsConfig{}, std::vector<Vec3>(goals.begin(), goals.begin() + static_cast<long>(n)),
                        std::vector<double>(deltas.begin(), deltas.begin() + static_cast<long>(n)), &w);
    for (std::size_t k = 0; k < traj[0].size(); ++k) {
      std::vector<RobotSample> s(n);
      for (std::size_t i = 0; i < n; ++i) s[i].position = traj[i][k];
      rec.record(0.1 * static_cast<double>(k), s);
    }
    for (std::size_t i = 0; i < n; ++i) {
      bool oracle_safe = true;
      for (std::size_t k = 0; k < traj[i].size(); ++k) {
        oracle_safe = oracle_safe && w.distance(traj[i][k]) >= deltas[i];
        for (std::size_t j = 0; j < n; ++j) {
          if (j != i) oracle_safe = oracle_safe && (traj[i][k] - traj[j][k]).norm() >= deltas[i] + deltas[j];
        }
      }
      EXPECT_EQ(rec.robots()[i].safe, oracle_safe) << "n " << n << " robot " << i;
      EXPECT_GT(rec.robots()[i].d_obs_min, 30.0);
    }
    EXPECT_FALSE(rec.robots()[0].safe);
    EXPECT_FALSE(rec.robots()[1].safe);
    const RunSummary sum = rec.summary();
    if (n == 2) {
      EXPECT_EQ(sum.sr[2], 0.0);
    } else {
      EXPECT_TRUE(rec.robots()[2].safe);
      EXPECT_DOUBLE_EQ(sum.sr[2], 1.0 / 3.0);
    }
    EXPECT_EQ(sum.robot_collisions, 1u);
    EXPECT_EQ(sum.obstacle_collisions, 0u);
  }
}

TEST(Metrics, SafetyMatchesBruteForceOnRandomWalks) {
  // Random walks of 5 robots with mixed radii among a few poles; oracle: robot i is safe iff at
  // every sample d_obs >= delta_i and |p_i - p_j| >= delta_i + delta_j for all j != i.
  World w;
  w.add(Obstacle::cylinder(1.0, 1.0, 0.0, 10.0, 0.4));
  w.add(Obstacle::cylinder(-2.0, 0.5, 0.0, 10.0, 0.3));
  w.build_index();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> step(-0.15, 0.15);
  const std::vector<double> deltas = {0.2, 0.3, 0.25, 0.2, 0.35};
  int unsafe_seen = 0, safe_seen = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vec3> p = {Vec3(-4, -4, 2), Vec3(4, -4, 2), Vec3(4, 4, 2), Vec3(-4, 4, 2), Vec3(0, -5, 2)};
    std::vector<std::vector<Vec3>> traj(p.size());
    MetricsRecorder rec(MetricsConfig{}, std::vector<Vec3>(p.size(), Vec3(100, 100, 2)), deltas, &w);
    for (int k = 0; k < 120; ++k) {
      std::vector<RobotSample> s(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) {
        p[i] += Vec3(step(rng) - 0.01 * p[i].x(), step(rng) - 0.01 * p[i].y(), 0.0);  // drift to the middle
        traj[i].push_back(p[i]);
        s[i].position = p[i];
      }
      rec.record(0.1 * k, s);
    }
    std::size_t safe_count = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      bool safe = true;
      for (std::size_t k = 0; k < traj[i].size(); ++k) {
        safe = safe && w.distance(traj[i][k]) >= deltas[i];
        for (std::size_t j = 0; j < p.size(); ++j)
          if (j != i) safe = safe && (traj[i][k] - traj[j][k]).norm() >= deltas[i] + deltas[j];
      }
      ASSERT_EQ(rec.robots()[i].safe, safe) << "trial " << trial << " robot " << i;
      safe_count += safe ? 1u : 0u;
      (safe ? safe_seen : unsafe_seen) += 1;
    }
    EXPECT_DOUBLE_EQ(rec.summary().sr[2], static_cast<double>(safe_count) / static_cast<double>(p.size()));
  }
  EXPECT_GT(safe_seen, 0);  // both outcomes occur: the comparison is not vacuous
  EXPECT_GT(unsafe_seen, 0);
}

TEST(Metrics, OverflowCountsPerRobotAndSummedInTheJson) {
  MetricsRecorder rec(MetricsConfig{}, {Vec3(1, 0, 0), Vec3(-1, 0, 0)}, {0.2, 0.2}, nullptr);
  RobotSample s[2];
  s[1].position = Vec3(5, 0, 0);
  rec.record(0.0, s);
  irbl::pipeline::OverflowSnapshot a, b;
  for (std::size_t c = 0; c < irbl::pipeline::kCapacityCount; ++c) {
    a.steps[c] = static_cast<std::uint32_t>(c + 1);
    b.steps[c] = static_cast<std::uint32_t>(10 * c);
  }
  rec.set_overflows(0, a);
  rec.set_overflows(1, b);
  const RunSummary sum = rec.summary();
  const auto j = nlohmann::ordered_json::parse(metrics_json(RunInfo{}, rec.config(), rec.robots(), sum));
  std::uint64_t total = 0;
  for (std::size_t c = 0; c < irbl::pipeline::kCapacityCount; ++c) {
    const char* name = irbl::pipeline::to_string(static_cast<irbl::pipeline::Capacity>(c));
    EXPECT_EQ(j["per_robot"][0]["overflows"][name], a.steps[c]) << name;
    EXPECT_EQ(j["per_robot"][1]["overflows"][name], b.steps[c]) << name;
    EXPECT_EQ(j["summary"]["overflows"][name], a.steps[c] + b.steps[c]) << name;
    total += a.steps[c] + b.steps[c];
  }
  EXPECT_EQ(sum.overflow_total(), a.total() + b.total());
  EXPECT_EQ(sum.overflow_total(), total);
  // Every capacity, in enum order (ordered_json keeps the file's order).
  std::size_t c = 0;
  for (const auto& item : j["summary"]["overflows"].items()) {
    ASSERT_LT(c, irbl::pipeline::kCapacityCount);
    EXPECT_EQ(item.key(), irbl::pipeline::to_string(static_cast<irbl::pipeline::Capacity>(c++)));
  }
  EXPECT_EQ(c, irbl::pipeline::kCapacityCount);
  const RunSummary agg = aggregate_runs(std::vector<RunSummary>{sum, sum});
  EXPECT_EQ(agg.overflow_total(), 2 * total);
}

TEST(Metrics, RobotStartingAtItsGoalIsReachedButNotInTheMeans) {
  // Robot 1's goal is its start: reached at t = 0 with l = 0 and no speed. l, t and v_mean are
  // robot 0's alone (4 m in 2 s); SR goal counts both.
  MetricsRecorder rec(MetricsConfig{}, {Vec3(4, 0, 2), Vec3(0, 10, 2)}, {0.2, 0.2}, nullptr);
  for (int k = 0; k <= 20; ++k) {
    RobotSample s[2];
    s[0].position = Vec3(0.2 * k, 0, 2);
    s[1].position = Vec3(0, 10, 2);
    rec.record(0.1 * k, s);
  }
  EXPECT_TRUE(rec.robots()[1].reached);
  EXPECT_EQ(rec.robots()[1].t, 0.0);
  const RunSummary sum = rec.summary();
  EXPECT_EQ(sum.reached, 2u);
  EXPECT_EQ(sum.sr[1], 1.0);
  EXPECT_NEAR(sum.l, 3.6, 1e-9);  // first sample within 0.5 m of x = 4: x = 3.6 at t = 1.8
  EXPECT_NEAR(sum.t, 1.8, 1e-9);
  EXPECT_NEAR(sum.v_mean, 2.0, 1e-9);
}

}  // namespace
