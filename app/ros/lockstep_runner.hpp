#pragma once
// Lockstep (non-RT) run of one RobotPipeline's step functions on HAL sources: every attitude tick
// drains the odometry (keeps the latest) and IMU queues, then runs the groups due at the rates of
// config/rate_groups.hpp in its order, as MultiRobotSim does (map with the newest LiDAR frame). Used by the rosbag round-trip test (recorded vs direct
// inputs), the ROS bridge (live topics) and bag replays, so each runs the same code on the same
// HAL interfaces. Deterministic: outputs depend only on the inputs and the tick times.
#include <array>
#include <cstdint>
#include <vector>

#include "irbl/config/rate_groups.hpp"
#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"

namespace irbl::rosapp {

inline constexpr std::int64_t kLockstepTickNs = rates::group(rates::GroupId::kAttitude).period_ns;

/// Everything the steps produced, for comparing two runs (filled only when a trace is set).
struct LockstepTrace {
  struct Map {
    std::int64_t t = 0;
    std::uint32_t points_in = 0, markers = 0, dropped = 0;
    std::vector<Vec3> neighbours;  ///< tracker estimates after the step (cell input)
  };
  struct Plan {
    std::int64_t t = 0;
    map::PlanStatus status = map::PlanStatus::kBadInput;
    std::vector<Vec3> path;
  };
  struct Cell {
    std::int64_t t = 0;
    cell::CellStatus status = cell::CellStatus::kOk;
    Vec3 c_b = Vec3::Zero(), proj_w = Vec3::Zero(), waypoint = Vec3::Zero();
    double beta = 0.0;
    std::uint32_t samples = 0;
  };
  struct Position {
    std::int64_t t = 0;
    Vec3 p = Vec3::Zero(), v = Vec3::Zero();
    double heading = 0.0;
  };
  struct Attitude {
    std::int64_t t = 0;
    std::array<double, cap::kMaxMotors> command{};
  };
  std::vector<Map> map;
  std::vector<Plan> plan;
  std::vector<Cell> cell;
  std::vector<Position> position;
  std::vector<Attitude> attitude;
};

class LockstepRunner {
 public:
  /// `imu` may be nullptr (no attitude group then: e.g. a bridge fed only odometry + cloud).
  LockstepRunner(pipeline::RobotPipeline& pipe, hal::LidarSource& lidar, hal::OdometrySource& odom, hal::ImuSource* imu);
  void set_trace(LockstepTrace* trace) { trace_ = trace; }
  /// One tick at now_ns (call every kLockstepTickNs). Nothing runs before the first odometry.
  void tick(std::int64_t now_ns);

  [[nodiscard]] bool has_pose() const { return has_pose_; }
  [[nodiscard]] const pipeline::PoseEstimate& pose() const { return pose_; }
  [[nodiscard]] std::uint64_t ticks() const { return ticks_; }
  [[nodiscard]] std::uint64_t frames() const { return frames_; }
  [[nodiscard]] std::uint64_t points_dropped() const { return points_dropped_; }
  [[nodiscard]] map::PlanStatus last_plan() const { return last_plan_; }
  [[nodiscard]] cell::CellStatus last_cell() const { return last_cell_; }
  [[nodiscard]] std::uint64_t cell_failures() const { return cell_failures_; }
  [[nodiscard]] std::uint32_t last_markers() const { return last_markers_; }
  /// True on the tick a cell step ran (publish markers then).
  [[nodiscard]] bool cell_ran() const { return cell_ran_; }

 private:
  pipeline::RobotPipeline& pipe_;
  hal::LidarSource& lidar_;
  hal::OdometrySource& odom_;
  hal::ImuSource* imu_;
  LockstepTrace* trace_ = nullptr;
  pipeline::PoseEstimate pose_;
  bool has_pose_ = false;
  std::int64_t prev_odom_ns_ = 0;
  hal::ImuSample imu_last_;
  bool has_imu_ = false;
  std::uint64_t ticks_ = 0, frames_ = 0, map_steps_ = 0, points_dropped_ = 0, cell_failures_ = 0;
  map::PlanStatus last_plan_ = map::PlanStatus::kBadInput;
  cell::CellStatus last_cell_ = cell::CellStatus::kOk;
  std::uint32_t last_markers_ = 0;
  bool cell_ran_ = false;
  StaticVector<estimation::ScanPoint, cap::kMaxScanPoints> points_;
  pipeline::AttitudeOutput att_out_;
};

}  // namespace irbl::rosapp
