#pragma once
// MultiRobotSim: N robots, each running its own RobotPipeline (the flight code) at flight rates
// on simulated time, sensing the world and each other only through its own simulated LiDAR (or
// ground truth with perfect sensing). No state is shared between robots' pipelines.
//
// Time advances in sensing windows of one LiDAR frame (100 ms). Within a window every robot steps
// independently (attitude/vehicle 400 Hz, position 100 Hz, cell 20 Hz; map + planner at the
// window start) against the other robots' poses frozen at the window start, so robots run in
// parallel threads and the result does not depend on the thread count or scheduling.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "irbl/cell/field_of_view.hpp"
#include "irbl/models/lidar_sim.hpp"
#include "irbl/models/odometry_sim.hpp"
#include "irbl/models/quadrotor_vehicle.hpp"
#include "irbl/models/sim_vehicle.hpp"
#include "irbl/models/world.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"
#include "metrics.hpp"
#include "step_recorder.hpp"

namespace irbl::simulator {

/// Robots one simulation can hold: each robot's view of the others is a fixed-size list of
/// kMaxRobots - 1 (the scale scenarios go to N = 64).
inline constexpr std::size_t kMaxRobots = 64;

enum class Method : std::uint8_t { kIrbl, kRbl };
/// kQuadrotor: rigid-body model + the pipeline's attitude group (SE(3), mixer); kReference: the
/// vehicle flies the MPC reference exactly (kinematic; fast sweeps, ablations).
enum class VehicleKind : std::uint8_t { kQuadrotor, kReference };
/// How the MID-360 sits on the frame. kUpright: as it stands on a desk, -7..52 deg (blind below
/// -7 deg: a robot 1 m lower is hidden within ~8 m). kInverted: hung upside down, -52..7 deg, the
/// paper's platforms (sec. VI: "a Livox MID-360 with a field-of-view {180, 59, -20}", a window
/// centred 20 deg down; blind above 7 deg).
enum class LidarMount : std::uint8_t { kUpright, kInverted };

struct SimOptions {
  Method method = Method::kIrbl;
  cell::FieldOfView fov = cell::FieldOfView::half();
  double delta = 0.2;
  std::uint64_t seed = 1;
  bool perfect_sensing = false;
  double lidar_points_per_second = 40000.0;
  LidarMount lidar_mount = LidarMount::kUpright;
  /// W stays inside the elevations the LiDAR sees (PipelineConfig::cell_within_sensor_window); off:
  /// the FoV preset alone. Ground-truth sensing (perfect_sensing) sees everything and turns it off.
  bool sensor_band = true;
  /// TrackerConfig::max_blind_coast_s (s; NaN: the pipeline's default_tracker(), 2 s; 1 turns it off).
  double blind_coast_s = std::numeric_limits<double>::quiet_NaN();
  /// PipelineConfig::symmetric_cell_slab (ablation; off by default).
  bool symmetric_cell_slab = false;
  double max_time_s = 150.0;    ///< a robot not at its goal by then has timed out
  int threads = 2;
  VehicleKind vehicle = VehicleKind::kQuadrotor;
  double cell_sample_spacing = 0.2;
  /// MPC velocity weight q_v on x, y, z (NaN: the core's default). Tuning knob for the tables.
  double mpc_velocity_weight = std::numeric_limits<double>::quiet_NaN();
  /// Moving-waypoint look-ahead along the A* path (m; NaN: the core's default).
  double waypoint_lookahead = std::numeric_limits<double>::quiet_NaN();
  bool progress = false;        ///< progress lines on stderr
  /// "KEY=VALUE" pipeline parameters (app/common/pipeline_parameters.hpp), applied to every robot
  /// after the options above: `irbl-sim run --set`, the ablation harness.
  std::vector<std::string> overrides;
};

struct RobotRecord {
  std::unique_ptr<pipeline::RobotPipeline> pipe;
  std::unique_ptr<models::ReferenceVehicle> reference_vehicle;  ///< one of the two is set
  std::unique_ptr<models::QuadrotorVehicle> quadrotor;
  pipeline::PoseEstimate odometry;                        ///< latest odometry sample (100 Hz)
  [[nodiscard]] const models::VehicleState& state() const {
    return quadrotor ? quadrotor->state() : reference_vehicle->state();
  }
  std::unique_ptr<models::LidarSim> lidar;
  std::unique_ptr<models::LidarScan> scan;
  std::unique_ptr<models::OdometrySim> odom;
  Vec3 goal = Vec3::Zero();
  std::uint64_t cell_failures = 0;
};

class MultiRobotSim {
 public:
  /// Builds every robot's pipeline for the world's tasks. Empty string when ready.
  std::string init(const models::World& world, const SimOptions& opt);
  /// Runs until every robot reached its goal (and held it 1 s) or max_time_s, then gives the
  /// metrics each robot's capacity overflow counts.
  void run(sim::MetricsRecorder& metrics);
  [[nodiscard]] double sim_time_s() const { return static_cast<double>(now_ns_) * 1e-9; }
  /// The elevation band every robot's W is kept in (unlimited when off or with ground truth).
  [[nodiscard]] cell::SensorBand sensor_band() const { return band_; }
  [[nodiscard]] const std::vector<RobotRecord>& robots() const { return robots_; }
  /// Optional: called after every window for each robot (nullptr = none). Not owned.
  void set_recorder(StepRecorder* recorder) { recorder_ = recorder; }

 private:
  void step_robot_window(std::size_t i, std::int64_t t0_ns, const std::vector<models::VehicleState>& frozen);

  const models::World* world_ = nullptr;
  SimOptions opt_;
  std::vector<RobotRecord> robots_;
  std::int64_t now_ns_ = 0;
  cell::SensorBand band_{};
  StepRecorder* recorder_ = nullptr;
  // Per-window true samples of each robot at every 400 Hz tick (for the metrics).
  std::vector<std::vector<sim::RobotSample>> window_samples_;
};

}  // namespace irbl::simulator
