#include "lockstep_runner.hpp"

#include "irbl/config/rate_groups.hpp"

namespace irbl::rosapp {
namespace {
// The rate-group table's periods in ticks (config/rate_groups.hpp).
constexpr auto kPositionDivider = static_cast<std::uint64_t>(rates::ticks_per("position"));
constexpr auto kCellDivider = static_cast<std::uint64_t>(rates::ticks_per("cell"));
constexpr auto kMapDivider = static_cast<std::uint64_t>(rates::ticks_per("map"));
constexpr auto kPlanEveryMaps = static_cast<std::uint64_t>(rates::task_entry("planner").divider);
constexpr double kTickS = 1e-9 * static_cast<double>(kLockstepTickNs);
}  // namespace

LockstepRunner::LockstepRunner(pipeline::RobotPipeline& pipe, hal::LidarSource& lidar, hal::OdometrySource& odom,
                               hal::ImuSource* imu)
    : pipe_(pipe), lidar_(lidar), odom_(odom), imu_(imu) {}

void LockstepRunner::tick(std::int64_t now) {
  cell_ran_ = false;
  bool fresh = false;
  hal::OdometrySample o;
  while (odom_.poll(o)) {  // keep the latest
    if (has_pose_) prev_odom_ns_ = pose_.stamp_ns;
    pose_.stamp_ns = o.stamp_ns;
    pose_.p = o.position;
    pose_.v = o.velocity;
    pose_.q = o.attitude;
    has_pose_ = fresh = true;
  }
  if (imu_) {
    hal::ImuSample s;
    while (imu_->poll(s)) {
      imu_last_ = s;
      has_imu_ = true;
    }
  }
  if (!has_pose_) return;
  const std::uint64_t k = ticks_++;

  if (k % kMapDivider == 0) {
    if (const hal::LidarFrame* f = lidar_.acquire_frame()) {
      points_.clear();
      for (std::uint32_t i = 0; i < f->count; ++i) {
        const hal::LidarPoint& lp = f->points[i];
        (void)points_.push_back(estimation::ScanPoint{Vec3(lp.x, lp.y, lp.z), static_cast<double>(lp.reflectivity),
                                                      f->stamp_ns + lp.dt_ns});
      }
      points_dropped_ += f->dropped;
      lidar_.release_frame(f);
      ++frames_;
      const pipeline::MapStepReport rep = pipe_.step_map(now, points_.span(), pose_);
      last_markers_ = rep.markers;
      if (trace_) {
        LockstepTrace::Map m{now, rep.points_in, rep.markers, rep.points_dropped, {}};
        for (const auto& n : pipe_.last_neighbours()) m.neighbours.push_back(n.position);
        trace_->map.push_back(std::move(m));
      }
    }
    if (map_steps_++ % kPlanEveryMaps == 0) {
      last_plan_ = pipe_.step_plan(now, pose_);
      if (trace_) {
        LockstepTrace::Plan p{now, last_plan_, {}};
        for (const Vec3& q : pipe_.current_path()) p.path.push_back(q);
        trace_->plan.push_back(std::move(p));
      }
    }
  }
  if (k % kCellDivider == 0) {
    last_cell_ = pipe_.step_cell(now, pose_);
    cell_ran_ = true;
    if (cell::is_failure(last_cell_)) ++cell_failures_;
    if (trace_) {
      const cell::CellOutput& c = pipe_.last_cell_output();
      trace_->cell.push_back({now, last_cell_, c.c_b, c.proj_w, pipe_.last_waypoint(), c.beta, c.diag.sample_count});
    }
  }
  if (k % kPositionDivider == 0) {
    (void)pipe_.step_position(now, pose_, pipeline::VehicleMode::kNominal);
    if (trace_) {
      const pipeline::PositionReference& r = pipe_.latest_reference();
      trace_->position.push_back({now, r.p, r.v, r.heading});
    }
  }
  if (imu_ && has_imu_) {
    pipeline::AttitudeInput in;
    in.gyro = imu_last_.gyro;
    in.accel = imu_last_.accel;
    in.dt = kTickS;
    in.odometry = pose_;
    in.odometry_fresh = fresh;
    in.odometry_dt = prev_odom_ns_ > 0 ? 1e-9 * static_cast<double>(pose_.stamp_ns - prev_odom_ns_) : 0.01;
    pipe_.step_attitude(now, in, pipeline::VehicleMode::kNominal, att_out_);
    if (trace_) {
      LockstepTrace::Attitude a{now, {}};
      a.command = att_out_.motors.command;
      trace_->attitude.push_back(a);
    }
  }
}

}  // namespace irbl::rosapp
