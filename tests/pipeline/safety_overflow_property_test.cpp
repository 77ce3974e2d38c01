// RapidCheck: whatever the crowd and the clutter, and whichever capacities overflow on the way
// (scan points, bright returns, marker clusters, tracks, the map query's obstacle points, CIRI's
// faces, the cell's neighbours), the cell the real pipeline computes is safe against the whole
// world, not against what it kept. Each case builds up to 100 robots and up to 20,000 occupied
// voxels around one robot, runs them through its RobotPipeline (LiDAR returns -> marker detector,
// tracker, local map, obstacle query -> cell) and checks every sample of B and p^D by brute force:
//  - at least delta from every occupied voxel centre of the world;
//  - inside the CWVD face (eqs. 1-3) of every robot within 2 r_s, from its true position.
// The local map clears no free space here (free_range 1 mm): carving is the map's own semantics,
// tested with the map; here every voxel of the world stays occupied once seen.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <unordered_set>
#include <vector>

#include "irbl/cell/cwvd.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"

namespace {

using irbl::Vec3;
using irbl::pipeline::Capacity;
using irbl::pipeline::PipelineConfig;
using irbl::pipeline::PoseEstimate;
using irbl::pipeline::RobotPipeline;

constexpr double kRes = irbl::cap::kLocalMapResolution;
constexpr double kDelta = 0.2;
// A tracked robot's estimate is off by a few cm (marker bias correction on a dozen returns; seen up
// to 0.08 m), which moves its CWVD face by up to e/2 and turns it by e/d: a point q of B may then
// lie up to e/2 + |q - p| e / d past the face of the true position. The tracking error is not what
// this property is about, so that much is allowed for a robot with a track within this of it; a
// robot without one (left out by a capacity) gets no allowance at all.
constexpr double kTrackMatch = 0.3;

struct Key {
  int x, y, z;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    const auto u = [](int v) { return static_cast<std::size_t>(static_cast<std::uint32_t>(v)); };
    return u(k.x) * 73856093U ^ u(k.y) * 19349663U ^ u(k.z) * 83492791U;
  }
};
Vec3 centre_of(const Key& k) { return Vec3((k.x + 0.5) * kRes, (k.y + 0.5) * kRes, (k.z + 0.5) * kRes); }

// Returns on the side of a marker sphere that faces the sensor at o.
void marker_returns(std::mt19937& rng, const Vec3& o, const Vec3& c, int n,
                    std::vector<irbl::estimation::ScanPoint>& out) {
  const Vec3 w = (c - o).normalized();
  const double D = (c - o).norm();
  const double cos_max = std::sqrt(1.0 - (kDelta / D) * (kDelta / D));
  const Vec3 u = w.unitOrthogonal();
  const Vec3 v = w.cross(u);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int got = 0; got < n;) {
    const double ct = 1.0 - U(rng) * (1.0 - cos_max);
    const double st = std::sqrt(1.0 - ct * ct);
    const double a = 2.0 * std::numbers::pi * U(rng);
    const Vec3 d = ct * w + st * (std::cos(a) * u + std::sin(a) * v);
    const Vec3 oc = o - c;
    const double b = oc.dot(d);
    const double disc = b * b - (oc.squaredNorm() - kDelta * kDelta);
    if (disc < 0.0) continue;
    out.push_back({o + (-b - std::sqrt(disc)) * d, 220.0, 0});
    ++got;
  }
}

struct CaseResult {
  bool safe = true;
  std::string why;
  irbl::pipeline::OverflowSnapshot overflows;
  bool ciri_face_capacity = false;
  std::size_t checked = 0;
  std::uint32_t far_points = 0;  ///< obstacle points beyond CIRI's input that the cell checked against C
};

// lopsided: most robots and voxels packed behind the robot (x < p.x), a few ahead and farther.
// The capacities then keep only what is behind, and only the shrink rules keep B short of what is
// ahead; uniform clutter surrounds p, so its nearest items alone already fence B in.
CaseResult run_case(std::uint32_t seed, int n_robots, int n_voxels, double spread, bool lopsided,
                    int scan_copies = 1) {
  CaseResult res;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::uniform_real_distribution<double> U01(0.0, 1.0);

  const Vec3 p(0.05, 0.05, 2.55);
  std::vector<Vec3> robots;
  for (int tries = 0; static_cast<int>(robots.size()) < n_robots && tries < 20000; ++tries) {
    Vec3 c = p + Vec3(11.0 * U(rng), 11.0 * U(rng), 1.4 * U(rng));
    if (lopsided) {
      const bool ahead = static_cast<int>(robots.size()) >= n_robots * 6 / 7;
      c.x() = ahead ? p.x() + 6.0 + 3.0 * U01(rng) : p.x() - 0.9 - 3.1 * U01(rng);
      if (!ahead) c.y() = p.y() + 4.0 * U(rng);
    }
    if ((c - p).norm() < 0.9) continue;
    bool clear = true;
    for (const Vec3& o : robots) clear = clear && (o - c).norm() >= 2.0 * kDelta + 0.3;
    if (clear) robots.push_back(c);
  }
  std::unordered_set<Key, KeyHash> voxels;
  std::vector<Key> voxel_list;
  for (int tries = 0; static_cast<int>(voxel_list.size()) < n_voxels && tries < 10 * n_voxels + 200000; ++tries) {
    Vec3 q = p + Vec3(spread * U(rng), spread * U(rng), 1.9 * U(rng));
    if (lopsided) {
      const bool ahead = static_cast<int>(voxel_list.size()) >= n_voxels * 19 / 20;
      q.x() = ahead ? p.x() + 2.5 + 2.5 * U01(rng) : p.x() - 0.8 - std::max(0.5, spread - 0.8) * U01(rng);
    }
    const Key k{static_cast<int>(std::floor(q.x() / kRes)), static_cast<int>(std::floor(q.y() / kRes)),
                static_cast<int>(std::floor(q.z() / kRes))};
    const Vec3 c = centre_of(k);
    if ((c - p).norm() < 0.7) continue;
    bool off_robots = true;
    for (const Vec3& o : robots) off_robots = off_robots && (o - c).norm() >= kDelta + 0.3;
    if (off_robots && voxels.insert(k).second) voxel_list.push_back(k);
  }

  PipelineConfig cfg;
  irbl::pipeline::set_robot_radius(cfg, kDelta);
  cfg.goal = p + Vec3(30.0, 3.0, 0.0);
  cfg.use_replanner = false;
  cfg.cell.fov = irbl::cell::FieldOfView::full();
  cfg.cell_within_sensor_window = false;
  cfg.cell.sample_spacing = 0.3;
  cfg.local_map.free_range = 1e-3;  // > 0 (config check): the beams clear nothing past the sensor voxel
  cfg.global_map.origin = Vec3(-40.0, -40.0, -1.0);
  auto pipe = std::make_unique<RobotPipeline>(cfg, irbl::pipeline::SensorMount{});
  if (pipe->configure_error() != nullptr) return {false, pipe->configure_error(), {}, false, 0};

  // Frames in the sensor frame (= world frame shifted to p: identity attitude and mount). Each
  // carries every marker and one chunk of the voxels (more voxels than a scan holds reach the map
  // over several frames), repeated scan_copies times within the frame to overflow the scan capacity
  // when asked.
  std::vector<irbl::estimation::ScanPoint> markers;
  for (const Vec3& c : robots) marker_returns(rng, p, c, 12, markers);
  constexpr std::size_t kChunk = 20000;
  const std::size_t chunks = std::max<std::size_t>(1, (voxel_list.size() + kChunk - 1) / kChunk);
  PoseEstimate pose;
  pose.p = p;
  std::int64_t now = 0;
  std::vector<irbl::estimation::ScanPoint> scan;
  for (std::size_t f = 0; f < chunks + 3; ++f, now += 100'000'000) {  // tracks confirm, voxels saturate
    scan.clear();
    const std::size_t lo = (f % chunks) * kChunk, hi = std::min(voxel_list.size(), lo + kChunk);
    for (int copy = 0; copy < scan_copies; ++copy) {
      for (std::size_t i = lo; i < hi; ++i) scan.push_back({centre_of(voxel_list[i]) - p, 10.0, 0});
      for (const auto& m : markers) scan.push_back({m.p - p, m.reflectivity, 0});
    }
    pose.stamp_ns = now;
    (void)pipe->step_map(now, scan, pose);
  }
  const irbl::cell::CellStatus st = pipe->step_cell(now, pose);
  const irbl::cell::CellOutput& out = pipe->last_cell_output();
  res.overflows = pipe->overflows();
  res.ciri_face_capacity = out.diag.ciri_face_capacity;
  res.far_points = out.diag.far_points;

  std::vector<Vec3> check(pipe->cell().samples().begin(), pipe->cell().samples().end());
  if (irbl::cell::is_failure(st)) check.clear();  // the samples are not B then: only p^D counts
  check.push_back(out.desired_position);
  res.checked = check.size();
  const int reach = static_cast<int>(std::ceil(kDelta / kRes)) + 1;
  const double r_s = cfg.cell.r_s;
  std::vector<double> track_error(robots.size(), 0.0);
  for (std::size_t j = 0; j < robots.size(); ++j) {
    for (const auto& nb : pipe->last_neighbours()) {
      const double e = (nb.position - robots[j]).norm();
      if (e < kTrackMatch) track_error[j] = e;
    }
  }
  for (const Vec3& q : check) {
    const Key kq{static_cast<int>(std::floor(q.x() / kRes)), static_cast<int>(std::floor(q.y() / kRes)),
                 static_cast<int>(std::floor(q.z() / kRes))};
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          const Key k{kq.x + dx, kq.y + dy, kq.z + dz};
          if (voxels.count(k) != 0 && (q - centre_of(k)).norm() < kDelta - 1e-9) {
            return {false, "a point of B is within delta of an obstacle voxel", res.overflows, res.ciri_face_capacity, 0};
          }
        }
    for (std::size_t j = 0; j < robots.size(); ++j) {
      const Vec3& c = robots[j];
      const double d = (c - p).norm();
      if (d >= 2.0 * r_s) continue;
      irbl::geom::HalfSpace h;
      const double allowance = track_error[j] / 2.0 + (q - p).norm() * track_error[j] / d + 1e-9;
      if (irbl::cell::cwvd_halfspace(p, kDelta, c, kDelta, cfg.cell.cwvd_epsilon, &h) != irbl::cell::CwvdStatus::kOk ||
          h.signed_distance(q) > allowance) {
        return {false,
                "a point of B is past the CWVD face of a robot " + std::to_string(d) + " m away by " +
                    std::to_string(h.signed_distance(q)) + " m (track error " + std::to_string(track_error[j]) +
                    ", S radius " + std::to_string(out.diag.sensing_radius) + ", " +
                    std::to_string(pipe->last_neighbours().size()) + " neighbours, status " + irbl::cell::to_string(st) +
                    ")",
                res.overflows, res.ciri_face_capacity, 0};
      }
    }
  }
  return res;
}

RC_GTEST_PROP(SafetyOverflow, TheCellIsSafeAgainstTheWholeWorld, ()) {
  // Sizes drawn from the case's own generator (RapidCheck's ranges scale with its size parameter,
  // which keeps most cases small): half the cases hold more robots than the capacities.
  const auto seed = *rc::gen::inRange<std::uint32_t>(1, 1000000);
  std::mt19937 sizes(seed);
  const int n_robots = std::uniform_int_distribution<int>(0, 100)(sizes);
  const int n_voxels = std::uniform_int_distribution<int>(0, 20000)(sizes);
  const double spread = std::uniform_real_distribution<double>(3.0, 9.0)(sizes);
  const bool lopsided = sizes() % 2 == 0;
  const CaseResult r = run_case(seed, n_robots, n_voxels, spread, lopsided);
  RC_LOG() << "seed " << seed << ": " << n_robots << " robots, " << n_voxels << " voxels within " << spread << " m"
           << (lopsided ? " (lopsided)" : "") << ": " << r.why;
  RC_ASSERT(r.safe);
  RC_TAG(r.overflows[Capacity::kObstaclePoints] > 0 ? "obstacle points overflowed" : "obstacle points fitted");
  RC_TAG(r.overflows[Capacity::kNeighbourTracks] + r.overflows[Capacity::kMarkerDetections] > 0 ? "neighbours overflowed"
                                                                                              : "neighbours fitted");
  RC_TAG(r.ciri_face_capacity ? "CIRI out of faces" : "CIRI faces fitted");
}

// The same check at the edges, with the overflows it must go through asserted (not vacuous).
TEST(SafetyOverflow, HundredRobotsAndTwentyThousandVoxelsOverflowEveryNeighbourCapacitySafely) {
  const CaseResult r = run_case(7, 100, 20000, 3.0, /*lopsided=*/true, /*scan_copies=*/2);
  EXPECT_TRUE(r.safe) << r.why;
  EXPECT_GT(r.checked, 100u);
  EXPECT_GT(r.overflows[Capacity::kScanPoints], 0u);
  EXPECT_GT(r.overflows[Capacity::kMarkerDetections], 0u);
  // 20,000 voxels fit the query, more than CIRI's input: the farther ones are checked against C.
  EXPECT_EQ(r.overflows[Capacity::kObstaclePoints], 0u);
  EXPECT_GT(r.far_points, 1000u);
}

TEST(SafetyOverflow, MoreVoxelsThanTheMapQueryHoldsShrinkTheCellSafely) {
  const std::size_t n = irbl::cap::kMaxObstacleQueryPoints + 6000;
  const CaseResult r = run_case(11, 30, static_cast<int>(n), 3.5, /*lopsided=*/true);
  EXPECT_TRUE(r.safe) << r.why;
  EXPECT_GT(r.checked, 10u);
  EXPECT_GT(r.overflows[Capacity::kObstaclePoints], 0u);
  EXPECT_GT(r.far_points, 20000u);
}

}  // namespace
