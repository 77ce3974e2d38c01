// Round trip: synthetic sensor data from the simulator (MID-360 LiDAR sim, odometry sim, an IMU
// of the flown trajectory) is (a) fed directly to a lockstep run of RobotPipeline's step
// functions and (b) written to a rosbag, read back by the rosbag replay HAL and fed to an
// identical pipeline. Oracle: run (a). Both runs must produce the same map, planner, cell,
// position and attitude outputs. Clouds, IMU, positions and attitudes pass the bag bit-exact;
// the odometry velocity is stored in the body frame (nav_msgs/Odometry's twist is in
// child_frame_id) and rotated back, so it can differ in the last bit: outputs are compared to
// 1e-9 (m, rad, normalised command) and every status exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "irbl/hal/ros/rosbag_replay.hpp"
#include "irbl/hal/ros/rosbag_writer.hpp"
#include "irbl/hal/ros/sensor_queues.hpp"
#include "irbl/models/lidar_sim.hpp"
#include "irbl/models/odometry_sim.hpp"
#include "irbl/models/sim_rng.hpp"
#include "irbl/models/world_generators.hpp"
#include "lockstep_runner.hpp"

using namespace irbl;
using namespace irbl::hal::rosbridge;
using rosapp::LockstepTrace;

namespace {

constexpr std::int64_t kT0 = 1'000'000'000;  // bag time must be > 0
constexpr std::int64_t kDuration = 6'000'000'000;
constexpr std::uint64_t kSeed = 7;

struct Recording {
  std::vector<std::unique_ptr<hal::LidarFrame>> frames;
  std::vector<hal::OdometrySample> odom;
  std::vector<hal::ImuSample> imu;
  Vec3 goal = Vec3::Zero(), origin = Vec3::Zero();
};

// Robot 0 flies its task line at 1 m/s; another robot (seen only through its LiDAR markers)
// flies beside it, 3 m ahead and 1.2 m to the left.
Recording record() {
  Recording rec;
  models::GeneratorParams gp;
  gp.scenario = models::Scenario::kCrossingObstacles;
  gp.robots = 2;
  gp.seed = kSeed;
  gp.delta = 0.2;
  models::GeneratorInfo info;
  const models::World world = models::generate_world(gp, &info);
  EXPECT_TRUE(info.ok) << info.message;
  const auto& tasks = world.tasks();
  rec.goal = tasks[0].goal;
  rec.origin = Vec3(0.5 * (tasks[0].start.x() + tasks[0].goal.x()) - 50.0,
                    0.5 * (tasks[0].start.y() + tasks[0].goal.y()) - 50.0, -1.0);
  auto along = [&](std::size_t i, double t) {
    const Vec3 d = (tasks[i].goal - tasks[i].start).normalized();
    return std::pair<Vec3, Vec3>{tasks[i].start + d * t, d};
  };
  models::LidarConfig lc;
  lc.seed = kSeed * 1000;
  models::LidarSim lidar(lc);
  auto scan = std::make_unique<models::LidarScan>();
  models::OdometryConfig oc;
  oc.seed = kSeed * 1000 + 500;
  models::OdometrySim odom(oc);
  models::SimRng imu_noise(kSeed * 1000 + 700);
  for (std::int64_t t = 0; t < kDuration; t += 2'500'000) {
    const double ts = 1e-9 * static_cast<double>(t);
    const auto [p, d] = along(0, ts);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Vec3::UnitZ()));
    const std::int64_t stamp = kT0 + t;
    hal::ImuSample s;  // constant velocity, level: specific force = -g in the body frame, plus noise
    s.stamp_ns = stamp;
    s.gyro = Vec3(imu_noise.normal(), imu_noise.normal(), imu_noise.normal()) * 0.003;
    s.accel = q.conjugate() * Vec3(0, 0, 9.81) + Vec3(imu_noise.normal(), imu_noise.normal(), imu_noise.normal()) * 0.05;
    rec.imu.push_back(s);
    if (t % 10'000'000 == 0) {
      const models::OdometryEstimate e = odom.measure(p, d, q, 0.01);
      rec.odom.push_back(hal::OdometrySample{stamp, e.position, e.orientation, e.velocity});
    }
    if (t % 100'000'000 == 0) {
      StaticVector<models::RobotMarker, 4> others;
      (void)others.push_back(models::RobotMarker{p + 3.0 * d + 1.2 * Vec3(-d.y(), d.x(), 0.0), 0.2, 230.0});
      (void)lidar.scan(world, p, q, others.span(), stamp, scan.get());
      auto f = std::make_unique<hal::LidarFrame>();
      models::to_hal_frame(*scan, f.get());
      rec.frames.push_back(std::move(f));
    }
  }
  return rec;
}

std::unique_ptr<pipeline::RobotPipeline> make_pipeline(const Recording& rec) {
  pipeline::PipelineConfig pc;
  pc.goal = rec.goal;
  pc.global_map.origin = rec.origin;
  pc.markers.marker_radius = 0.2;
  pc.markers.max_cluster_extent = std::max(pc.markers.max_cluster_extent, 0.9);
  pc.waypoint.r_s = pc.cell.r_s;
  auto p = std::make_unique<pipeline::RobotPipeline>(pc, pipeline::SensorMount{});
  EXPECT_EQ(p->configure_error(), nullptr);
  return p;
}

// Run (a): the recorded samples pushed straight into the HAL queues at their stamps.
LockstepTrace run_direct(const Recording& rec) {
  auto pipe = make_pipeline(rec);
  auto q = std::make_unique<SensorQueues>();
  rosapp::LockstepRunner run(*pipe, q->lidar, q->odometry, &q->imu);
  LockstepTrace tr;
  run.set_trace(&tr);
  std::size_t fi = 0, oi = 0, ii = 0;
  for (std::int64_t now = kT0; now < kT0 + kDuration; now += rosapp::kLockstepTickNs) {
    for (; oi < rec.odom.size() && rec.odom[oi].stamp_ns <= now; ++oi) q->odometry.push(rec.odom[oi]);
    for (; ii < rec.imu.size() && rec.imu[ii].stamp_ns <= now; ++ii) q->imu.push(rec.imu[ii]);
    for (; fi < rec.frames.size() && rec.frames[fi]->stamp_ns <= now; ++fi) {
      hal::LidarFrame* f = q->lidar.begin_write();
      *f = *rec.frames[fi];
      q->lidar.commit(f);
    }
    run.tick(now);
  }
  return tr;
}

void expect_near(const Vec3& a, const Vec3& b, const char* what, std::size_t i) {
  EXPECT_LE((a - b).norm(), 1e-9) << what << " #" << i << ": " << a.transpose() << " vs " << b.transpose();
}

}  // namespace

TEST(BagRoundTrip, ReplayedBagGivesTheSamePipelineOutputsAsDirectSimData) {
  const Recording rec = record();
  ASSERT_EQ(rec.frames.size(), 60u);
  const std::string bag = std::string(::testing::TempDir()) + "irbl_roundtrip.bag";
  {
    BagWriter w;
    ASSERT_EQ(w.open(bag), "");
    // Interleave by stamp as a recorder would (odometry, IMU, then the frame of that instant).
    std::size_t fi = 0, oi = 0;
    for (const hal::ImuSample& s : rec.imu) {
      for (; oi < rec.odom.size() && rec.odom[oi].stamp_ns <= s.stamp_ns; ++oi) {
        w.write_odometry("/aft_mapped_to_init", "camera_init", "aft_mapped", rec.odom[oi]);
      }
      w.write_imu("/livox/imu", "livox_frame", s);
      for (; fi < rec.frames.size() && rec.frames[fi]->stamp_ns <= s.stamp_ns; ++fi) {
        w.write_cloud("/livox/lidar", "livox_frame", *rec.frames[fi]);
      }
    }
  }

  const LockstepTrace a = run_direct(rec);

  LockstepTrace b;
  {
    auto pipe = make_pipeline(rec);
    RosbagReplay replay;
    ASSERT_EQ(replay.open(bag, RosTopics{"/livox/lidar", "/aft_mapped_to_init", "/livox/imu"}), "");
    rosapp::LockstepRunner run(*pipe, replay.lidar(), replay.odometry(), &replay.imu());
    run.set_trace(&b);
    for (std::int64_t now = kT0; now < kT0 + kDuration; now += rosapp::kLockstepTickNs) {
      ASSERT_EQ(replay.pump_until(now), "");
      run.tick(now);
    }
    EXPECT_TRUE(replay.at_end());
    EXPECT_EQ(replay.stats().clouds, 60u);
    EXPECT_EQ(replay.stats().odometry, rec.odom.size());
    EXPECT_EQ(replay.stats().imu, rec.imu.size());
    EXPECT_EQ(replay.queues().lidar.frames_dropped(), 0u);
    EXPECT_EQ(replay.clock().now_ns(), kT0 + kDuration - rosapp::kLockstepTickNs);
  }

  // The runs did real work (so equality means something).
  ASSERT_EQ(a.map.size(), 60u);
  std::size_t ok_cells = 0, with_neighbours = 0, paths = 0;
  for (const auto& c : a.cell) ok_cells += !cell::is_failure(c.status) && c.samples > 0;
  for (const auto& m : a.map) with_neighbours += !m.neighbours.empty();
  for (const auto& p : a.plan) paths += p.path.size() >= 2;
  EXPECT_GT(ok_cells, 100u);
  EXPECT_GT(with_neighbours, 0u);
  EXPECT_GT(paths, 0u);
  ASSERT_GT(a.attitude.size(), 2000u);

  ASSERT_EQ(a.map.size(), b.map.size());
  for (std::size_t i = 0; i < a.map.size(); ++i) {
    EXPECT_EQ(a.map[i].t, b.map[i].t);
    EXPECT_EQ(a.map[i].points_in, b.map[i].points_in);
    EXPECT_EQ(a.map[i].markers, b.map[i].markers);
    ASSERT_EQ(a.map[i].neighbours.size(), b.map[i].neighbours.size()) << "map #" << i;
    for (std::size_t k = 0; k < a.map[i].neighbours.size(); ++k) expect_near(a.map[i].neighbours[k], b.map[i].neighbours[k], "neighbour", i);
  }
  ASSERT_EQ(a.plan.size(), b.plan.size());
  for (std::size_t i = 0; i < a.plan.size(); ++i) {
    EXPECT_EQ(a.plan[i].status, b.plan[i].status);
    ASSERT_EQ(a.plan[i].path.size(), b.plan[i].path.size()) << "plan #" << i;
    for (std::size_t k = 0; k < a.plan[i].path.size(); ++k) expect_near(a.plan[i].path[k], b.plan[i].path[k], "path", i);
  }
  ASSERT_EQ(a.cell.size(), b.cell.size());
  for (std::size_t i = 0; i < a.cell.size(); ++i) {
    EXPECT_EQ(a.cell[i].status, b.cell[i].status) << "cell #" << i;
    EXPECT_EQ(a.cell[i].samples, b.cell[i].samples) << "cell #" << i;
    expect_near(a.cell[i].c_b, b.cell[i].c_b, "c_B", i);
    expect_near(a.cell[i].proj_w, b.cell[i].proj_w, "proj_W", i);
    expect_near(a.cell[i].waypoint, b.cell[i].waypoint, "wp", i);
    EXPECT_NEAR(a.cell[i].beta, b.cell[i].beta, 1e-9);
  }
  ASSERT_EQ(a.position.size(), b.position.size());
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    expect_near(a.position[i].p, b.position[i].p, "reference p", i);
    EXPECT_NEAR(a.position[i].heading, b.position[i].heading, 1e-9);
  }
  ASSERT_EQ(a.attitude.size(), b.attitude.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.attitude.size(); ++i) {
    for (std::size_t m = 0; m < 4; ++m) worst = std::max(worst, std::fabs(a.attitude[i].command[m] - b.attitude[i].command[m]));
  }
  EXPECT_LE(worst, 1e-9);
}
