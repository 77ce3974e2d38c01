#pragma once
// The rate-group tasks of irbl-flight (PX4-style work items): each wraps one step function of the
// core pipeline and reads its inputs from the FlightBackend's HAL interfaces. Nothing here knows
// which backend runs. Every member is allocated before the executive starts; run() allocates
// nothing (the RT allocation counter checks it).
#include <algorithm>
#include <atomic>
#include <cstdint>

#include "flight_backend.hpp"
#include "flight_log_format.hpp"
#include "irbl/hal/scheduler.hpp"
#include "irbl/hal/log_sink.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::app {

inline pipeline::PoseEstimate pose_of(const hal::OdometrySample& o) {
  pipeline::PoseEstimate p;
  p.stamp_ns = o.stamp_ns;
  p.p = o.position;
  p.v = o.velocity;
  p.q = o.attitude;
  return p;
}

/// Shared, written by the attitude group only (the failsafe authority); read by the others.
struct FlightState {
  std::atomic<pipeline::VehicleMode> mode{pipeline::VehicleMode::kNominal};
  std::atomic<std::uint64_t> heartbeat{0};  ///< attitude cycles (the systemd watchdog feeds on it)
};

// Flight-log records: LogKind and each kind's fields are the table of flight_log_format.hpp, and
// the tasks below fill values[] by field name (log_field).
inline constexpr std::int64_t kMotorsLogPeriodNs = 20'000'000;  ///< 50 Hz

struct MapTask final : hal::Task {
  pipeline::RobotPipeline& pipe;
  hal::LidarSource& lidar;
  hal::OdometrySource& odom;
  hal::LogSink* log;
  hal::OdometrySample last{};
  StaticVector<estimation::ScanPoint, cap::kMaxScanPoints> points;
  std::uint32_t seq = 0;
  MapTask(pipeline::RobotPipeline& p, hal::LidarSource& l, hal::OdometrySource& o, hal::LogSink* lg)
      : pipe(p), lidar(l), odom(o), log(lg) {}
  void run(std::int64_t now) override {
    (void)odom.poll(last);
    const hal::LidarFrame* f = lidar.acquire_frame();
    if (!f) return;
    points.clear();
    for (std::uint32_t i = 0; i < f->count; ++i) {
      const hal::LidarPoint& lp = f->points[i];
      (void)points.push_back(
          estimation::ScanPoint{Vec3(lp.x, lp.y, lp.z), static_cast<double>(lp.reflectivity), f->stamp_ns + lp.dt_ns});
    }
    lidar.release_frame(f);
    const pipeline::MapStepReport rep = pipe.step_map(now, points.span(), pose_of(last));
    if (log) {
      hal::LogRecord r;
      r.stamp_ns = now;
      r.kind = static_cast<std::uint16_t>(LogKind::kMap);
      r.seq = seq++;
      r.values[log_field(LogKind::kMap, "points_in")] = rep.points_in;
      r.values[log_field(LogKind::kMap, "map_hits")] = rep.insert.hits;
      r.values[log_field(LogKind::kMap, "occupied_found")] = static_cast<double>(rep.query.found);
      r.values[log_field(LogKind::kMap, "markers")] = rep.markers;
      const pipeline::OverflowSnapshot ov = pipe.overflows();
      r.values[log_field(LogKind::kMap, "overflow_scan_points")] = ov[pipeline::Capacity::kScanPoints];
      r.values[log_field(LogKind::kMap, "overflow_marker_points")] = ov[pipeline::Capacity::kMarkerPoints];
      r.values[log_field(LogKind::kMap, "overflow_marker_detections")] = ov[pipeline::Capacity::kMarkerDetections];
      r.values[log_field(LogKind::kMap, "overflow_neighbour_tracks")] = ov[pipeline::Capacity::kNeighbourTracks];
      r.values[log_field(LogKind::kMap, "overflow_obstacle_points")] = ov[pipeline::Capacity::kObstaclePoints];
      (void)log->write(r);
    }
  }
};

/// A* replanning, in the map thread (both touch the maps: serialised without a lock).
struct PlanTask final : hal::Task {
  pipeline::RobotPipeline& pipe;
  MapTask& map;  // same thread: reads the map task's latest pose
  PlanTask(pipeline::RobotPipeline& p, MapTask& m) : pipe(p), map(m) {}
  void run(std::int64_t now) override { (void)pipe.step_plan(now, pose_of(map.last)); }
};

struct CellTask final : hal::Task {
  pipeline::RobotPipeline& pipe;
  hal::OdometrySource& odom;
  hal::LogSink* log;
  hal::OdometrySample last{};
  std::uint32_t seq = 0;
  CellTask(pipeline::RobotPipeline& p, hal::OdometrySource& o, hal::LogSink* lg) : pipe(p), odom(o), log(lg) {}
  void run(std::int64_t now) override {
    (void)odom.poll(last);
    const cell::CellStatus st = pipe.step_cell(now, pose_of(last));
    if (log) {
      const cell::CellOutput& o = pipe.last_cell_output();
      hal::LogRecord r;
      r.stamp_ns = now;
      r.kind = static_cast<std::uint16_t>(LogKind::kCell);
      r.seq = seq++;
      r.values[log_field(LogKind::kCell, "c_b_x")] = o.c_b.x();
      r.values[log_field(LogKind::kCell, "c_b_y")] = o.c_b.y();
      r.values[log_field(LogKind::kCell, "c_b_z")] = o.c_b.z();
      r.values[log_field(LogKind::kCell, "proj_w_x")] = o.proj_w.x();
      r.values[log_field(LogKind::kCell, "proj_w_y")] = o.proj_w.y();
      r.values[log_field(LogKind::kCell, "proj_w_z")] = o.proj_w.z();
      r.values[log_field(LogKind::kCell, "status")] = static_cast<double>(st);
      r.values[log_field(LogKind::kCell, "samples")] = o.diag.sample_count;
      r.values[log_field(LogKind::kCell, "beta")] = o.beta;
      const pipeline::OverflowSnapshot ov = pipe.overflows();
      r.values[log_field(LogKind::kCell, "overflow_cell_neighbours")] = ov[pipeline::Capacity::kCellNeighbours];
      r.values[log_field(LogKind::kCell, "overflow_ciri_faces")] = ov[pipeline::Capacity::kCiriFaces];
      r.values[log_field(LogKind::kCell, "overflow_polytope_faces")] = ov[pipeline::Capacity::kPolytopeFaces];
      (void)log->write(r);
    }
  }
};

struct PositionTask final : hal::Task {
  pipeline::RobotPipeline& pipe;
  hal::OdometrySource& odom;
  FlightState& fs;
  hal::OdometrySample last{};
  PositionTask(pipeline::RobotPipeline& p, hal::OdometrySource& o, FlightState& f) : pipe(p), odom(o), fs(f) {}
  void run(std::int64_t now) override {
    (void)odom.poll(last);
    (void)pipe.step_position(now, pose_of(last), fs.mode.load(std::memory_order_relaxed));
  }
};

/// Attitude group: the failsafe authority (sensor silence, group deadline misses) and the
/// vehicle output. Motor-level backends (IMU + ESC bus) run the SE(3) controller and mixer and
/// enqueue ESC commands; reference-vehicle backends take the position reference directly.
struct AttitudeTask final : hal::Task {
  pipeline::RobotPipeline& pipe;
  FlightBackend& backend;
  hal::OdometrySource& odom;
  hal::Scheduler& exec;
  pipeline::FailsafeMonitor& failsafe;
  FlightState& fs;
  hal::LogSink* log;
  std::int64_t esc_deadline_ns;
  hal::OdometrySample last{};
  hal::ImuSample imu_last{};
  std::int64_t prev_odom_ns = 0;
  pipeline::AttitudeOutput out{};
  bool armed = false;
  std::uint32_t seq = 0;
  std::int64_t last_motors_log_ns = 0;
  std::uint64_t esc_rejected = 0;
  std::uint64_t odom_faults_seen = 0;
  std::int64_t last_step_ns = 0;
  /// An IMU silent for longer than this is lost for the attitude step: four periods of the MID-360's
  /// 200 Hz IMU (a sample every other 400 Hz cycle is normal there), well inside the 50 ms failsafe.
  static constexpr std::int64_t kImuLateNs = 20'000'000;
  AttitudeTask(pipeline::RobotPipeline& p, FlightBackend& b, hal::OdometrySource& o, hal::Scheduler& e,
               pipeline::FailsafeMonitor& f, FlightState& s, hal::LogSink* lg, std::int64_t esc_deadline)
      : pipe(p), backend(b), odom(o), exec(e), failsafe(f), fs(s), log(lg), esc_deadline_ns(esc_deadline) {}

  void run(std::int64_t now) override {
    fs.heartbeat.fetch_add(1, std::memory_order_relaxed);
    if (!armed) {
      failsafe.arm(now);
      armed = true;
    }
    const bool odom_fresh = odom.poll(last);
    if (odom_fresh) failsafe.on_sensor(pipeline::Sensor::kOdometry, last.stamp_ns);
    failsafe.on_sensor(pipeline::Sensor::kLidar, backend.lidar().last_frame_ns());
    hal::ImuSource* imu = backend.imu();
    hal::EscBus* esc = backend.esc();
    // A backend without an IMU or ESC link has none to lose: they count as alive.
    failsafe.on_sensor(pipeline::Sensor::kImu, imu ? imu->last_sample_ns() : now);
    failsafe.on_sensor(pipeline::Sensor::kEsc, esc ? oldest_esc_report(*esc) : now);
    const std::uint64_t odom_faults = backend.odometry_integrity_faults();
    if (odom_faults != odom_faults_seen) {
      odom_faults_seen = odom_faults;
      failsafe.on_sensor_fault(pipeline::Sensor::kOdometry, now);
    }
    for (std::size_t g = 0; g < exec.group_count(); ++g) {
      failsafe.on_group_misses(g, exec.consecutive_misses(g), now);
    }
    const pipeline::VehicleMode before = fs.mode.load(std::memory_order_relaxed);
    const pipeline::VehicleMode mode = failsafe.update(now);
    fs.mode.store(mode, std::memory_order_relaxed);

    if (imu && esc) {
      run_motor_level(now, *imu, *esc, mode, odom_fresh);
    } else {
      backend.command_reference(pipe.latest_reference());
    }
    if (log && mode != before) {
      hal::LogRecord r;
      r.stamp_ns = now;
      r.kind = static_cast<std::uint16_t>(LogKind::kModeChange);
      r.seq = seq++;
      r.values[log_field(LogKind::kModeChange, "mode")] = static_cast<double>(mode);
      (void)log->write(r);
    }
  }

 private:
  /// The oldest last report over the vehicle's motors; 0 while any of them never reported (the
  /// monitor then counts its silence from arm()), so one dead ESC is a silent ESC.
  std::int64_t oldest_esc_report(const hal::EscBus& esc) const {
    std::int64_t oldest = 0;
    const std::size_t n = std::min<std::size_t>(pipe.config().motors.count, cap::kMaxMotors);
    for (std::size_t m = 0; m < n; ++m) {
      const std::int64_t t = esc.telemetry(static_cast<std::uint8_t>(m)).stamp_ns;
      if (t == 0) return 0;
      oldest = oldest == 0 ? t : std::min(oldest, t);
    }
    return oldest;
  }

  void run_motor_level(std::int64_t now, hal::ImuSource& imu, hal::EscBus& esc, pipeline::VehicleMode mode,
                       bool odom_fresh) {
    // Drain to the newest IMU sample; the Mahony filter integrates over the real gap.
    hal::ImuSample s;
    bool got = false;
    const auto odometry_input = [&](pipeline::AttitudeInput& in) {
      in.odometry = pose_of(last);
      in.odometry_fresh = odom_fresh;
      in.odometry_dt =
          prev_odom_ns > 0 ? std::clamp(1e-9 * static_cast<double>(last.stamp_ns - prev_odom_ns), 1e-3, 0.5) : 0.01;
      if (odom_fresh) prev_odom_ns = last.stamp_ns;
      odom_fresh = false;  // fuse a new odometry sample once
    };
    while (imu.poll(s)) {
      got = true;
      pipeline::AttitudeInput in;
      in.gyro = s.gyro;
      in.accel = s.accel;
      in.dt = imu_last.stamp_ns > 0 ? std::clamp(1e-9 * static_cast<double>(s.stamp_ns - imu_last.stamp_ns), 1e-4, 0.05)
                                    : 0.0025;
      imu_last = s;
      odometry_input(in);
      pipe.step_attitude(now, in, mode, out);
      last_step_ns = now;
    }
    if (!got) {
      // No IMU sample: while the IMU has been heard within one sample gap keep the last command
      // (a late sample); past that, the attitude follows the odometry so the failsafe can land.
      const std::int64_t imu_gap = imu.last_sample_ns() > 0 ? now - imu.last_sample_ns() : 0;
      if (last_step_ns == 0 || imu_gap <= kImuLateNs) return;
      pipeline::AttitudeInput in;
      in.imu_fresh = false;
      in.dt = std::clamp(1e-9 * static_cast<double>(now - last_step_ns), 1e-4, 0.05);
      odometry_input(in);
      pipe.step_attitude(now, in, mode, out);
      last_step_ns = now;
    }
    hal::EscCommand cmd;
    cmd.stamp_ns = now;
    cmd.deadline_ns = now + esc_deadline_ns;
    cmd.motor_count = static_cast<std::uint8_t>(out.motors.count);
    for (std::size_t m = 0; m < out.motors.count; ++m) cmd.throttle[m] = static_cast<float>(out.motors.command[m]);
    if (esc.send(cmd) != hal::EscSendStatus::kQueued) ++esc_rejected;
    if (log && now - last_motors_log_ns >= kMotorsLogPeriodNs) {
      last_motors_log_ns = now;
      hal::LogRecord r;
      r.stamp_ns = now;
      r.kind = static_cast<std::uint16_t>(LogKind::kMotors);
      r.seq = seq++;
      constexpr std::size_t t0 = log_field(LogKind::kMotors, "throttle0");  // throttle0..7 are consecutive
      static_assert(log_field(LogKind::kMotors, "throttle7") == t0 + 7 && cap::kMaxMotors <= 8);
      for (std::size_t m = 0; m < cmd.motor_count && m < cap::kMaxMotors; ++m) r.values[t0 + m] = cmd.throttle[m];
      r.values[log_field(LogKind::kMotors, "motor_count")] = cmd.motor_count;
      r.values[log_field(LogKind::kMotors, "mode")] = static_cast<double>(mode);
      (void)log->write(r);
    }
  }
};

}  // namespace irbl::app
