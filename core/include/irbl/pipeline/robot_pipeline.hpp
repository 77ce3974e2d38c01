#pragma once
// RobotPipeline: the per-robot iRBL computation, one step function per rate group, shared by the
// flight binary (hal/linux RT executive: one thread per group) and the simulator (a deterministic
// stepper calling the same functions at the same rates). Communication-free: nothing here knows
// about other robots except what this robot's own sensors saw.
//
//   map      10 Hz  step_map():      LiDAR frame -> neighbour markers + tracker, local map insert
//                                    (neighbours excluded), obstacle points of the ball r_s + delta
//                                    published for the cell group
//   planner   2 Hz  step_plan():     global map accumulated from the local map, A* on it (runs in
//                                    the map thread: both touch the maps, serialised without a lock)
//   cell     20 Hz  step_cell():     moving waypoint on the latest path (paper Fig. 6), the iRBL
//                                    cell (sec. III: CWVD, CIRI, FoV, centroid, rules), MPC target
//   position 100 Hz step_position(): MPC tracker (eqs. 9-10) -> reference p, v, a, jerk, heading
//   attitude 400 Hz step_attitude(): attitude estimate + SE(3) controller + mixer -> ESC commands
//
// Groups hand data to each other through TripleBuffers (lock-free latest value): each buffer has
// exactly one writer group and one reader group. Every buffer is a member (no heap in core): the
// object is large (maps, cell workspace, A* pool), so the caller creates it once at init
// (std::make_unique in app/ and tests); no step allocates.
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <span>

#include "irbl/cell/cell.hpp"
#include "irbl/config/capacities.hpp"
#include "irbl/control/mixer.hpp"
#include "irbl/control/motor_geometry.hpp"
#include "irbl/control/mpc_tracker.hpp"
#include "irbl/control/se3_controller.hpp"
#include "irbl/estimation/mahony_filter.hpp"
#include "irbl/estimation/marker_detector.hpp"
#include "irbl/estimation/neighbour_tracker.hpp"
#include "irbl/estimation/scan_point.hpp"
#include "irbl/map/global_map.hpp"
#include "irbl/map/local_map.hpp"
#include "irbl/map/replanner.hpp"
#include "irbl/map/waypoint.hpp"
#include "irbl/pipeline/capacity_overflows.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"
#include "irbl/support/static_vector.hpp"
#include "irbl/support/triple_buffer.hpp"

namespace irbl::pipeline {

/// Planner defaults for flight: the global map is mostly unknown while the robot advances, so
/// unknown space is costed only lightly (1.2) and the heuristic weighted at 1.5 (paths within 1.5x
/// of optimal); with exact A* (weight 1) a mostly unknown map costs the whole expansion budget.
/// Expansions are bounded (typed kBudgetExhausted + best partial path).
inline map::ReplanConfig default_replan() {
  map::ReplanConfig r;
  r.period_s = 1.0;
  r.planner.unknown_cost_factor = 1.2;
  r.planner.heuristic_weight = 1.5;
  r.planner.max_expansions = 60000;
  return r;
}

/// Neighbour tracker for flight: a confirmed track whose marker is partly out of the sensor's
/// vertical window is held (velocity zeroed) for 2 s instead of being dropped after 1 s (blind
/// coasting, TrackerConfig::max_blind_coast_s). Two robots passing over each other, each outside
/// the other's window, touched in 2 of the 310 iRBL runs of the 10-repeat paper evaluation without
/// the hold and in none with it (docs, "Neighbour blind cone").
inline estimation::TrackerConfig default_tracker() {
  estimation::TrackerConfig t;
  t.max_blind_coast_s = 2.0;
  return t;
}

/// Local map for flight and the simulator: free space cleared within r_s + 2 m of the sensor
/// (measured on the N = 10 crossing: 5.9x real time with whole beams, 7.3-7.7x with 7 m, same
/// trajectories), each beam walked back from its end only to the first voxel an earlier beam of the
/// frame cleared (early_stop_free_beams: the simulator's CPU per simulated second -17 % in a 10-robot
/// crossing with obstacles, -19 % in the forest; the 10-repeat evaluation 27.4 min instead of 37.2,
/// as many robots at the goal; docs, "Early-stopping free beams").
inline map::LocalMapConfig default_local_map() {
  map::LocalMapConfig m;
  m.free_range = 7.0;
  m.early_stop_free_beams = true;
  return m;
}

/// Moving waypoint for flight. The waypoint is p-bar's target (eq. 7), so the look-ahead sets how
/// far ahead c_B sits and hence the cruise speed: measured on the N = 10 crossing (full FoV,
/// delta 0.2 m), 2 m gave v-bar 0.75 m/s, 3.5 m 1.2 m/s and 5 m (= r_s) 1.55 m/s (paper: 1.67)
/// with the same d_min margin. With 5 m the real-time quadrotor SITL in the forest once came
/// within 0.11 m of a trunk (6 runs; 2 m: >= 0.46 m). 3.5 m, on Tables 1-4 with the hold rules:
/// the same goals or more, 30-50 % shorter flights (docs, "Moving waypoint").
inline map::WaypointConfig default_waypoint() {
  map::WaypointConfig w;
  w.lookahead = 3.5;
  w.corner_lookahead = 0.0;  // off: with a 5 m look-ahead, capping at corners did worse in the forest demo
  w.r_s = 5.0;
  return w;
}

/// Defaults of PipelineConfig's blind-neighbour model (named: the flight config starts from them).
inline constexpr double kBlindNeighbourLeadS = 1.0;
inline constexpr double kBlindNeighbourLeadMax = 2.0;
inline constexpr double kBlindNeighbourMarginDeg = 10.0;

struct PipelineConfig {
  cell::CellParams cell;
  control::MpcConfig mpc;
  control::Se3Params se3;
  control::MotorGeometry motors = control::MotorGeometry::quad_x(0.25, 12.0, 0.016);
  estimation::MahonyConfig attitude_filter;
  map::LocalMapConfig local_map = default_local_map();
  map::GlobalMapConfig global_map;
  map::ReplanConfig replan = default_replan();
  map::WaypointConfig waypoint = default_waypoint();  ///< keep r_s equal to cell.r_s
  estimation::MarkerDetectorConfig markers;
  estimation::TrackerConfig tracker = default_tracker();
  Vec3 goal = Vec3::Zero();
  double goal_radius = 0.5;          ///< reaching the goal region (m): hold there
  bool use_replanner = true;         ///< iRBL: A* moving waypoint; RBL baseline: wp = goal
  bool external_neighbours = false;  ///< neighbours given by the caller (sim --perfect-sensing)
  double neighbour_radius = 0.2;     ///< delta_j assumed for detected robots (same team)
  /// A detected neighbour enters the CWVD (eqs. 1-3) with delta_j + min(k sigma, cap), sigma the
  /// track's per-axis position 1-sigma: the cells' 2-delta separation assumes exact positions, and
  /// a marker track is off by a few cm (measured: robots of a 10-robot crossing came 17 mm inside
  /// 2 delta without it). 0 turns it off (the paper's cell, and --perfect-sensing).
  double neighbour_sigma_margin = 2.0;
  double neighbour_margin_max = 0.2;         ///< m, cap of that inflation (a fresh track's sigma is large)
  double neighbour_exclusion_margin = 0.15;  ///< returns this close to a neighbour are not obstacles
  /// A neighbour that cannot see us (we are outside what its sensor sees all round: the sensor
  /// window turned by the mount, the same on every robot of the team, whether or not the cell keeps
  /// to it) does not keep its half of the separation (eqs. 1-3 assume it does), so
  /// we take it all: its radius grows by this lead times its speed, capped at
  /// blind_neighbour_lead_max, and the cell backs out of a hold or an empty cell with it
  /// (CellInput::neighbour_blind). Measured (Table 2, full FoV, delta 1, seeds 1-10): robot contact
  /// (d_min < 2 delta) in 5 runs without any of it, 2 with the lead alone, none with all three
  /// (d_min 2.26 m, t 35.1 s as before). 0 turns the lead off.
  double blind_neighbour_lead_s = kBlindNeighbourLeadS;
  double blind_neighbour_lead_max = kBlindNeighbourLeadMax;  ///< m
  /// A neighbour counts as blind to us only this far outside its band: a track's height is off by
  /// up to a few dm at close range, and robots at one height (RBL-2D, Table 2) read as 6-7 deg
  /// apart; flagged as blind they left their cells to escape each other (one contact in 2 runs).
  /// The planar RBL-2D baseline flags no neighbour at all (the paper's cell).
  double blind_neighbour_margin_deg = kBlindNeighbourMarginDeg;
  /// A track held outside our window (blind coasting) within blind_keep_radius() horizontally
  /// enters the CWVD as if straight below (above) us, at its height: its face is a floor (ceiling)
  /// Delta_ij from it, whatever either robot does sideways, and the tracker keeps it while we stay
  /// that near (TrackerConfig::blind_keep_radius; kept with the face off too). Without it, a
  /// robot flying level less than 2 delta over a slow one it had lost touched it (N = 50 swarm;
  /// docs/design-choices.md "Neighbour blind cone").
  bool blind_track_level_face = true;
  double blind_keep_reach = 1.0;  ///< m: blind_keep_radius() = 2 neighbour_radius + neighbour_margin_max + this
  /// Such a held neighbour (level face or not) grows by this speed times the time since it was
  /// last seen, up to blind_level_drift_max: the held height goes stale while the robot climbs or
  /// descends unseen.
  double blind_level_drift_speed = 0.2;  ///< m/s
  double blind_level_drift_max = 1.0;    ///< m
  /// ... and by this many robot radii from the start: the held centre was fitted to the part of
  /// the marker still in view, so it sits toward the window (0.07-0.1 m for a 0.2 m marker lost
  /// at the -7 deg edge in the marker tests). Without it, one robot in 10 N = 50 runs still flew
  /// 0.55 m (< 2 delta) over one it held; none with it (docs/design-choices.md).
  double blind_hold_bias_radii = 0.5;
  [[nodiscard]] double blind_keep_radius() const {
    return 2.0 * neighbour_radius + neighbour_margin_max + blind_keep_reach;
  }
  /// The LiDAR's vertical window in its own frame (MID-360: -7..52 deg, shared/specs
  /// lidar-and-can-protocols.md "FoV"). A track hidden outside it may coast longer
  /// (TrackerConfig::max_blind_coast_s: 2 s in default_tracker()).
  double sensor_elevation_min_deg = -7.0;
  double sensor_elevation_max_deg = 52.0;
  /// W stays inside the elevations this window, turned by the mount, sees at every azimuth
  /// (cell::SensorBand, computed at construction into cell.sensor_band): the cell never moves where
  /// the sensor cannot look. false: the FoV preset alone (the paper's idealised sensing).
  bool cell_within_sensor_window = true;
  /// Bound the horizontal norm of v, a, j (the paper's |a| limit), not each axis: the MPC's x/y
  /// limits are scaled along the direction to the target (MpcTracker::set_horizontal_direction).
  bool mpc_norm_bounds = true;
  /// Option, off: the MPC's plan must stay in B. When a node of the predicted reference within
  /// mpc_cell_check_horizon leaves B (the cell of the last cell step: obstacle and neighbour faces,
  /// the ball, the geofence) by more than the tolerance and more than the reference already is,
  /// the target is pulled back toward the reference (halved up to three times, then the reference
  /// itself: brake). The paper's cost J(x, c_B, W) names W; eq. (6)'s d_u alone does not bound an
  /// overshoot that grows with the square of the speed.
  bool mpc_cell_check = false;
  double mpc_cell_check_horizon = 2.0;    ///< s of predicted nodes checked
  double mpc_cell_check_tolerance = 0.05; ///< m a node may leave B by
  /// Fastest two robots close on each other (m/s): an unseen robot's range (tracker full) is taken
  /// this much nearer per second since the frame that saw it.
  double closing_speed_bound = 6.0;
  /// The obstacle query's ball reaches this far past r_s + delta + margin (m), so that the robot may
  /// move that much between the map frame and the cell step before S reaches past what was queried.
  double obstacle_query_motion = 0.5;
  double landing_speed = 0.5;  ///< failsafe descent (m/s)
  /// The attitude group flies on an inertial dead reckoning (IMU from the last odometry sample)
  /// while the newest odometry sample is older than this (s): a silent odometry stops feeding the
  /// SE(3) controller a frozen position and velocity, so the failsafe can hover and land level.
  double odometry_dead_reckon_after_s = 0.05;
  /// Drag over mass per body axis (1/s): a multirotor's accelerometer reads -k v_body in x and y
  /// (rotor and body drag; PX4's EKF2_BCOEF/MCOEF), the one velocity it observes without odometry.
  /// The dead reckoning's horizontal velocity is pulled toward it with drag_velocity_time_s.
  /// Defaults: the simulated quadrotor's (0.25 N s/m over 2 kg).
  Vec3 drag_per_mass = Vec3(0.125, 0.125, 0.2);
  double drag_velocity_time_s = 0.5;
  double ground_z = 0.0;       ///< failsafe landing height of the body centre (m)
  double min_altitude = 0.8;   ///< geofence floor above ground_z (m): the cell never goes lower
  double max_altitude = 5.0;   ///< geofence ceiling above ground_z (m); inside the local map's 6 m
  /// A* stays this far below the ceiling (m): a path over a wall just under the ceiling leaves the
  /// cell a slab too thin for d_u, and the robot hovered there (Table 1: with 0 the runs over 4.1 m
  /// walls under the 5 m ceiling timed out; with 1 m, 12 of 12 reached the goal).
  double planner_ceiling_margin = 1.0;
  /// A* stays this far above the floor (m), d_u by default: a path along the floor leaves c_B no
  /// d_u of room below it. Table 1 (seed 3, tau 0.98): a path at 0.9 m under a branch held the robot
  /// hovering 60 s above it with c_B at p.
  double planner_floor_margin = 0.3;
  /// A* keeps its path this far beyond delta + the cell's obstacle margin from occupied voxel
  /// centres (m), rounded up to whole voxels; a negative value means cell.d_u (eq. (6) keeps c_B
  /// d_u inside B, so a path with that room is one the centroid can follow).
  double planner_clearance = -1.0;
  /// Option, off: the cell's geofence slab is cut to p.z +- a, a = the smaller of p's distances to
  /// the floor and the ceiling (at least cell_slab_min_half_height). With the plain geofence
  /// (0.8..5 m) a robot at 2 m has 1.2 m of B below it and 3 m above, so whenever eq. (6) or a
  /// blocked front spreads beta the centroid of B rises, and the upright MID-360's band lets W climb
  /// at 52 deg but descend at only 7 deg: Table 1 robots fly at 2.4 m on average (2.07 with it). It
  /// stays off because over the whole 10-repeat evaluation it did not pay: iRBL robots at the goal
  /// 2,270 of 2,290 against 2,274, one Table 4 contact run (full, delta 1), Table 1 37 of 40 (36);
  /// it takes the vertical room robots use to pass each other (docs, "The cell's slab").
  bool symmetric_cell_slab = false;
  double cell_slab_min_half_height = 1.0;  ///< m

  /// The checks that need no built component (beside CellParams::validate(); the MPC, SE(3),
  /// mixer, filter and maps check their own parts when configured): nullptr when usable, else
  /// what is wrong. The flight config runs it at load, the pipeline at construction.
  [[nodiscard]] const char* validate() const;
};

/// Everything sized by the robot radius delta, which the whole team shares: the cell's delta, the
/// radius assumed for every neighbour in the CWVD, and the marker detector (bias correction and a
/// cluster filter wide enough for any view of the marker sphere).
inline void set_robot_radius(PipelineConfig& pc, double delta) {
  pc.cell.delta = delta;
  pc.neighbour_radius = delta;
  estimation::size_for_marker(pc.markers, delta);
}

/// Pose estimate of this robot in the world frame (odometry).
struct PoseEstimate {
  std::int64_t stamp_ns = 0;
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< body to world
};

/// Sensor mounting: sensor frame to body frame.
struct SensorMount {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 t = Vec3::Zero();
};

using NeighbourList = StaticVector<cell::NeighbourEstimate, cap::kMaxNeighbours>;

struct ObstacleSnapshot {
  std::int64_t stamp_ns = 0;
  /// Occupied voxel centres around the robot; the first min(size, cap::kMaxObstaclePoints) are the
  /// nearest (CIRI's input), the rest are checked against C (CellInput::obstacle_points_far).
  StaticVector<Vec3, cap::kMaxObstacleQueryPoints> points;
  /// Every occupied voxel whose centre is nearer the robot than this is in `points`: the query's
  /// radius, or less when it held more than cap::kMaxObstacleQueryPoints (the cell shrinks to it).
  double coverage = 0.0;
  Vec3 origin = Vec3::Zero();  ///< where `coverage` is measured from (the robot at the frame)
};
struct NeighbourSnapshot {
  std::int64_t stamp_ns = 0;
  StaticVector<estimation::NeighbourEstimate, cap::kMaxNeighbours> tracks;
  /// Range from the sensor of the nearest robot detected but left without a track (tracker full);
  /// +inf when none. The cell keeps clear of it (cap::kMaxNeighbours overflow rule).
  double unseen_range = std::numeric_limits<double>::infinity();
  Vec3 origin = Vec3::Zero();  ///< the sensor at the frame
};
struct PathSnapshot {
  std::int64_t stamp_ns = 0;
  map::PlanStatus status = map::PlanStatus::kBadInput;
  StaticVector<Vec3, cap::kMaxPathPoints> path;
};
/// What the cell group asks of the position group (eqs. 9-10).
struct CellTarget {
  std::int64_t stamp_ns = 0;
  bool valid = false;
  Vec3 desired_position = Vec3::Zero();
  double desired_heading = 0.0;  ///< rad, atan2 of h^D
  bool region_valid = false;     ///< the step built B (PipelineConfig::mpc_cell_check reads it)
  cell::CellRegion region;       ///< B of that step
};
/// The position group's reference for the attitude group.
struct PositionReference {
  std::int64_t stamp_ns = 0;
  bool valid = false;
  Vec3 p = Vec3::Zero(), v = Vec3::Zero(), a = Vec3::Zero(), j = Vec3::Zero();
  double heading = 0.0, heading_rate = 0.0;
};

/// Inputs of the attitude group: the IMU sample and the latest odometry (position, velocity and
/// attitude of the onboard odometry; `odometry_fresh` when this sample is new since last call).
struct AttitudeInput {
  Vec3 gyro = Vec3::Zero();   ///< rad/s body
  Vec3 accel = Vec3::Zero();  ///< m/s^2 specific force, body
  double dt = 0.0025;         ///< s since the previous IMU sample
  PoseEstimate odometry;
  bool odometry_fresh = false;
  double odometry_dt = 0.01;  ///< s between odometry samples
  /// false: no IMU sample this cycle (gyro, accel unused; dt is the time since the last step): the
  /// attitude follows the odometry's (MahonyFilter::follow_odometry) so a failsafe can still land.
  bool imu_fresh = true;
};

struct AttitudeOutput {
  control::Se3Output se3;
  control::MixerOutput motors;
  control::Se3Status se3_status = control::Se3Status::kOk;
  control::MixerStatus mixer_status = control::MixerStatus::kOk;
};

struct MapStepReport {
  map::ScanInsertStats insert;
  map::QueryResult query;
  estimation::DetectorStatus detector = estimation::DetectorStatus::kOk;
  std::uint32_t points_in = 0;
  /// Bright returns beyond cap::kMaxScanPoints, not given to the marker detector (the cell holds);
  /// the map takes every return of a frame of any size (in chunks of cap::kMaxScanPoints).
  std::uint32_t points_dropped = 0;
  std::uint32_t markers = 0;
  std::uint32_t markers_rejected_wide = 0;  ///< bright clusters too wide for a marker (not tracked)
};

class RobotPipeline {
 public:
  using Local = map::LocalMap<>;
  using Global = map::GlobalMap<>;
  using Mpc = control::MpcTracker<cap::kMpcHorizon>;

  /// Init only (the maps size themselves from the config). Check configure_error() after.
  RobotPipeline(const PipelineConfig& cfg, const SensorMount& mount);
  RobotPipeline(const RobotPipeline&) = delete;
  RobotPipeline& operator=(const RobotPipeline&) = delete;

  /// nullptr when the configuration is usable, else what is wrong. Steps of a pipeline with a
  /// configuration error do nothing and publish hold-position targets.
  [[nodiscard]] const char* configure_error() const { return config_error_; }

  // ---- rate-group steps (each called by exactly one thread) ------------------------------------
  /// Map group. `points` in the sensor frame; `pose` at the frame time. `external` is used only
  /// when config().external_neighbours (sim ground truth); it must then hold the other robots.
  MapStepReport step_map(std::int64_t now_ns, std::span<const estimation::ScanPoint> points, const PoseEstimate& pose,
                         std::span<const cell::NeighbourEstimate> external = {});
  /// Planner (map thread).
  map::PlanStatus step_plan(std::int64_t now_ns, const PoseEstimate& pose);
  /// Cell group.
  cell::CellStatus step_cell(std::int64_t now_ns, const PoseEstimate& pose,
                             std::span<const cell::NeighbourEstimate> external = {});
  /// Position group (100 Hz). `mode` comes from the failsafe monitor.
  control::MpcStatus step_position(std::int64_t now_ns, const PoseEstimate& pose, VehicleMode mode);
  /// Attitude group (400 Hz): attitude estimate (Mahony, gyro bias, odometry attitude fused),
  /// SE(3) controller on the latest position reference, mixer -> per-motor commands.
  /// In kLanded the motors are commanded to idle. Degraded inputs: without the IMU the attitude is
  /// the odometry's; with a late odometry the position and velocity are dead-reckoned on the IMU.
  void step_attitude(std::int64_t now_ns, const AttitudeInput& in, VehicleMode mode, AttitudeOutput& out);

  // ---- hand-off buffers (reader side of each) --------------------------------------------------
  /// The latest position reference (reader: the attitude group, or the simulator's reference
  /// vehicle; one reader only).
  [[nodiscard]] const PositionReference& latest_reference() {
    ref_out_.update();
    return ref_out_.read();
  }
  [[nodiscard]] const estimation::MahonyFilter& attitude_estimate() const { return attitude_; }
  /// The attitude group's inertial dead reckoning (position, velocity) and the odometry's age.
  [[nodiscard]] const Vec3& reckoned_position() const { return reckoned_p_; }
  [[nodiscard]] const Vec3& reckoned_velocity() const { return reckoned_v_; }
  [[nodiscard]] double odometry_age_s() const { return odometry_age_s_; }

  /// Init only: writes the pages of the buffers that are otherwise committed on first use (the
  /// global map's block pool, the planner's search table), so a process without mlockall() does not
  /// page-fault on the RT path.
  void commit_memory() {
    global_.commit_pool();
    replanner_.commit_planner();
  }

  // ---- inspection (logging, tests, the simulator's report; not for other rate groups) --------
  [[nodiscard]] const PipelineConfig& config() const { return cfg_; }
  [[nodiscard]] const cell::CellOutput& last_cell_output() const { return cell_out_; }
  [[nodiscard]] const cell::Cell& cell() const { return cell_; }
  [[nodiscard]] const Vec3& last_waypoint() const { return waypoint_; }
  [[nodiscard]] const Local& local_map() const { return local_; }
  [[nodiscard]] const Global& global_map() const { return global_; }
  [[nodiscard]] std::span<const Vec3> current_path() const { return replanner_.path().span(); }
  /// The planner's configuration as used: PipelineConfig::replan with vertical moves priced for
  /// the cell's elevation window (robot_pipeline.cpp, planner_replan_config).
  [[nodiscard]] const map::ReplanConfig& replan_config() const { return replanner_.config(); }
  [[nodiscard]] const NeighbourList& last_neighbours() const { return cell_neighbours_; }
  [[nodiscard]] const estimation::NeighbourTracker& tracker() const { return tracker_; }
  [[nodiscard]] bool goal_reached() const { return goal_reached_; }
  [[nodiscard]] std::uint64_t cell_failures() const { return cell_failures_; }
  /// Position steps whose target mpc_cell_check pulled back (position group's counter).
  [[nodiscard]] std::uint64_t mpc_cell_cuts() const { return mpc_cell_cuts_; }
  /// The MPC's last plan (position group's state).
  [[nodiscard]] const control::MpcCommand<cap::kMpcHorizon>& last_mpc_command() const { return mpc_cmd_; }
  /// Steps in which a safety-path capacity overflowed (and its safe-overflow rule fired), per
  /// capacity; safe to call from any thread.
  [[nodiscard]] OverflowSnapshot overflows() const { return overflows_.snapshot(); }

 private:
  PipelineConfig cfg_;
  SensorMount mount_;
  const char* config_error_ = nullptr;
  OverflowCounters overflows_;  // map-group capacities written by step_map, cell-group ones by step_cell
  // Map thread state.
  Local local_;
  Global global_;
  map::Replanner<> replanner_;
  estimation::MarkerDetector detector_;
  estimation::NeighbourTracker tracker_;
  StaticVector<Vec3, cap::kMaxScanPoints> world_points_;
  StaticVector<estimation::ScanPoint, cap::kMaxScanPoints> world_scan_;
  estimation::MarkerDetections detections_;
  StaticVector<map::NeighbourSphere, cap::kMaxNeighbours> exclude_;
  // Hand-offs (one writer group, one reader group each).
  TripleBuffer<ObstacleSnapshot> obstacles_;
  TripleBuffer<NeighbourSnapshot> neighbours_;
  TripleBuffer<PathSnapshot> paths_;
  TripleBuffer<CellTarget> cell_target_;
  TripleBuffer<PositionReference> ref_out_;
  // Cell thread state.
  cell::Cell cell_;
  cell::CellOutput cell_out_;
  NeighbourList cell_neighbours_;
  cell::SensorBand blind_test_band_;  ///< a neighbour sees us iff we are inside it (blind_neighbour_margin_deg)
  StaticVector<std::uint8_t, cap::kMaxNeighbours> cell_neighbour_blind_;  ///< parallel: 1 = it cannot see us
  StaticVector<geom::HalfSpace, 2> geofence_;  ///< floor, ceiling (cut per cell step with symmetric_cell_slab)
  Vec3 waypoint_ = Vec3::Zero();
  bool goal_reached_ = false;
  std::uint64_t cell_failures_ = 0;
  // Position thread state.
  Mpc mpc_;
  control::MpcCommand<cap::kMpcHorizon> mpc_cmd_;
  std::uint64_t mpc_cell_cuts_ = 0;
  control::MpcState mpc_state_;
  bool mpc_started_ = false;
  VehicleMode last_mode_ = VehicleMode::kNominal;
  Vec3 hold_position_ = Vec3::Zero();
  double hold_heading_ = 0.0;
  // Attitude thread state.
  estimation::MahonyFilter attitude_;
  control::Se3Controller se3_;
  control::Mixer mixer_;
  bool attitude_started_ = false;
  PositionReference att_ref_;
  Vec3 reckoned_p_ = Vec3::Zero();  ///< inertial dead reckoning from the last odometry sample
  Vec3 reckoned_v_ = Vec3::Zero();
  double odometry_age_s_ = 0.0;     ///< time since the last fresh odometry sample
};

}  // namespace irbl::pipeline
