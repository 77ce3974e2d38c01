// irbl::cell::Cell::step end to end: safety of B by brute force over the raw inputs, the hold
// output of every failure, RBL-2D restrictions.
#include "irbl/cell/cell.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "cell_fixtures.hpp"
#include "irbl/cell/cwvd.hpp"
#include "irbl/cell/rbl2d.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::cell;

CellParams test_params() {
  CellParams p;
  p.sample_spacing = 0.3;  // ~20k grid points in S -> coarsened to the capacity; fast in Debug
  return p;
}

// Brute force: every sample of B (and c_B, p^D) against S, each neighbour's CWVD face recomputed
// from the raw positions, and every obstacle point.
void expect_cell_safe(const Cell& cell, const CellInput& in, const CellParams& params, const CellOutput& out) {
  std::vector<irbl::geom::HalfSpace> cwvd;
  for (const auto& nb : in.neighbours) {
    irbl::geom::HalfSpace h;
    ASSERT_NE(cwvd_halfspace(in.position, params.delta, nb.position, nb.radius, params.cwvd_epsilon, &h),
              CwvdStatus::kCoincident);
    cwvd.push_back(h);
  }
  auto check = [&](const Vec3& q, double tol) {
    ASSERT_LE((q - in.position).norm(), params.r_s + tol);
    for (const auto& h : cwvd) {
      ASSERT_LE(h.signed_distance(q), tol);
    }
    const double min2 = (params.delta - tol) * (params.delta - tol);
    for (const Vec3& o : in.obstacle_points) {  // plain doubles: this loop dominates in Debug+ASan
      const double dx = q.x() - o.x(), dy = q.y() - o.y(), dz = q.z() - o.z();
      ASSERT_GE(dx * dx + dy * dy + dz * dz, min2);
    }
  };
  ASSERT_GT(cell.samples().size(), 0u);
  for (const Vec3& q : cell.samples()) check(q, 0.0);
  check(out.c_b, 1e-9);
  check(out.proj_w, 1e-9);
  check(out.desired_position, 1e-9);
}

TEST(Cell, FreeSpaceStepsTowardTheWaypoint) {
  auto cell = std::make_unique<Cell>();
  const CellParams params = test_params();
  CellInput in;
  in.position = Vec3(1, 2, 3);
  in.heading = Vec3::UnitX();
  in.waypoint = Vec3(20, 2, 3);
  CellOutput out;
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  EXPECT_GT(out.c_b.x(), in.position.x() + 0.5);  // pulled toward wp
  EXPECT_NEAR(out.c_b.y(), 2.0, 1e-6);            // symmetric cell
  EXPECT_GT(out.c_s.x(), in.position.x());
  EXPECT_TRUE(out.diag.advancing);
  EXPECT_LE(out.diag.sample_count, irbl::cap::kMaxCellSamples);
  EXPECT_GE(out.diag.effective_spacing, params.sample_spacing);
  EXPECT_EQ(out.diag.cwvd_faces, 0u);
  EXPECT_DOUBLE_EQ(out.beta, params.beta_d);
  EXPECT_LT((out.p_bar - in.waypoint).norm(), 1e-12);
  EXPECT_LT((out.desired_heading - (out.c_b - in.position).normalized()).norm(), 1e-12);
  expect_cell_safe(*cell, in, params, out);
}

TEST(Cell, CiriBackExtentBoundsCBehindTheRobot) {
  // Open space behind the robot, a pair of points beside the way ahead: with the plain r_s box
  // the MVIE may grow backward; with ciri_back_extent = 1 m no sample of B lies more than 1 m behind
  // p against p_bar (analytic bound: the half-space n . q <= n . p + 1, n = -(p_bar - p)/|...|).
  const Vec3 p(0, 0, 2);
  CellInput in;
  in.position = p;
  in.heading = Vec3::UnitX();
  in.waypoint = Vec3(10, 0, 2);
  std::vector<Vec3> pts;
  for (int k = -5; k <= 5; ++k) {
    pts.emplace_back(0.9, 0.8, 2.0 + 0.1 * k);
    pts.emplace_back(0.9, -0.8, 2.0 + 0.1 * k);
  }
  in.obstacle_points = pts;
  double behind_limited = 0.0;
  double behind_free = 0.0;
  for (const double extent : {1.0, 5.0}) {
    auto cell = std::make_unique<Cell>();
    CellParams params = test_params();
    params.ciri_back_extent = extent;
    CellOutput out;
    ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
    expect_cell_safe(*cell, in, params, out);
    double behind = 0.0;
    for (const Vec3& q : cell->samples()) behind = std::max(behind, p.x() - q.x());
    (extent < params.r_s ? behind_limited : behind_free) = behind;
  }
  EXPECT_LE(behind_limited, 1.0 + 1e-9);
  EXPECT_GT(behind_free, 1.5);  // without the bound C reaches well behind (the fault it fixes)
}

TEST(Cell, CiriLineSeedSwitchesTheFirstEllipsoid) {
  // Random points 0.8-5 m from p, one CIRI iteration (C = the first separation). The first step
  // seeds CIRI with {p, p}: both starts are then spheres about p, whose tangent faces are the same
  // planes, so only the second step, seeded with {p, proj_W(c_B)}, tells them apart: the needle is
  // a thin ellipsoid about the segment, the line seed one grown to the points. Both cells must be
  // safe, and the switch must reach CIRI: B differs (volume: the points of a fixed lattice inside B).
  const Vec3 p(0, 0, 2);
  CellInput in;
  in.position = p;
  in.heading = Vec3::UnitX();
  in.waypoint = Vec3(10, 0, 2);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Vec3> pts;
  while (pts.size() < 300) {
    const Vec3 q = p + Vec3(u(rng), u(rng), u(rng));
    const double r = (q - p).norm();
    if (r > 0.8 && r < 5.0) pts.push_back(q);
  }
  in.obstacle_points = pts;
  std::array<std::size_t, 2> volume{};
  for (const bool line_seed : {false, true}) {
    auto cell = std::make_unique<Cell>();
    CellParams params = test_params();
    params.ciri_line_seed = line_seed;
    params.ciri_max_iterations = 1;
    CellOutput out;
    ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
    ASSERT_GT((out.proj_w - p).norm(), 0.1) << "a second seed apart from p";
    ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
    expect_cell_safe(*cell, in, params, out);
    std::size_t inside = 0;
    for (double x = -5.0; x <= 5.0; x += 0.25)
      for (double y = -5.0; y <= 5.0; y += 0.25)
        for (double z = -3.0; z <= 7.0; z += 0.25) inside += cell->region().contains(Vec3(x, y, z)) ? 1u : 0u;
    volume[line_seed ? 1 : 0] = inside;
  }
  EXPECT_NE(volume[0], volume[1]);
}

TEST(Cell, ASeedBeyondTheNewBackBoundRestartsFromP) {
  // RBL-2D sets p_bar = wp every step: turning wp around puts last step's proj_W(c_B), ahead of
  // p, more than ciri_back_extent behind it. CIRI must then start from {p, p}, not fail.
  auto cell = std::make_unique<Cell>();
  CellParams params = test_params();
  params.mode = CellMode::kRbl2D;
  CellInput in;
  in.position = Vec3(0, 0, 2);
  in.heading = Vec3::UnitX();
  in.waypoint = Vec3(10, 0, 2);
  CellOutput out;
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  ASSERT_GT(out.proj_w.x(), params.ciri_back_extent);  // the premise: the seed is > 1 m ahead
  in.waypoint = Vec3(-10, 0, 2);
  in.heading = -Vec3::UnitX();
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  EXPECT_LT(out.c_b.x(), -0.5);  // toward the new waypoint
  expect_cell_safe(*cell, in, params, out);
}

TEST(Cell, ForestAndNeighboursAreExcludedFromB) {
  for (const ObstacleSetMethod method : {ObstacleSetMethod::kCiri, ObstacleSetMethod::kSeparatingHalfSpaces}) {
    auto cell = std::make_unique<Cell>();
    CellParams params = test_params();
    params.obstacle_set = method;
    const Vec3 p(0, 0, 1);
    const std::vector<Vec3> cloud = irbl::cell::test::forest_cloud(p, 600, 6.0, 0.8, 42);
    const auto nbs = irbl::cell::test::neighbour_ring(p, 5, 1.5);
    CellInput in;
    in.position = p;
    in.heading = Vec3(1, 1, 0).normalized();
    in.neighbours = nbs;
    in.obstacle_points = cloud;
    in.waypoint = Vec3(15, 10, 1);
    CellOutput out;
    for (int k = 0; k < 2; ++k) {  // the second step use the CIRI seed {p, proj_W}
      const CellStatus s = cell->step(in, params, out);
      ASSERT_FALSE(is_failure(s)) << to_string(s);
      expect_cell_safe(*cell, in, params, out);
      EXPECT_EQ(out.diag.cwvd_faces, 5u);
      EXPECT_GT(out.diag.obstacle_faces, 0u);
      EXPECT_EQ(out.diag.face_count, out.diag.cwvd_faces + out.diag.obstacle_faces);
      in.position += 0.1 * (out.desired_position - in.position);
    }
  }
}

// Elevation of q seen from p (deg).
double elevation_deg(const Vec3& p, const Vec3& q) {
  const Vec3 v = q - p;
  return std::atan2(v.z(), std::hypot(v.x(), v.y())) * 180.0 / M_PI;
}

TEST(Cell, SensorBandKeepsWAboveTheBlindCone) {
  // Full FoV, the waypoint 40 deg below the horizon ahead (where the upright MID-360 is blind).
  // Without the band proj_W(c_B) and p^D go down toward it; with the -7..52 deg band every target
  // stays at or above -7 deg, and the robot still advances toward the waypoint horizontally.
  const Vec3 p(0, 0, 5);
  CellInput in;
  in.position = p;
  in.heading = Vec3::UnitX();
  in.waypoint = p + 10.0 * Vec3(std::cos(40.0 * M_PI / 180.0), 0.0, -std::sin(40.0 * M_PI / 180.0));
  CellParams params = test_params();
  params.fov = FieldOfView::full();
  CellOutput free_out;
  ASSERT_EQ(std::make_unique<Cell>()->step(in, params, free_out), CellStatus::kOk);
  EXPECT_LT(elevation_deg(p, free_out.proj_w), -20.0);
  params.sensor_band = SensorBand{-7.0, 52.0};
  ASSERT_TRUE(params.validate().ok());
  auto cell = std::make_unique<Cell>();
  CellOutput out;
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  EXPECT_GE(elevation_deg(p, out.proj_w), -7.0 - 1e-6);
  EXPECT_GE(elevation_deg(p, out.desired_position), -7.0 - 1e-6);
  EXPECT_GT(out.proj_w.x(), p.x() + 0.5);
  expect_cell_safe(*cell, in, params, out);
  // proj_W(c_B) is in W and no farther from c_B than the nearest sample of W (brute force over
  // B's samples in the band and the preset; the projection refines from that sample toward c_B).
  const FovFrame w(p, in.heading, params.fov, params.sensor_band);
  double best = 1e300;
  for (const Vec3& q : cell->samples()) {
    if (w.contains(q)) best = std::min(best, (q - out.c_b).norm());
  }
  EXPECT_TRUE(w.contains(out.proj_w));
  EXPECT_LE((out.proj_w - out.c_b).norm(), best + 1e-9);
  // A band the preset cannot meet is refused by validate().
  params.sensor_band = SensorBand{10.0, 5.0};
  EXPECT_EQ(params.validate().field, ParamField::kSensorBand);
}

CellParams full_fov_params() {
  CellParams p = test_params();
  p.fov = FieldOfView::full();
  return p;
}

// Heading +x, waypoint 10 m behind: c_B is behind the robot, so eq. (10) holds.
CellInput centroid_behind(const Vec3& p) {
  CellInput in;
  in.position = p;
  in.heading = Vec3::UnitX();
  in.waypoint = p + Vec3(-10, 0.5, 0);
  return in;
}

// Two walls of points along x at y = +-w. With w = 0.45 m and delta 0.2, B is 0.5 m wide, thinner
// than 2 d_u = 0.6 m, so no beta meets eq. (6) and p^D is capped at unmet_step_cap from p, on the
// segment p -> proj_W(c_B) (analytic). At w = 1.5 m eq. (6) holds and the step is not capped.
std::vector<Vec3> corridor_walls(const Vec3& p, double w) {
  std::vector<Vec3> pts;
  for (int i = -30; i <= 30; ++i)
    for (int k = -15; k <= 15; ++k)
      for (const double y : {-w, w}) pts.emplace_back(p.x() + 0.2 * i, p.y() + y, p.z() + 0.2 * k);
  return pts;
}

TEST(Cell, AThinCellCapsTheStepWhenEq6CannotBeMet) {
  const Vec3 p(0, 0, 2);
  for (const double w : {0.45, 1.5}) {
    const std::vector<Vec3> walls = corridor_walls(p, w);
    ASSERT_LE(walls.size(), irbl::cap::kMaxObstaclePoints);
    CellInput in;
    in.position = p;
    in.heading = Vec3::UnitX();
    in.waypoint = Vec3(20, 0, 2);
    in.obstacle_points = walls;
    CellParams capped = test_params();
    CellParams free_step = capped;
    free_step.unmet_step_cap = 0.0;  // off
    CellOutput a, b;
    auto cell_a = std::make_unique<Cell>();
    auto cell_b = std::make_unique<Cell>();
    ASSERT_EQ(cell_a->step(in, capped, a), CellStatus::kOk) << w;
    ASSERT_EQ(cell_b->step(in, free_step, b), CellStatus::kOk) << w;
    expect_cell_safe(*cell_a, in, capped, a);
    ASSERT_TRUE(a.diag.advancing && b.diag.advancing) << w;
    EXPECT_LT((a.proj_w - b.proj_w).norm(), 1e-12) << w;  // the cap changes p^D only
    const double free_len = (b.desired_position - p).norm();
    EXPECT_GT(free_len, 1.5 * capped.unmet_step_cap) << w;  // c_B is the centroid of a long B, far ahead
    EXPECT_FALSE(b.diag.step_capped);
    if (w < capped.d_u + capped.delta) {
      EXPECT_LT(cell_a->region().boundary_distance(a.c_b), capped.d_u);  // eq. (6) unmet
      EXPECT_TRUE(a.diag.step_capped);
      EXPECT_NEAR((a.desired_position - p).norm(), capped.unmet_step_cap, 1e-9);
      // On the segment p -> p^D of the uncapped cell.
      const Vec3 dir = (b.desired_position - p) / free_len;
      EXPECT_LT((a.desired_position - (p + capped.unmet_step_cap * dir)).norm(), 1e-9);
    } else {
      EXPECT_GE(cell_a->region().boundary_distance(a.c_b), capped.d_u - 1e-9);
      EXPECT_FALSE(a.diag.step_capped);
      EXPECT_LT((a.desired_position - b.desired_position).norm(), 1e-12);
    }
  }
}

TEST(Cell, HoldsAndTurnsWhenTheCentroidIsBehind) {
  auto cell = std::make_unique<Cell>();
  CellParams params = full_fov_params();
  CellInput in = centroid_behind(Vec3::Zero());
  CellOutput out;
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  EXPECT_FALSE(out.diag.advancing);
  EXPECT_LT(out.c_b.x(), 0.0);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);  // eq. (10): hold
  EXPECT_LT(out.desired_heading.x(), 0.0);                        // turn toward c_B
  // proj_W is the nearest visible point: in the front half-space, i.e. x >= 0 in the yaw frame.
  EXPECT_GE(out.proj_w.x(), -1e-9);
  EXPECT_FALSE(out.diag.centroid_visible);
}

TEST(Cell, AHoldIsLatchedWhereItStartedUntilTheRobotAdvances) {
  auto cell = std::make_unique<Cell>();
  CellParams params = full_fov_params();
  CellInput in = centroid_behind(Vec3::Zero());
  CellOutput out;
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  ASSERT_FALSE(out.diag.advancing);
  EXPECT_TRUE(out.diag.holding);
  // The robot is still braking (or its estimate drifts): the hold point stays where it began.
  const Vec3 start = in.position;
  in.position = Vec3(0.2, 0.05, 0.0);
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  ASSERT_FALSE(out.diag.advancing);
  EXPECT_LT((out.desired_position - start).norm(), 1e-15);
  // An estimate jump beyond kHoldRelatchDistance: hold at the new p instead of flying back.
  in.position = Vec3(kHoldRelatchDistance + 0.3, 0.0, 0.0);
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  ASSERT_FALSE(out.diag.advancing);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
  // Turned toward c_B: advance (p^D = proj_W(c_B)) and drop the latch; the next hold starts afresh.
  in.heading = -Vec3::UnitX();
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  ASSERT_TRUE(out.diag.advancing);
  EXPECT_FALSE(out.diag.holding);
  EXPECT_LT((out.desired_position - out.proj_w).norm(), 1e-15);
  in.heading = Vec3::UnitX();
  in.position += Vec3(-0.1, 0, 0);
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  ASSERT_FALSE(out.diag.advancing);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
}

TEST(Cell, AHoldBegunWhileMovingStartsBackAlongTheVelocityInsideB) {
  auto cell = std::make_unique<Cell>();
  CellParams params = full_fov_params();
  CellInput in = centroid_behind(Vec3(0, 0, 2));
  in.velocity = Vec3(1.0, 0.2, 0.0);
  CellOutput out;
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  ASSERT_FALSE(out.diag.advancing);
  EXPECT_LT((out.desired_position - (in.position - params.hold_brake_lead * *in.velocity)).norm(), 1e-15);
  // Latched: the next step (the robot braking on) keeps it.
  const Vec3 held = out.desired_position;
  in.position += Vec3(0.1, 0.02, 0.0);
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kOk);
  EXPECT_LT((out.desired_position - held).norm(), 1e-15);

  // The point back along the velocity is outside B (an obstacle point just behind): hold at p.
  auto fresh = std::make_unique<Cell>();
  in.position = Vec3(0, 0, 2);
  const Vec3 behind[] = {Vec3(-0.4, -0.08, 2.0)};  // 0.3 s back is (-0.3, -0.06): within delta of it
  in.obstacle_points = behind;
  ASSERT_EQ(fresh->step(in, params, out), CellStatus::kOk);
  ASSERT_FALSE(out.diag.advancing);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
  expect_cell_safe(*fresh, in, params, out);
  // And with the lead off, a hold is at p.
  params.hold_brake_lead = 0.0;
  in.obstacle_points = {};
  auto off = std::make_unique<Cell>();
  ASSERT_EQ(off->step(in, params, out), CellStatus::kOk);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
}

TEST(Cell, SeedInObstacleEscapesAwayFromThePoint) {
  auto cell = std::make_unique<Cell>();
  CellParams params = test_params();
  CellInput in;
  in.position = Vec3(1, 1, 1);
  in.heading = Vec3::UnitY();
  in.waypoint = Vec3(5, 5, 1);
  const Vec3 point[] = {in.position + Vec3(0.1, 0, 0)};
  in.obstacle_points = point;
  CellOutput out;
  EXPECT_EQ(cell->step(in, params, out), CellStatus::kSeedInObstacle);
  EXPECT_TRUE(out.diag.escaping);
  // delta 0.2 + clearance 0.1 from the point, straight away from it: x = 1.1 - 0.3.
  EXPECT_NEAR((out.desired_position - Vec3(0.8, 1, 1)).norm(), 0.0, 1e-12);
  // A neighbour right behind, closer than 2 delta (its CWVD face already excludes p, and the way
  // out goes further past it): hold instead.
  const NeighbourEstimate behind[] = {{in.position - Vec3(0.3, 0, 0), 0.2}};
  in.neighbours = behind;
  EXPECT_EQ(cell->step(in, params, out), CellStatus::kSeedInObstacle);
  EXPECT_FALSE(out.diag.escaping);
  EXPECT_TRUE(out.diag.holding);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
  // Escape off: hold.
  in.neighbours = {};
  params.escape_max_step = 0.0;
  EXPECT_EQ(cell->step(in, params, out), CellStatus::kSeedInObstacle);
  EXPECT_FALSE(out.diag.escaping);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
}

TEST(Cell, FailuresAreTypedWithHoldOutput) {
  auto cell = std::make_unique<Cell>();
  const CellParams params = test_params();
  CellInput good;
  good.position = Vec3(1, 1, 1);
  good.heading = Vec3::UnitY();
  good.waypoint = Vec3(5, 5, 1);
  CellOutput out;
  ASSERT_EQ(cell->step(good, params, out), CellStatus::kOk);

  auto expect_hold = [&](const CellInput& in, CellStatus expected) {
    CellOutput o;
    EXPECT_EQ(cell->step(in, params, o), expected) << to_string(expected);
    EXPECT_EQ(o.diag.status, expected);
    EXPECT_TRUE(is_failure(expected));
    EXPECT_TRUE(o.desired_position.allFinite());
    EXPECT_LT((o.desired_position - good.position).norm(), 1e-15);
    EXPECT_TRUE(o.desired_heading.allFinite());
  };
  CellInput in = good;
  in.position.x() = NAN;
  expect_hold(in, CellStatus::kInvalidInput);  // holds at the last finite position
  in = good;
  in.heading = Vec3::Zero();
  expect_hold(in, CellStatus::kInvalidInput);
  in = good;
  in.waypoint.z() = INFINITY;
  expect_hold(in, CellStatus::kInvalidInput);
  in = good;
  in.velocity = Vec3(NAN, 0, 0);
  expect_hold(in, CellStatus::kInvalidInput);
  const NeighbourEstimate same[] = {{good.position, 0.2}};
  in = good;
  in.neighbours = same;
  expect_hold(in, CellStatus::kNeighbourCoincident);
  // Inside an obstacle sphere with points on both sides: no way out, hold (the escape case is
  // SeedInObstacleEscapesAwayFromThePoint).
  const Vec3 touching[] = {good.position + Vec3(0.1, 0, 0), good.position - Vec3(0.1, 0, 0)};
  in = good;
  in.obstacle_points = touching;
  expect_hold(in, CellStatus::kSeedInObstacle);
  std::vector<Vec3> too_many(irbl::cap::kMaxObstaclePoints + 1, Vec3(50, 50, 50));
  in = good;
  in.obstacle_points = too_many;
  expect_hold(in, CellStatus::kTooManyObstaclePoints);
  const Vec3 nan_point[] = {Vec3(NAN, 0, 0)};
  in = good;
  in.obstacle_points = nan_point;
  expect_hold(in, CellStatus::kInvalidInput);

  CellParams bad = params;
  bad.k_wp = -1.0;
  CellOutput o;
  EXPECT_EQ(cell->step(good, bad, o), CellStatus::kInvalidParams);
  EXPECT_EQ(o.param_check.field, ParamField::kKWp);
  EXPECT_LT((o.desired_position - good.position).norm(), 1e-15);
  // A valid step afterwards works again.
  EXPECT_EQ(cell->step(good, params, o), CellStatus::kOk);
}

// Eq. (10) says hold (c_B behind), but a neighbour that cannot see us is closer than Delta_ij,
// so p is outside A: holding would leave the whole separation to a robot that does not know we are
// there. p^D is B's sample nearest p instead (brute force over the samples), which the CWVD faces
// recomputed from the raw positions accept. A neighbour that sees us yields too: the paper's hold.
TEST(Cell, AHoldWithABlindNeighbourInsideDeltaBacksIntoB) {
  auto cell = std::make_unique<Cell>();
  const CellParams params = full_fov_params();
  CellInput in = centroid_behind(Vec3(0, 0, 2));
  const NeighbourEstimate near[] = {{in.position + Vec3(0.3, 0.05, 0.0), 0.2}};  // Delta = 0.4
  in.neighbours = near;
  const std::uint8_t sees_us[] = {0};
  in.neighbour_blind = sees_us;
  CellOutput out;
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kNeighbourTooClose);
  EXPECT_FALSE(out.diag.retreating);
  EXPECT_TRUE(out.diag.holding);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
  const std::uint8_t blind[] = {1};
  in.neighbour_blind = blind;
  cell = std::make_unique<Cell>();
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kNeighbourTooClose);
  ASSERT_FALSE(out.diag.advancing);
  EXPECT_TRUE(out.diag.retreating);
  EXPECT_FALSE(out.diag.holding);
  double nearest = INFINITY;
  for (const Vec3& q : cell->samples()) nearest = std::min(nearest, (q - in.position).norm());
  EXPECT_NEAR((out.desired_position - in.position).norm(), nearest, 1e-12);
  EXPECT_GT(nearest, 0.0);
  EXPECT_GT((out.desired_position - near[0].position).norm(), (in.position - near[0].position).norm());
  expect_cell_safe(*cell, in, params, out);
  // The same hold with the neighbour beyond 2 Delta: p is in B, the hold stays at p.
  const NeighbourEstimate far[] = {{in.position + Vec3(1.5, 0.05, 0.0), 0.2}};
  in.neighbours = far;
  auto fresh = std::make_unique<Cell>();
  ASSERT_EQ(fresh->step(in, params, out), CellStatus::kOk);
  EXPECT_FALSE(out.diag.retreating);
  EXPECT_TRUE(out.diag.holding);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
}

// A robot on its floor (geofence z >= 1.4) with a neighbour 1.3 m above, in whose blind cone it is:
// A's face leaves nothing of S above the floor, so B is empty. Instead of holding under the
// neighbour, p^D is the point of S ∩ C above the floor, within neighbour_escape_reach, farthest
// outside Delta_ij: checked against a brute-force search over a 2 cm grid of the same set.
TEST(Cell, AnEmptyCellUnderABlindNeighbourEscapesSideways) {
  auto cell = std::make_unique<Cell>();
  CellParams params = full_fov_params();
  params.delta = 1.0;
  CellInput in;
  in.position = Vec3(0, 0, 1.5);
  in.heading = Vec3::UnitX();
  in.waypoint = Vec3(10, 0, 1.5);
  irbl::geom::HalfSpace floor;
  floor.n = Vec3(0, 0, -1);
  floor.d = -1.4;  // z >= 1.4
  const irbl::geom::HalfSpace fence[] = {floor};
  in.geofence = fence;
  const NeighbourEstimate above[] = {{in.position + Vec3(0.3, 0.0, 1.3), 1.0}};  // Delta = 2 m
  in.neighbours = above;
  const auto clearance = [&](const Vec3& q) { return (q - above[0].position).norm() - 2.0; };
  CellOutput out;
  // It sees us (no flag): it yields as well, and the empty cell holds as every failure.
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kEmptyCell);
  EXPECT_FALSE(out.diag.neighbour_escape);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
  // It cannot: escape.
  const std::uint8_t blind[] = {1};
  in.neighbour_blind = blind;
  cell = std::make_unique<Cell>();
  ASSERT_EQ(cell->step(in, params, out), CellStatus::kEmptyCell);
  ASSERT_TRUE(out.diag.neighbour_escape);
  EXPECT_FALSE(out.diag.holding);
  const Vec3 t = out.desired_position;
  EXPECT_GE(t.z(), 1.4 - 1e-9);
  EXPECT_LE((t - in.position).norm(), params.neighbour_escape_reach + 1e-9);
  EXPECT_LT(t.x(), in.position.x());  // away from the neighbour, which is ahead in x
  double best = -INFINITY;
  const double reach = params.neighbour_escape_reach;
  for (double x = -reach; x <= reach; x += 0.02)
    for (double y = -reach; y <= reach; y += 0.02)
      for (double z = -0.1; z <= reach; z += 0.02) {
        const Vec3 q = in.position + Vec3(x, y, z);
        if (q.z() < 1.4 || (q - in.position).norm() > reach) continue;
        best = std::max(best, clearance(q));
      }
  EXPECT_GT(clearance(t), clearance(in.position) + 0.5);
  EXPECT_GT(clearance(t), best - 0.3);  // the cell's samples are 0.3 m apart or finer
  EXPECT_LE(clearance(t), best + 0.03);

  // Escape off: the empty cell holds at p, as every failure.
  params.neighbour_escape_reach = 0.0;
  auto off = std::make_unique<Cell>();
  ASSERT_EQ(off->step(in, params, out), CellStatus::kEmptyCell);
  EXPECT_FALSE(out.diag.neighbour_escape);
  EXPECT_TRUE(out.diag.holding);
  EXPECT_LT((out.desired_position - in.position).norm(), 1e-15);
  // Flags that do not match the neighbours: invalid input.
  const std::uint8_t two[] = {1, 0};
  in.neighbour_blind = two;
  EXPECT_EQ(off->step(in, params, out), CellStatus::kInvalidInput);
  // Out of range: a typed parameter error.
  params.neighbour_escape_reach = params.r_s + 1.0;
  EXPECT_EQ(params.validate().field, ParamField::kNeighbourEscapeReach);
  EXPECT_STREQ(to_string(ParamField::kNeighbourEscapeReach), "neighbour_escape_reach");
}

TEST(Cell, TooManyNeighboursKeepsTheNearest) {
  auto cell = std::make_unique<Cell>();
  const CellParams params = test_params();
  const Vec3 p = Vec3::Zero();
  // kMaxNeighbours far neighbours all around, plus one near neighbour straight ahead: it must be kept.
  auto nbs = irbl::cell::test::neighbour_ring(p, static_cast<int>(irbl::cap::kMaxNeighbours), 4.0);
  nbs.push_back({Vec3(1.0, 0, 0), 0.2});
  CellInput in;
  in.position = p;
  in.heading = Vec3::UnitX();
  in.neighbours = nbs;
  in.waypoint = Vec3(10, 0, 0);
  CellOutput out;
  EXPECT_EQ(cell->step(in, params, out), CellStatus::kNeighboursTruncated);
  EXPECT_EQ(out.diag.neighbours_used, irbl::cap::kMaxNeighbours);
  for (const Vec3& q : cell->samples()) {
    ASSERT_LE(q.x(), 0.5 + 1e-12);  // the near neighbour's bisector at x = 0.5
  }
}

TEST(Cell, Rbl2dIsPlanarWithGoalAsPBar) {
  auto rbl = std::make_unique<Rbl2dCell>();
  const CellParams params = test_params();
  const Vec3 p(0, 0, 2);
  const std::vector<Vec3> cloud = irbl::cell::test::forest_cloud(p, 400, 6.0, 0.8, 9);
  CellInput in;
  in.position = p;
  in.heading = Vec3::UnitY();  // the centroid is to the side: RBL-2D still advances (FoV 360)
  in.obstacle_points = cloud;
  in.waypoint = Vec3(12, 0, 5);
  CellOutput out;
  for (int k = 0; k < 3; ++k) {
    ASSERT_FALSE(is_failure(rbl->step(in, params, out)));
    EXPECT_TRUE(out.diag.advancing);
    EXPECT_LT((out.p_bar - Vec3(12, 0, 2)).norm(), 1e-12);  // p_bar = goal, in the plane
    EXPECT_FALSE(out.diag.p_bar_rotated);
    for (const Vec3& q : rbl->cell().samples()) {
      ASSERT_EQ(q.z(), p.z());
    }
    EXPECT_DOUBLE_EQ(out.c_b.z(), p.z());
    EXPECT_DOUBLE_EQ(out.c_s.z(), p.z());
    EXPECT_LT((out.proj_w - out.c_b).norm(), 1e-15);  // W = B
    expect_cell_safe(rbl->cell(), in, rbl2d_params(params), out);
  }
}

}  // namespace

// A geofence the robot is outside on both sides (floor above the ceiling) is moved to pass through
// p on both sides: the slab is one plane and B has no interior, so the cell holds (typed) and its
// output stays in the fence (the plane z = p.z).
TEST(Cell, AZeroThicknessGeofenceIsTypedAndKeepsToItsPlane) {
  auto cell = std::make_unique<Cell>();
  const CellParams params = test_params();
  const Vec3 p(0, 0, 2);
  const std::array<irbl::geom::HalfSpace, 2> fence{irbl::geom::HalfSpace{-Vec3::UnitZ(), -3.0},
                                                   irbl::geom::HalfSpace{Vec3::UnitZ(), 1.0}};
  CellInput in;
  in.position = p;
  in.heading = Vec3::UnitX();
  in.waypoint = Vec3(10, 0, 2);
  in.geofence = fence;
  CellOutput out;
  EXPECT_EQ(cell->step(in, params, out), CellStatus::kEmptyCell);
  EXPECT_TRUE(out.diag.holding);
  EXPECT_NEAR(out.desired_position.z(), p.z(), 1e-9);
  for (const Vec3& q : cell->samples()) EXPECT_NEAR(q.z(), p.z(), 1e-9);
}
