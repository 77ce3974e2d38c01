// Metrics on synthetic trajectories with hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "metrics.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::sim;
using irbl::hal::sim::Obstacle;
using irbl::hal::sim::World;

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
  // Robots 0 and 1 meet twice (|d| < 0.4 at two separate episodes): 2 collisions; robot 0 comes
  // 0.1 m from a box face (delta 0.2): unsafe and 1 obstacle collision.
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
  const RunSummary s = rec.summary();
  EXPECT_EQ(s.collisions, 3u);
  EXPECT_NEAR(s.d_min, 0.1, 1e-9);
  EXPECT_EQ(s.sr[0], 0.5);
  EXPECT_EQ(s.sr[2], 0.5);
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

}  // namespace
