// The per-robot pipeline closed around an ideal vehicle (it flies the MPC reference exactly), in a
// synthetic world of vertical cylinders seen by a simple surface-sampling "LiDAR". Oracles: the
// analytic distance to the cylinders (safety), the goal (arrival), the allocation guard (zero heap
// after init across thousands of rate-group cycles).
#include "irbl/pipeline/robot_pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include "alloc_guard.hpp"
#include "irbl/map/global_map.hpp"
#include "irbl/pipeline/mpc_cell_check.hpp"
#include "eigen_no_malloc.hpp"

namespace {

using irbl::Vec3;
using irbl::pipeline::PipelineConfig;
using irbl::pipeline::PoseEstimate;
using irbl::pipeline::RobotPipeline;
using irbl::pipeline::SensorMount;
using irbl::pipeline::VehicleMode;

struct Trunk {
  double x, y, r;
};

// Surface points of the trunks within `range` of the sensor, in the sensor frame (identity mount:
// the body frame, rotated by the body attitude q). Dense enough at 0.1 m for the map.
void sample_scan(const std::vector<Trunk>& trunks, const Vec3& sensor, const Eigen::Quaterniond& q, double range,
                 irbl::StaticVector<irbl::estimation::ScanPoint, irbl::cap::kMaxScanPoints>& out) {
  out.clear();
  for (const Trunk& t : trunks) {
    const double d = std::hypot(t.x - sensor.x(), t.y - sensor.y());
    if (d - t.r > range) continue;
    for (int k = 0; k < 48; ++k) {
      const double a = 2.0 * M_PI * k / 48.0;
      const Vec3 s(t.x + t.r * std::cos(a), t.y + t.r * std::sin(a), 0.0);
      // Only the side facing the sensor is visible.
      if ((s - Vec3(t.x, t.y, 0.0)).head<2>().dot((sensor - s).head<2>()) <= 0.0) continue;
      for (double z = 0.2; z <= 4.0; z += 0.15) {
        const Vec3 w(s.x(), s.y(), z);
        if ((w - sensor).norm() > range) continue;
        (void)out.push_back(irbl::estimation::ScanPoint{q.conjugate() * (w - sensor), 10.0, 0});
      }
    }
  }
}

double clearance(const std::vector<Trunk>& trunks, const Vec3& p) {
  double best = 1e9;
  for (const Trunk& t : trunks) best = std::min(best, std::hypot(p.x() - t.x, p.y() - t.y) - t.r);
  return best;
}

TEST(RobotPipeline, FliesThroughTrunksSafelyWithoutHeapAfterInit) {
  const std::vector<Trunk> trunks = {{4.0, 0.3, 0.4}, {7.0, -1.0, 0.5}, {9.5, 1.2, 0.4}, {12.0, -0.2, 0.6}};
  PipelineConfig cfg;
  cfg.goal = Vec3(16.0, 0.0, 1.5);
  cfg.cell.fov = irbl::cell::FieldOfView::full();
  cfg.cell.sample_spacing = 0.35;  // coarse: keeps the Debug+ASan run short
  cfg.external_neighbours = true;  // alone: no neighbours
  cfg.global_map.origin = Vec3(-10.0, -30.0, -1.0);
  auto pipe = std::make_unique<RobotPipeline>(cfg, SensorMount{});
  ASSERT_EQ(pipe->configure_error(), nullptr) << pipe->configure_error();
  auto scan = std::make_unique<irbl::StaticVector<irbl::estimation::ScanPoint, irbl::cap::kMaxScanPoints>>();

  PoseEstimate pose;
  pose.p = Vec3(0.0, 0.0, 1.5);
  constexpr std::int64_t kTick = 2'500'000;  // 400 Hz
  double min_clear = 1e9;
  std::uint64_t allocs_after_init = 0;
  std::int64_t reached_at = -1;
  for (std::int64_t k = 0; k < 400 * 60; ++k) {
    const std::int64_t now = k * kTick;
    const bool measure = k >= 400;  // the first second is init: first path, first solves
    irbl::test::AllocGuard guard;
    {
      irbl::test::EigenNoMallocScope no_eigen_malloc;
      if (k % 40 == 0) {
        sample_scan(trunks, pose.p, pose.q, 12.0, *scan);
        (void)pipe->step_map(now, scan->span(), pose);
      }
      if (k % 200 == 0) (void)pipe->step_plan(now, pose);
      if (k % 20 == 0) (void)pipe->step_cell(now, pose);
      if (k % 4 == 0) (void)pipe->step_position(now, pose, VehicleMode::kNominal);
      const auto& ref = pipe->latest_reference();
      if (ref.valid) {
        pose.p = ref.p;
        pose.v = ref.v;
        pose.q = Eigen::Quaterniond(Eigen::AngleAxisd(ref.heading, Vec3::UnitZ()));
      }
    }
    if (measure) allocs_after_init += guard.allocations();
    min_clear = std::min(min_clear, clearance(trunks, pose.p));
    if (reached_at < 0 && (pose.p - cfg.goal).norm() < 0.5) reached_at = now;
    if (reached_at >= 0 && now > reached_at + 1'000'000'000) break;
  }
  EXPECT_EQ(allocs_after_init, 0u);
  EXPECT_GE(min_clear, cfg.cell.delta) << "came closer than delta to a trunk";
  EXPECT_GE(reached_at, 0) << "did not reach the goal in 60 s; final " << pose.p.transpose();
  EXPECT_EQ(pipe->cell_failures(), 0u);
}

// The plan test against brute force: a node leaves B iff B (CellRegion::contains, the ball and
// every face) does not hold it within the allowed excess.
TEST(MpcCellCheck, APlanLeavesBIffANodeInTheHorizonIsOutsideByMoreThanAllowed) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int leaving = 0, staying = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    irbl::cell::CellRegion b;
    b.center = Vec3(u(rng), u(rng), u(rng));
    b.radius = 2.0 + u(rng);
    const int faces = 1 + static_cast<int>(std::uniform_int_distribution<int>(0, 6)(rng));
    for (int f = 0; f < faces; ++f) {
      irbl::geom::HalfSpace h;
      h.n = Vec3(u(rng), u(rng), u(rng)).normalized();
      h.d = h.n.dot(b.center) + 0.3 + 1.5 * (u(rng) + 1.0);
      (void)b.faces.push_back(h);
    }
    irbl::control::MpcCommand<irbl::cap::kMpcHorizon> plan;
    Vec3 q = b.center;
    double t = 0.0;
    const Vec3 step = 0.15 * Vec3(u(rng), u(rng), u(rng));
    for (std::size_t k = 0; k < irbl::cap::kMpcHorizon; ++k) {
      t += k == 0 ? 0.01 : 0.2;
      q += step;
      plan.t[k] = t;
      for (std::size_t c = 0; c < 3; ++c) plan.node[c][k].p = q[static_cast<Eigen::Index>(c)];
    }
    const Vec3 ref = b.center + 0.5 * Vec3(u(rng), u(rng), u(rng));
    const double horizon = 2.0 * (u(rng) + 1.0), tol = 0.05;
    // Oracle: the reference's own excess from the per-constraint definition, then contains().
    double ref_out = (ref - b.center).norm() - b.radius;
    for (const auto& h : b.faces) ref_out = std::max(ref_out, h.n.dot(ref) - h.d);
    const double allowed = std::max(tol, ref_out) + 1e-9;
    bool want = false;
    for (std::size_t k = 0; k < irbl::cap::kMpcHorizon && plan.t[k] <= horizon; ++k) {
      const Vec3 n(plan.node[0][k].p, plan.node[1][k].p, plan.node[2][k].p);
      want = want || !b.contains(n, allowed);
    }
    ASSERT_EQ(irbl::pipeline::plan_leaves_cell(b, plan, ref, horizon, tol), want) << "trial " << trial;
    (want ? leaving : staying) += 1;
  }
  EXPECT_GT(leaving, 200);  // both answers are exercised
  EXPECT_GT(staying, 200);
}

// The pipeline's wiring: with the check off no target is pulled back; on, the flight at a wall of
// trunks (goal behind it, aggressive MPC) pulls targets back and stays delta clear of every trunk.
std::pair<std::uint64_t, double> fly_at_a_wall(bool check) {
  std::vector<Trunk> trunks;
  for (int i = -8; i <= 8; ++i) trunks.push_back({6.0, 0.45 * i, 0.15});  // 0.6 m gaps: closed for delta 0.2
  PipelineConfig cfg;
  cfg.goal = Vec3(14.0, 0.0, 1.5);
  cfg.cell.fov = irbl::cell::FieldOfView::full();
  cfg.cell.sample_spacing = 0.35;
  cfg.external_neighbours = true;
  cfg.global_map.origin = Vec3(-10.0, -30.0, -1.0);
  cfg.use_replanner = false;  // wp = goal: the cell drives at the wall
  for (std::size_t c = 0; c < 3; ++c) cfg.mpc.channel[c].weights.q_v = 0.02;
  cfg.mpc_cell_check = check;
  auto pipe = std::make_unique<RobotPipeline>(cfg, SensorMount{});
  EXPECT_EQ(pipe->configure_error(), nullptr);
  auto scan = std::make_unique<irbl::StaticVector<irbl::estimation::ScanPoint, irbl::cap::kMaxScanPoints>>();
  PoseEstimate pose;
  pose.p = Vec3(0.0, 0.0, 1.5);
  constexpr std::int64_t kTick = 2'500'000;
  double min_clear = 1e9;
  for (std::int64_t k = 0; k < 400 * 12; ++k) {
    const std::int64_t now = k * kTick;
    if (k % 40 == 0) {
      sample_scan(trunks, pose.p, pose.q, 12.0, *scan);
      (void)pipe->step_map(now, scan->span(), pose);
    }
    if (k % 20 == 0) (void)pipe->step_cell(now, pose);
    if (k % 4 == 0) (void)pipe->step_position(now, pose, VehicleMode::kNominal);
    const auto& ref = pipe->latest_reference();
    if (ref.valid) {
      pose.p = ref.p;
      pose.v = ref.v;
    }
    min_clear = std::min(min_clear, clearance(trunks, pose.p));
  }
  return {pipe->mpc_cell_cuts(), min_clear};
}

TEST(RobotPipeline, TheCellCheckPullsTargetsBackOnlyWhenOn) {
  const auto [cuts_off, clear_off] = fly_at_a_wall(false);
  const auto [cuts_on, clear_on] = fly_at_a_wall(true);
  std::printf("targets pulled back: %llu (check on), clearance %.3f / %.3f m (off / on)\n",
              static_cast<unsigned long long>(cuts_on), clear_off, clear_on);
  EXPECT_EQ(cuts_off, 0u);
  EXPECT_GT(cuts_on, 0u);
  EXPECT_GE(clear_on, PipelineConfig{}.cell.delta);
}

// Returns of a retro-reflective marker sphere (radius r, centre c) seen from `sensor`: the visible
// cap, in the sensor frame (identity attitude), bright.
void marker_scan(const Vec3& c, double r, const Vec3& sensor, std::int64_t now_ns,
                 irbl::StaticVector<irbl::estimation::ScanPoint, irbl::cap::kMaxScanPoints>& out) {
  out.clear();
  for (int i = 0; i < 12; ++i) {
    for (int j = 0; j < 24; ++j) {
      const double el = -M_PI / 2 + M_PI * (i + 0.5) / 12.0;
      const double az = 2.0 * M_PI * j / 24.0;
      const Vec3 n(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      if (n.dot(sensor - c) <= 0.0) continue;  // far side
      (void)out.push_back(irbl::estimation::ScanPoint{c + r * n - sensor, 230.0, now_ns});
    }
  }
}

// A pipeline for the marker tests: coarse cell samples, a global map around the origin.
std::unique_ptr<RobotPipeline> marker_test_pipeline(PipelineConfig cfg, const Vec3& goal) {
  cfg.goal = goal;
  cfg.cell.sample_spacing = 0.35;
  cfg.global_map.origin = Vec3(-30.0, -30.0, -1.0);
  auto pipe = std::make_unique<RobotPipeline>(cfg, SensorMount{});
  EXPECT_EQ(pipe->configure_error(), nullptr);
  return pipe;
}

// `scans` 10 Hz frames of a robot at (0, 0, 1.5) seeing a marker sphere that moves from `start` at
// `velocity`: the neighbour its cell got on the last step (radius -1 when it got none).
irbl::cell::NeighbourEstimate track_marker(const PipelineConfig& cfg, const Vec3& start, const Vec3& velocity, int scans) {
  auto pipe = marker_test_pipeline(cfg, Vec3(10.0, 0.0, 1.5));
  auto scan = std::make_unique<irbl::StaticVector<irbl::estimation::ScanPoint, irbl::cap::kMaxScanPoints>>();
  PoseEstimate pose;
  pose.p = Vec3(0.0, 0.0, 1.5);
  for (int s = 0; s < scans; ++s) {
    const std::int64_t now = static_cast<std::int64_t>(s) * 100'000'000;
    pose.stamp_ns = now;
    marker_scan(start + velocity * (0.1 * s), 0.2, pose.p, now, *scan);
    (void)pipe->step_map(now, scan->span(), pose);
    (void)pipe->step_cell(now, pose);
  }
  EXPECT_EQ(pipe->last_neighbours().size(), 1u);
  return pipe->last_neighbours().empty() ? irbl::cell::NeighbourEstimate{Vec3::Zero(), -1.0}
                                         : pipe->last_neighbours()[0];
}

// A tracked neighbour enters the cell with delta_j + min(k sigma, cap): larger than delta_j while
// the track is young, shrinking as it converges, never above the cap; k = 0 is the bare delta_j.
TEST(RobotPipeline, TrackedNeighbourRadiusCarriesItsUncertainty) {
  const auto radius_after = [](double k_sigma, int scans) {
    PipelineConfig cfg;
    cfg.neighbour_sigma_margin = k_sigma;
    const Vec3 neighbour(2.0, 0.5, 1.5);
    const irbl::cell::NeighbourEstimate nb = track_marker(cfg, neighbour, Vec3::Zero(), scans);
    if (nb.radius < 0.0) return -1.0;
    EXPECT_LT((nb.position - neighbour).norm(), 0.1);
    return nb.radius;
  };
  const PipelineConfig defaults;
  const double young = radius_after(defaults.neighbour_sigma_margin, 5);
  const double settled = radius_after(defaults.neighbour_sigma_margin, 40);
  EXPECT_GT(young, defaults.neighbour_radius);
  EXPECT_LE(young, defaults.neighbour_radius + defaults.neighbour_margin_max + 1e-12);
  EXPECT_GT(settled, defaults.neighbour_radius);
  EXPECT_LT(settled, young);
  EXPECT_DOUBLE_EQ(radius_after(0.0, 40), defaults.neighbour_radius);
}

// A neighbour whose sensor band cannot hold us (we are 1.5 m below it, 2 m away: -34 deg from it,
// below the MID-360's -7 by more than blind_neighbour_margin_deg) does not keep its half of the
// separation, so its radius grows by blind_neighbour_lead_s x its speed (capped); one at our
// height sees us and keeps the bare radius.
TEST(RobotPipeline, ANeighbourThatCannotSeeUsGrowsByItsLead) {
  const auto radius = [](double lead_s, double lead_max, double dz, bool rbl2d = false) {
    PipelineConfig cfg;
    if (rbl2d) cfg.cell.mode = irbl::cell::CellMode::kRbl2D;
    cfg.blind_neighbour_lead_s = lead_s;
    cfg.blind_neighbour_lead_max = lead_max;
    return track_marker(cfg, Vec3(2.0, -2.0, 1.5 + dz), Vec3(0.0, 1.0, 0.0), 40).radius;
  };
  const double bare = radius(0.0, 2.0, 1.5);
  EXPECT_NEAR(radius(1.0, 2.0, 1.5) - bare, 1.0, 0.1);   // the track's speed, ~1 m/s
  EXPECT_NEAR(radius(2.0, 2.0, 1.5) - bare, 2.0, 0.2);
  EXPECT_DOUBLE_EQ(radius(2.0, 0.5, 1.5) - bare, 0.5);   // capped
  EXPECT_DOUBLE_EQ(radius(1.0, 2.0, 0.0), radius(0.0, 2.0, 0.0));  // it sees us: no lead
  // 0.35 m above, ~2.2 m away: we are ~9 deg below it, outside its -7 deg but inside the 10 deg
  // margin that a track's height error needs: counted as seeing us.
  EXPECT_DOUBLE_EQ(radius(1.0, 2.0, 0.35), radius(0.0, 2.0, 0.35));
  // The RBL-2D baseline keeps the paper's cell: no lead (its robots share one height).
  EXPECT_DOUBLE_EQ(radius(1.0, 2.0, 1.5, true), radius(0.0, 2.0, 1.5, true));
  PipelineConfig bad;
  bad.blind_neighbour_lead_s = -1.0;
  EXPECT_NE(std::make_unique<RobotPipeline>(bad, SensorMount{})->configure_error(), nullptr);
  bad.blind_neighbour_lead_s = 1.0;
  bad.blind_neighbour_lead_max = std::nan("");
  EXPECT_NE(std::make_unique<RobotPipeline>(bad, SensorMount{})->configure_error(), nullptr);
  bad.blind_neighbour_lead_max = 2.0;
  bad.blind_neighbour_margin_deg = -1.0;
  EXPECT_NE(std::make_unique<RobotPipeline>(bad, SensorMount{})->configure_error(), nullptr);
}

// A neighbour approaches level from 6 m, stops 1.2 m away and sinks 0.5 m in 1 s: the MID-360
// (-7..52 deg) loses it (returns outside the window are not produced) and the tracker holds it
// below the window. With the level face its cell neighbour sits straight under us at its height
// while we are within blind_keep_radius() of it, so the face is the floor z >= z_j + Delta_ij: B
// never reaches down, and with the robot within Delta of it B lies wholly above p. Without it the held track stays where it was
// lost and the face is nearly vertical. One that rises 2 m, lost over 52 deg, is a ceiling. Either
// way the held neighbour grows by the partial-view bias and, while unseen, by the drift.
struct HiddenFlight {
  std::vector<Vec3> nb;      // the cell's neighbour relative to p, on frames with no return
  std::vector<double> low_z;  // the lowest sample of B above p on those frames
  std::vector<double> dh;    // the neighbour's true horizontal distance on those frames
  std::vector<double> r;     // the radius the cell got
};
HiddenFlight fly_past_hidden(bool level_face, double dz, double stop_x, double drift_speed = 0.2,
                             double bias_radii = PipelineConfig{}.blind_hold_bias_radii) {
  HiddenFlight out;
  PipelineConfig cfg;
  cfg.blind_track_level_face = level_face;
  cfg.blind_level_drift_speed = drift_speed;
  cfg.blind_hold_bias_radii = bias_radii;
  auto pipe = marker_test_pipeline(cfg, Vec3(10.0, 5.0, 1.5));
  auto scan = std::make_unique<irbl::StaticVector<irbl::estimation::ScanPoint, irbl::cap::kMaxScanPoints>>();
  PoseEstimate pose;
  pose.p = Vec3(0.0, 0.0, 1.5);
  const double lo = cfg.sensor_elevation_min_deg * M_PI / 180.0, hi = cfg.sensor_elevation_max_deg * M_PI / 180.0;
  int hidden_frames = 0;
  for (int s = 0; s < 100; ++s) {
    const std::int64_t now = static_cast<std::int64_t>(s) * 100'000'000;
    pose.stamp_ns = now;
    // The neighbour approaches at 1 m/s, stops, then sinks (rises); once it is lost we drift
    // sideways at 0.5 m/s (a robot flying over or under the one it can no longer see).
    const double s_stop = (6.0 - stop_x) * 10.0;
    const Vec3 c(std::max(stop_x, 6.0 - 0.1 * s), 0.0, 1.5 + dz * std::clamp((s - s_stop) / 10.0, 0.0, 1.0));
    marker_scan(c, 0.2, pose.p, now, *scan);
    std::size_t kept = 0;
    for (const irbl::estimation::ScanPoint& q : *scan) {
      const double el = std::asin(q.p.z() / q.p.norm());
      if (el >= lo && el <= hi) (*scan)[kept++] = q;
    }
    scan->truncate(kept);
    if (kept == 0) ++hidden_frames;
    (void)pipe->step_map(now, scan->span(), pose);
    (void)pipe->step_cell(now, pose);
    if (kept == 0 && pipe->last_neighbours().size() == 1) {
      out.nb.push_back(pipe->last_neighbours()[0].position - pose.p);
      double lowest = 1e9;
      for (const Vec3& q : pipe->cell().samples()) lowest = std::min(lowest, q.z());
      out.low_z.push_back(lowest - pose.p.z());
      out.dh.push_back((c - pose.p).head<2>().norm());
      out.r.push_back(pipe->last_neighbours()[0].radius);
    }
    if (hidden_frames > 0) pose.p.y() += 0.05;
  }
  EXPECT_GT(hidden_frames, 10);
  return out;
}

TEST(RobotPipeline, ANeighbourHeldOutsideOurWindowIsAFloorOrACeiling) {
  const double keep = PipelineConfig{}.blind_keep_radius();
  ASSERT_GT(keep, 1.3);
  for (const auto& [dz, stop_x] : {std::pair{-0.5, 1.2}, std::pair{2.0, 1.0}}) {
    const HiddenFlight on = fly_past_hidden(true, dz, stop_x);
    const HiddenFlight off = fly_past_hidden(false, dz, stop_x);
    ASSERT_GT(on.nb.size(), 5u) << dz;  // the held track reached the cell while hidden
    ASSERT_GT(off.nb.size(), 5u) << dz;
    int level = 0;
    for (std::size_t k = 0; k < on.nb.size(); ++k) {
      if (on.dh[k] > keep - 0.2) continue;  // the track (biased a little) may be outside the radius
      ++level;
      EXPECT_LT(on.nb[k].head<2>().norm(), 1e-9) << dz << " " << k;  // straight below / above us
      // Held between where it was last seen and where it went.
      EXPECT_GT(on.nb[k].z() * dz, 0.0) << dz << " " << k;
      EXPECT_LT(std::abs(on.nb[k].z()), std::abs(dz) + 0.1) << dz << " " << k;
      if (dz < 0.0) { EXPECT_GT(on.low_z[k], 0.0) << k; }  // within Delta_ij: B lies wholly above p
    }
    EXPECT_GT(level, 5) << dz;
    EXPECT_GT(off.nb.back().head<2>().norm(), 0.5) << dz;  // held where it was lost
    // The held height goes stale: the level face's neighbour grows 0.2 m/s while unseen (capped).
    const HiddenFlight still = fly_past_hidden(true, dz, stop_x, 0.0);
    ASSERT_EQ(still.r.size(), on.r.size());
    double last_growth = 0.0;
    int grew = 0;
    for (std::size_t k = 0; k < on.r.size(); ++k) {
      if (on.dh[k] > keep - 0.2) continue;
      const double growth = on.r[k] - still.r[k];
      EXPECT_GE(growth, last_growth - 1e-9) << k;
      EXPECT_LE(growth, PipelineConfig{}.blind_level_drift_max + 1e-9) << k;
      grew += growth > last_growth + 0.01;
      last_growth = growth;
    }
    EXPECT_GT(grew, 3) << dz;
    // From the start it is larger by the partial-view bias, face level or not.
    const HiddenFlight unbiased = fly_past_hidden(true, dz, stop_x, 0.0, 0.0);
    const HiddenFlight off_unbiased = fly_past_hidden(false, dz, stop_x, 0.2, 0.0);  // drift as `off`
    ASSERT_EQ(unbiased.r.size(), still.r.size());
    ASSERT_EQ(off_unbiased.r.size(), off.r.size());
    const double bias = PipelineConfig{}.blind_hold_bias_radii * PipelineConfig{}.neighbour_radius;
    ASSERT_GT(bias, 0.0);
    int biased = 0, off_biased = 0;
    for (std::size_t k = 0; k < still.r.size(); ++k) {
      if (still.dh[k] > keep - 0.2) continue;
      EXPECT_NEAR(still.r[k] - unbiased.r[k], bias, 1e-9) << k;
      ++biased;
    }
    for (std::size_t k = 0; k < off.r.size(); ++k) {
      if (off.dh[k] > keep - 0.2) continue;
      EXPECT_NEAR(off.r[k] - off_unbiased.r[k], bias, 1e-9) << k;
      ++off_biased;
    }
    EXPECT_GT(biased, 5) << dz;
    EXPECT_GT(off_biased, 5) << dz;
  }
}

TEST(RobotPipeline, BadNeighbourMarginIsAConfigError) {
  PipelineConfig cfg;
  cfg.neighbour_sigma_margin = -1.0;
  EXPECT_NE(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(), nullptr);
  cfg.neighbour_sigma_margin = 2.0;
  cfg.neighbour_margin_max = std::nan("");
  EXPECT_NE(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(), nullptr);
}

TEST(RobotPipeline, TheCellsBandIsTheSensorWindowTurnedByTheMount) {
  // Analytic bands of a 360-degree window [a, b]: upright [a, b], hung upside down [-b, -a], and
  // none at all when switched off; within the 0.25 deg grid of SensorBand::from_mount.
  PipelineConfig cfg;
  auto band = [&](const SensorMount& m) { return std::make_unique<RobotPipeline>(cfg, m)->config().cell.sensor_band; };
  EXPECT_NEAR(band(SensorMount{}).elevation_min_deg, -7.0, 0.25);
  EXPECT_NEAR(band(SensorMount{}).elevation_max_deg, 52.0, 0.25);
  SensorMount inverted;
  inverted.q = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Vec3::UnitX()));
  EXPECT_NEAR(band(inverted).elevation_min_deg, -52.0, 0.25);
  EXPECT_NEAR(band(inverted).elevation_max_deg, 7.0, 0.25);
  cfg.cell_within_sensor_window = false;
  EXPECT_TRUE(band(inverted).unlimited());
  // A window that sees no elevation all round (-7..10 deg pitched 20 deg) cannot bound the cell.
  cfg.cell_within_sensor_window = true;
  cfg.sensor_elevation_max_deg = 10.0;
  SensorMount pitched;
  pitched.q = Eigen::Quaterniond(Eigen::AngleAxisd(20.0 * M_PI / 180.0, Vec3::UnitY()));
  EXPECT_NE(std::make_unique<RobotPipeline>(cfg, pitched)->configure_error(), nullptr);
  EXPECT_EQ(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(), nullptr);
}

TEST(RobotPipeline, ThePlannersVerticalPricesFollowTheCellsElevationWindow) {
  // W spans the preset's elevations cut to the sensor's band (upright -7..52 deg, hung upside down
  // -52..7): a move down (up) costs 1/tan of the window's lower (upper) edge per metre, at least 1,
  // 20 where W cannot go that way at all (analytic; the band is rounded inward by up to 0.25 deg).
  const auto prices = [](const irbl::cell::FieldOfView& fov, bool band, const SensorMount& m,
                         irbl::cell::CellMode mode = irbl::cell::CellMode::kIrbl3D) {
    PipelineConfig cfg;
    cfg.cell.fov = fov;
    cfg.cell.mode = mode;
    cfg.cell_within_sensor_window = band;
    const auto pipe = std::make_unique<RobotPipeline>(cfg, m);
    EXPECT_EQ(pipe->configure_error(), nullptr);
    const irbl::map::PlannerConfig& pc = pipe->replan_config().planner;
    return std::pair{pc.descent_cost_factor, pc.ascent_cost_factor};
  };
  const auto cot_deg = [](double d) { return 1.0 / std::tan(d * M_PI / 180.0); };
  const auto near_band_edge = [&](double f, double edge_deg) {  // f in [cot(edge), cot(edge - 0.25)]
    EXPECT_GE(f, cot_deg(edge_deg) - 1e-9);
    EXPECT_LE(f, cot_deg(edge_deg - 0.25) + 1e-9);
  };
  using irbl::cell::FieldOfView;
  const SensorMount upright{};
  SensorMount inverted;
  inverted.q = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Vec3::UnitX()));
  auto [d, a] = prices(FieldOfView::full(), true, upright);
  near_band_edge(d, 7.0);
  EXPECT_EQ(a, 1.0);  // 52 deg: steeper than 45, a climb costs its length
  std::tie(d, a) = prices(FieldOfView::lim(), true, upright);
  near_band_edge(d, 7.0);
  EXPECT_NEAR(a, cot_deg(9.5), 1e-12);  // the preset's upper edge, -20 + 59/2
  std::tie(d, a) = prices(FieldOfView::half(), true, upright);
  near_band_edge(d, 7.0);
  EXPECT_EQ(a, 20.0);  // -90..0: W never rises
  std::tie(d, a) = prices(FieldOfView::full(), true, inverted);
  EXPECT_EQ(d, 1.0);
  near_band_edge(a, 7.0);
  // Without the band, the preset alone.
  std::tie(d, a) = prices(FieldOfView::full(), false, upright);
  EXPECT_EQ(d, 1.0);
  EXPECT_EQ(a, 1.0);
  std::tie(d, a) = prices(FieldOfView::half(), false, upright);
  EXPECT_EQ(d, 1.0);
  EXPECT_EQ(a, 20.0);
  std::tie(d, a) = prices(FieldOfView::lim(), false, upright);
  EXPECT_EQ(d, 1.0);  // 49.5 deg down
  EXPECT_NEAR(a, cot_deg(9.5), 1e-12);
  // The planar RBL-2D cell has no elevation window.
  std::tie(d, a) = prices(FieldOfView::full(), true, upright, irbl::cell::CellMode::kRbl2D);
  EXPECT_EQ(d, 1.0);
  EXPECT_EQ(a, 1.0);
}

TEST(RobotPipeline, PlannerInflationClosesGapsTheRobotCannotPass) {
  // Two trunk columns whose surfaces are 1.9 m apart: a robot of radius 1 m cannot pass between
  // them (it needs 2 m plus the cell's margins), so the planner must see the gap's middle blocked;
  // 2.9 m apart the middle stays open at 0.2 m. Until the inflation count went 16-bit the planner's
  // inflation was capped at 0.76 m and at delta = 1 m it routed robots into such gaps (Table 4:
  // 0 of 5 at the goal, hovering in front of them).
  for (const auto& [delta, gap, open] : {std::tuple{1.0, 1.9, false}, std::tuple{0.5, 1.7, false},
                                         std::tuple{0.2, 2.9, true}, std::tuple{1.0, 2.9 + 0.6, true}}) {
    PipelineConfig cfg;
    irbl::pipeline::set_robot_radius(cfg, delta);
    const auto p = std::make_unique<RobotPipeline>(cfg, SensorMount{});
    ASSERT_EQ(p->configure_error(), nullptr);
    const irbl::map::GlobalMapConfig g = p->global_map().config();
    const double room = delta + std::max(cfg.cell.obstacle_margin, 0.5 * std::sqrt(3.0) * cfg.local_map.resolution) +
                        cfg.cell.d_u;
    EXPECT_GE(g.inflation_radius, room - 1e-9) << delta;
    irbl::map::GlobalMapConfig small = g;
    small.origin = Vec3(-4.0, -4.0, 0.0);
    auto m = std::make_unique<irbl::map::GlobalMap<40, 40, 20, 200>>(small);
    ASSERT_EQ(m->status(), irbl::map::MapStatus::kOk);
    // Occupied voxels whose centres lie on the trunks' facing surfaces, x = -/+ gap / 2, z 0.3-3.5 m.
    const double res = g.resolution;
    for (double z = 0.5 * res; z < 3.5; z += res) {
      for (double y = -1.0 + 0.5 * res; y < 1.0; y += res) {
        for (double x : {-0.5 * gap - 0.5 * res, 0.5 * gap + 0.5 * res}) {
          irbl::map::VoxelKey k{};
          ASSERT_TRUE(m->key_of_point(Vec3(x, y, z), &k));
          ASSERT_EQ(m->set_state(k, irbl::map::VoxelState::kOccupied), irbl::map::MapStatus::kOk);
        }
      }
    }
    EXPECT_EQ(m->blocked_at(Vec3(0.0, 0.0, 2.0)), !open) << "delta " << delta << " gap " << gap;
  }
}

// A slab across the way (x 3-3.4 m, |y| <= 6 m) from 1.65 m up to 4.5 m: the planner's inflation
// (0.6 m at delta 0.2) leaves the voxel layer at 0.9 m free under it, 0.1 m above the 0.8 m floor,
// where the cell has no d_u of room. Without the floor margin A* goes under; with it (0.3 m, the
// default) the band starts at 1.1 m and the path stays above it (around the slab).
double lowest_path_vertex(double floor_margin) {
  PipelineConfig cfg;
  cfg.goal = Vec3(8.0, 0.0, 2.0);
  cfg.external_neighbours = true;
  cfg.planner_floor_margin = floor_margin;
  cfg.global_map.origin = Vec3(-10.0, -30.0, -1.0);
  // Vertical moves at their length (full FoV, no sensor band: no elevation limit to price), so
  // only the floor margin keeps the path from diving under the slab.
  cfg.cell.fov = irbl::cell::FieldOfView::full();
  cfg.cell_within_sensor_window = false;
  auto pipe = std::make_unique<RobotPipeline>(cfg, SensorMount{});
  EXPECT_EQ(pipe->configure_error(), nullptr);
  auto scan = std::make_unique<irbl::StaticVector<irbl::estimation::ScanPoint, irbl::cap::kMaxScanPoints>>();
  PoseEstimate pose;
  pose.p = Vec3(0.0, 0.0, 2.0);
  const double h = 0.05;
  for (double y = -6.0; y <= 6.0; y += h) {
    for (double z = 1.65; z <= 4.5; z += h) (void)scan->push_back({Vec3(3.0, y, z) - pose.p, 10.0, 0});
    for (double x = 3.0; x <= 3.4; x += h) (void)scan->push_back({Vec3(x, y, 1.65) - pose.p, 10.0, 0});
  }
  for (int k = 0; k < 5; ++k) (void)pipe->step_map(k * 100'000'000LL, scan->span(), pose);
  (void)pipe->step_plan(500'000'000LL, pose);
  const auto path = pipe->current_path();
  EXPECT_GE(path.size(), 2u);
  double lowest = 1e9;
  for (std::size_t i = 1; i < path.size(); ++i) lowest = std::min(lowest, path[i].z());
  return lowest;
}

TEST(RobotPipeline, PlannerKeepsItsFloorMargin) {
  EXPECT_LT(lowest_path_vertex(0.0), 1.0) << "without the margin the path should dive under the slab";
  EXPECT_GE(lowest_path_vertex(0.3), 1.1 - 1e-9);
}

// Mean height above p of the cell's samples (B's plain centroid, the place eq. (6) spreads c_B to)
// and their top, for a robot at 2 m in open space (floor 0.8 m, ceiling 5 m, r_s = 5 m).
std::pair<double, double> cell_sample_height(bool symmetric_slab) {
  PipelineConfig cfg;
  cfg.goal = Vec3(20.0, 0.0, 2.0);
  cfg.external_neighbours = true;
  cfg.symmetric_cell_slab = symmetric_slab;
  cfg.cell.fov = irbl::cell::FieldOfView::full();
  cfg.cell.sample_spacing = 0.35;
  cfg.global_map.origin = Vec3(-10.0, -30.0, -1.0);
  auto pipe = std::make_unique<RobotPipeline>(cfg, SensorMount{});
  EXPECT_EQ(pipe->configure_error(), nullptr);
  PoseEstimate pose;
  pose.p = Vec3(0.0, 0.0, 2.0);
  const std::span<const irbl::estimation::ScanPoint> none;
  (void)pipe->step_map(0, none, pose);
  (void)pipe->step_plan(0, pose);
  (void)pipe->step_cell(0, pose);
  const auto q = pipe->cell().samples();
  EXPECT_GT(q.size(), 100u);
  double sum = 0.0, top = -1e9;
  for (const Vec3& s : q) {
    sum += s.z() - pose.p.z();
    top = std::max(top, s.z());
  }
  return {sum / static_cast<double>(std::max<std::size_t>(q.size(), 1)), top};
}

// Analytic oracle: the ball of radius 5 cut to the slab 0.8..5 m has its centroid 0.78 m above a
// centre at 2 m; cut to p.z +- 1.2 m (the distance to the floor) it is level with p.
TEST(RobotPipeline, TheCellsSlabIsSymmetricAboutTheRobot) {
  const auto [mean_on, top_on] = cell_sample_height(true);
  EXPECT_NEAR(mean_on, 0.0, 0.05);
  EXPECT_LE(top_on, 3.2 + 1e-9);
  const auto [mean_off, top_off] = cell_sample_height(false);
  EXPECT_NEAR(mean_off, 0.78, 0.1) << "the plain geofence's slab";
  EXPECT_GT(top_off, 4.5);
}

TEST(RobotPipeline, CellSlabHalfHeightMustBePositive) {
  PipelineConfig cfg;
  cfg.cell_slab_min_half_height = 0.0;
  EXPECT_STREQ(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(), "cell slab half height invalid");
  cfg.cell_slab_min_half_height = std::nan("");
  EXPECT_NE(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(), nullptr);
}

TEST(RobotPipeline, PlannerCeilingMarginMustLeaveABand) {
  PipelineConfig cfg;
  EXPECT_EQ(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(), nullptr);
  cfg.planner_ceiling_margin = cfg.max_altitude - cfg.min_altitude;  // no band left
  EXPECT_STREQ(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(),
               "planner altitude margins invalid");
  cfg.planner_ceiling_margin = -0.1;
  EXPECT_NE(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(), nullptr);
  cfg.planner_ceiling_margin = 1.0;
  cfg.planner_floor_margin = cfg.max_altitude - cfg.min_altitude - 1.0;  // with the ceiling's, no band left
  EXPECT_NE(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(), nullptr);
  cfg.planner_floor_margin = std::nan("");
  EXPECT_NE(std::make_unique<RobotPipeline>(cfg, SensorMount{})->configure_error(), nullptr);
}

TEST(RobotPipeline, FailsafeHoldsThenDescends) {
  PipelineConfig cfg;
  cfg.goal = Vec3(20.0, 0.0, 2.0);
  cfg.external_neighbours = true;
  cfg.cell.sample_spacing = 0.4;
  auto pipe = std::make_unique<RobotPipeline>(cfg, SensorMount{});
  ASSERT_EQ(pipe->configure_error(), nullptr) << pipe->configure_error();
  PoseEstimate pose;
  pose.p = Vec3(0.0, 0.0, 2.0);
  const irbl::StaticVector<irbl::estimation::ScanPoint, 1> empty{};
  VehicleMode mode = VehicleMode::kNominal;
  Vec3 at_failsafe = Vec3::Zero();
  for (std::int64_t k = 0; k < 400 * 12; ++k) {
    const std::int64_t now = k * 2'500'000;
    if (k == 400 * 3) {
      mode = VehicleMode::kHover;
      at_failsafe = pose.p;
    }
    if (k == 400 * 6) mode = VehicleMode::kLand;
    if (k % 40 == 0) (void)pipe->step_map(now, empty.span(), pose);
    if (k % 20 == 0) (void)pipe->step_cell(now, pose);
    if (k % 4 == 0) (void)pipe->step_position(now, pose, mode);
    const auto& ref = pipe->latest_reference();
    pose.p = ref.p;
    pose.v = ref.v;
    if (k == 400 * 6 - 1) {
      // Hover: within the braking distance of where the failsafe began (5 m/s, 4 m/s^2: < 4 m).
      EXPECT_LT((pose.p - at_failsafe).head<2>().norm(), 4.0);
      EXPECT_LT(pose.v.norm(), 0.05) << "still moving after 3 s of hover";
    }
  }
  EXPECT_LT(pose.p.z(), 0.1) << "did not descend";
  EXPECT_GT(pose.p.z(), -0.05);
  EXPECT_GT(pose.p.x(), 0.5) << "never moved toward the goal before the failsafe";
}

}  // namespace
