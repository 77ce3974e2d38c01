#include "multi_robot_sim.hpp"

#include "pipeline_parameters.hpp"

#include "irbl/config/rate_groups.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <thread>

namespace irbl::simulator {
namespace {

// The rate-group table's periods in attitude ticks (config/rate_groups.hpp).
constexpr std::int64_t kTickNs = rates::group(rates::GroupId::kAttitude).period_ns;  // vehicle step too
constexpr int kTicksPerWindow = static_cast<int>(rates::ticks_per("map"));  // one LiDAR frame
constexpr int kPositionDivider = static_cast<int>(rates::ticks_per("position"));
constexpr int kCellDivider = static_cast<int>(rates::ticks_per("cell"));
constexpr int kPlannerWindowDivider = static_cast<int>(rates::task_entry("planner").divider);
constexpr double kTickS = 1e-9 * static_cast<double>(kTickNs);
constexpr double kHoldAfterGoalS = 1.0;

}  // namespace

std::string MultiRobotSim::init(const models::World& world, const SimOptions& opt) {
  world_ = &world;
  opt_ = opt;
  robots_.clear();
  const auto& tasks = world.tasks();
  if (tasks.empty()) return "world has no robot tasks (starts/goals)";
  if (tasks.size() > kMaxRobots) {
    return "world has " + std::to_string(tasks.size()) + " robots, at most " + std::to_string(kMaxRobots);
  }
  Vec3 centre = Vec3::Zero();
  for (const auto& t : tasks) centre += 0.5 * (t.start + t.goal);
  centre /= static_cast<double>(tasks.size());
  // The global map covers 100 m at its 0.2 m voxels; a wider mission (a 50-robot swarm's circle is
  // 170 m across) gets coarser voxels over the same cell count, so every start and goal is on it
  // and A* plans there too (10 m of margin around them).
  double half_extent = 50.0;
  for (const auto& t : tasks) {
    for (const Vec3& q : {t.start, t.goal}) half_extent = std::max(half_extent, (q - centre).head<2>().cwiseAbs().maxCoeff() + 10.0);
  }
  const double global_cells = static_cast<double>(std::min(cap::kGlobalMapCellsX, cap::kGlobalMapCellsY));
  const double global_resolution = std::max(cap::kGlobalMapResolution, std::ceil(2.0 * half_extent / global_cells * 20.0) / 20.0);
  half_extent = 0.5 * global_resolution * global_cells;

  for (std::size_t i = 0; i < tasks.size(); ++i) {
    RobotRecord r;
    pipeline::PipelineConfig pc;
    pipeline::set_robot_radius(pc, opt.delta);
    pc.cell.fov = opt.fov;
    pc.cell.sample_spacing = opt.cell_sample_spacing;
    pc.cell.mode = opt.method == Method::kRbl ? cell::CellMode::kRbl2D : cell::CellMode::kIrbl3D;
    pc.use_replanner = opt.method == Method::kIrbl;
    pc.goal = tasks[i].goal;
    pc.external_neighbours = opt.perfect_sensing;
    if (!std::isnan(opt.blind_coast_s)) pc.tracker.max_blind_coast_s = opt.blind_coast_s;
    pc.symmetric_cell_slab = opt.symmetric_cell_slab;
    pc.global_map.origin = Vec3(centre.x() - half_extent, centre.y() - half_extent, -1.0);
    pc.global_map.resolution = global_resolution;
    pc.waypoint.r_s = pc.cell.r_s;
    pc.waypoint.lookahead = std::min(pc.waypoint.lookahead, pc.cell.r_s);
    if (!std::isnan(opt.waypoint_lookahead)) pc.waypoint.lookahead = opt.waypoint_lookahead;
    if (!std::isnan(opt.mpc_velocity_weight)) {
      for (std::size_t c = 0; c < 3; ++c) pc.mpc.channel[c].weights.q_v = opt.mpc_velocity_weight;
    }
    // The same mount for the simulated sensor and for the pipeline's sensor-to-body transform.
    const double mount_roll = opt.lidar_mount == LidarMount::kInverted ? std::numbers::pi : 0.0;
    pipeline::SensorMount mount;
    mount.q = Eigen::Quaterniond(Eigen::AngleAxisd(mount_roll, Vec3::UnitX()));
    const models::LidarConfig window;  // the simulated MID-360's -7..52 deg, for the pipeline too
    pc.sensor_elevation_min_deg = window.v_min_deg;
    pc.sensor_elevation_max_deg = window.v_max_deg;
    pc.cell_within_sensor_window = opt.sensor_band && !opt.perfect_sensing;
    // --set last, so it wins over the options above.
    for (const std::string& o : opt.overrides) {
      if (std::string e = app::set_pipeline_parameter(pc, o); !e.empty()) return "--set " + e;
    }
    pc.waypoint.r_s = pc.cell.r_s;  // wp never beyond S, whatever was set
    r.pipe = std::make_unique<pipeline::RobotPipeline>(pc, mount);
    band_ = r.pipe->config().cell.sensor_band;
    if (const char* e = r.pipe->configure_error()) return std::string("robot ") + std::to_string(i) + ": " + e;

    models::VehicleState s0;
    s0.p = tasks[i].start;
    const Vec3 d = tasks[i].goal - tasks[i].start;
    s0.q = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Vec3::UnitZ()));
    if (opt.vehicle == VehicleKind::kQuadrotor) {
      r.quadrotor = std::make_unique<models::QuadrotorVehicle>(s0, opt.seed * 1000 + 700 + i, opt.perfect_sensing);
    } else {
      r.reference_vehicle = std::make_unique<models::ReferenceVehicle>(s0);
    }

    models::LidarConfig lc;
    lc.points_per_second = opt.lidar_points_per_second;
    lc.mount_roll_rad = mount_roll;
    lc.perfect = opt.perfect_sensing;
    lc.seed = opt.seed * 1000 + i;
    r.lidar = std::make_unique<models::LidarSim>(lc);
    r.scan = std::make_unique<models::LidarScan>();
    models::OdometryConfig oc;
    oc.perfect = opt.perfect_sensing;
    oc.seed = opt.seed * 1000 + 500 + i;
    r.odom = std::make_unique<models::OdometrySim>(oc);
    r.goal = tasks[i].goal;
    robots_.push_back(std::move(r));
  }
  window_samples_.assign(robots_.size(), std::vector<sim::RobotSample>(kTicksPerWindow));
  now_ns_ = 0;
  return {};
}

void MultiRobotSim::step_robot_window(std::size_t i, std::int64_t t0_ns,
                                      const std::vector<models::VehicleState>& frozen) {
  RobotRecord& r = robots_[i];
  // What this robot can know of the others: LiDAR markers (perception) or ground truth.
  StaticVector<models::RobotMarker, kMaxRobots - 1> markers;
  StaticVector<cell::NeighbourEstimate, kMaxRobots - 1> truth;
  for (std::size_t j = 0; j < frozen.size(); ++j) {
    if (j == i) continue;
    (void)markers.push_back(models::RobotMarker{frozen[j].p, opt_.delta, 230.0});
    (void)truth.push_back(cell::NeighbourEstimate{frozen[j].p, opt_.delta});
  }
  const std::span<const cell::NeighbourEstimate> external =
      opt_.perfect_sensing ? truth.span() : std::span<const cell::NeighbourEstimate>{};
  const auto window = t0_ns / (kTickNs * kTicksPerWindow);

  for (int k = 0; k < kTicksPerWindow; ++k) {
    const std::int64_t now = t0_ns + k * kTickNs;
    const models::VehicleState& s = r.state();
    const bool odom_fresh = k % kPositionDivider == 0;  // odometry at 100 Hz
    if (odom_fresh) {
      const models::OdometryEstimate od = r.odom->measure(s.p, s.v, s.q, kTickS * kPositionDivider);
      r.odometry.stamp_ns = now;
      r.odometry.p = od.position;
      r.odometry.v = od.velocity;
      r.odometry.q = od.orientation;
    }
    const pipeline::PoseEstimate& pose = r.odometry;
    if (k == 0) {
      (void)r.lidar->scan(*world_, s.p, s.q, markers.span(), now, r.scan.get());
      (void)r.pipe->step_map(now, r.scan->sensor_points(), pose, external);
      if (window % kPlannerWindowDivider == 0) (void)r.pipe->step_plan(now, pose);
    }
    if (k % kCellDivider == 0) {
      if (cell::is_failure(r.pipe->step_cell(now, pose, external))) ++r.cell_failures;
    }
    if (k % kPositionDivider == 0) (void)r.pipe->step_position(now, pose, pipeline::VehicleMode::kNominal);
    if (r.quadrotor) {
      r.quadrotor->step(kTickS, now, *r.pipe, pose, odom_fresh, kTickS * kPositionDivider);
    } else {
      r.reference_vehicle->step(kTickS, r.pipe->latest_reference());
    }
    const models::VehicleState& after = r.state();
    window_samples_[i][static_cast<std::size_t>(k)] = sim::RobotSample{after.p, after.v, after.a, true};
  }
}

void MultiRobotSim::run(sim::MetricsRecorder& metrics) {
  const std::size_t n = robots_.size();
  std::vector<models::VehicleState> frozen(n);
  std::vector<sim::RobotSample> tick(n);
  {
    for (std::size_t i = 0; i < n; ++i) {
      const models::VehicleState& s = robots_[i].state();
      tick[i] = sim::RobotSample{s.p, s.v, s.a, true};
    }
    metrics.record(0.0, tick);
  }
  double all_reached_at = -1.0;
  const int threads = std::max(1, std::min<int>(opt_.threads, static_cast<int>(n)));
  double next_progress = 10.0;
  while (sim_time_s() < opt_.max_time_s) {
    for (std::size_t i = 0; i < n; ++i) frozen[i] = robots_[i].state();
    const std::int64_t t0 = now_ns_;
    if (threads == 1) {
      for (std::size_t i = 0; i < n; ++i) step_robot_window(i, t0, frozen);
    } else {
      std::vector<std::thread> pool;
      for (int t = 0; t < threads; ++t) {
        pool.emplace_back([&, t] {
          for (std::size_t i = static_cast<std::size_t>(t); i < n; i += static_cast<std::size_t>(threads)) {
            step_robot_window(i, t0, frozen);
          }
        });
      }
      for (auto& th : pool) th.join();
    }
    if (recorder_) {
      for (std::size_t i = 0; i < n; ++i) recorder_->on_window(i, t0, robots_[i]);
    }
    for (int k = 0; k < kTicksPerWindow; ++k) {
      for (std::size_t i = 0; i < n; ++i) tick[i] = window_samples_[i][static_cast<std::size_t>(k)];
      metrics.record(1e-9 * static_cast<double>(t0 + (k + 1) * kTickNs), tick);
    }
    now_ns_ = t0 + kTicksPerWindow * kTickNs;
    if (all_reached_at < 0 && metrics.all_reached()) all_reached_at = sim_time_s();
    if (all_reached_at >= 0 && sim_time_s() >= all_reached_at + kHoldAfterGoalS) break;
    if (opt_.progress && sim_time_s() >= next_progress) {
      std::size_t reached = 0;
      for (const auto& m : metrics.robots()) reached += m.reached;
      std::fprintf(stderr, "  sim t=%.0f s, %zu/%zu robots at goal\n", sim_time_s(), reached, n);
      next_progress += 10.0;
    }
  }
  for (std::size_t i = 0; i < n; ++i) metrics.set_overflows(i, robots_[i].pipe->overflows());
}

}  // namespace irbl::simulator
