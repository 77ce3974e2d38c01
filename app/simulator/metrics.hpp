#pragma once
// Run metrics of the paper's tables (section V; readings in implementation-notes.md "Metrics of
// the tables"), recorded on line while the simulator steps, plus the metrics.json and
// trajectories.csv writers.
//
// Per robot i (all from the true states the simulator records):
//  l         path length: sum of |p_k - p_{k-1}| from the first sample until the goal is reached
//            (the whole run when it is not);
//  t         time from the first sample to the first sample with |p - goal|_xy <= goal_radius
//            (default 0.5 m; the paper gives no radius). The goal region is a vertical cylinder:
//            with FoVs that only look down (half: elevation <= 0) a robot cannot regain height,
//            and the paper's tables are top views. NaN when not reached (timed out);
//  v_mean    l / t (NaN when not reached);  v_max  largest |v| until reached (whole run if not);
//  d_min     smallest centre distance to any other robot over the whole run;
//  d_obs_min smallest distance from the centre to an obstacle surface over the whole run
//            (World::distance; the ground is not an obstacle);
//  reached   t is defined;
//  safe      d_obs_min >= delta_i and never in contact with another robot: for every j,
//            |p_i - p_j| >= delta_i + delta_j at every sample (a robot contact makes both unsafe);
//  acc_ok    max |a| over the run <= acc_limit + acc_tolerance. a is the vehicle's kinematic
//            acceleration (without gravity): the sample's own value when the simulator gives one,
//            else the finite difference of consecutive velocities. The tolerance (default
//            0.5 m/s^2 on the 4 m/s^2 limit) absorbs the tracking overshoot of the attitude loop
//            and integration noise, which are not the planner's violations.
// Collisions: onsets of contact, counted once per episode: robot-robot (|p_i - p_j| < delta_i +
// delta_j) and robot-obstacle (d_obs < delta_i).
// Overflows: per robot, the steps in which each fixed capacity of its pipeline overflowed
// (pipeline::OverflowSnapshot), set by the simulator at the end of the run (set_overflows).
// Summary of one run: l, t, v_mean = means over the robots that reached (NaN if none); v_max = max;
// d_min, d_obs_min = min; sr = [share acc_ok, share reached, share safe] over the robots (for
// N = 1 this is the run's 0/1 outcome); collisions = total onsets (robot pairs + obstacle);
// overflows = per capacity, summed over the robots. A robot whose goal is its start (reached at
// t = 0) counts as reached but not in the means of l, t and v_mean, which it has no value of.
// Over repeated runs (aggregate_runs): means of the per-run values that are defined, sr = mean of
// the per-run sr (= share of robot-runs), collisions and overflows summed. NaN is written as null
// ("-").
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "irbl/geometry/types.hpp"
#include "irbl/models/world.hpp"
#include "irbl/pipeline/capacity_overflows.hpp"

namespace irbl::sim {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct MetricsConfig {
  double goal_radius = 0.5;    ///< m
  double acc_limit = 4.0;      ///< m/s^2 (the MPC's limit)
  double acc_tolerance = 0.5;  ///< m/s^2 (see above)
  double csv_period = 0.1;     ///< s between trajectory rows per robot (0: every sample)
};

/// True state of one robot at one time. Set has_acceleration when `acceleration` is valid.
struct RobotSample {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 acceleration = Vec3::Zero();
  bool has_acceleration = false;
};

struct RobotMetrics {
  double l = 0.0, t = kNaN, v_mean = kNaN, v_max = 0.0;
  double d_min = std::numeric_limits<double>::infinity();
  double d_obs_min = std::numeric_limits<double>::infinity();
  double a_max = 0.0;
  bool reached = false, acc_ok = true, safe = true;
  std::uint64_t robot_collisions = 0;      ///< contact onsets with other robots
  std::uint64_t obstacle_collisions = 0;   ///< contact onsets with obstacles
  pipeline::OverflowSnapshot overflows{};  ///< steps with a capacity overflow, per capacity
};

/// Per capacity (enum order), summed over robots or runs.
using OverflowTotals = std::array<std::uint64_t, pipeline::kCapacityCount>;

struct RunSummary {
  double l = kNaN, t = kNaN, v_mean = kNaN, v_max = kNaN, d_min = kNaN, d_obs_min = kNaN;
  std::array<double, 3> sr = {0.0, 0.0, 0.0};  ///< [acc, goal, safety]
  std::uint64_t collisions = 0;                ///< robot_collisions + obstacle_collisions
  std::uint64_t robot_collisions = 0;          ///< robot-robot contact onsets (each pair once)
  std::uint64_t obstacle_collisions = 0;       ///< robot-obstacle contact onsets
  OverflowTotals overflows{};
  std::size_t robots = 0, reached = 0;
  [[nodiscard]] std::uint64_t overflow_total() const;
};

struct TrajectoryRow {
  std::uint32_t robot = 0;
  double t = 0.0;
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
};

class MetricsRecorder {
 public:
  /// goals and deltas: one per robot. world may be null (no obstacles: d_obs_min = +inf).
  MetricsRecorder(const MetricsConfig& cfg, std::vector<Vec3> goals, std::vector<double> deltas,
                  const models::World* world);
  /// All robots at time t_s (seconds, increasing), one sample per robot in goal order.
  void record(double t_s, std::span<const RobotSample> robots);
  [[nodiscard]] const std::vector<RobotMetrics>& robots() const { return m_; }
  [[nodiscard]] RunSummary summary() const;
  [[nodiscard]] const std::vector<TrajectoryRow>& rows() const { return rows_; }
  [[nodiscard]] const MetricsConfig& config() const { return cfg_; }
  [[nodiscard]] bool all_reached() const;
  [[nodiscard]] double last_time() const { return last_t_; }
  /// The capacity overflow counts of robot i's pipeline (read at the end of the run).
  void set_overflows(std::size_t i, const pipeline::OverflowSnapshot& s);

 private:
  MetricsConfig cfg_;
  std::vector<Vec3> goals_;
  std::vector<double> deltas_;
  const models::World* world_;
  std::vector<RobotMetrics> m_;
  std::vector<Vec3> last_p_, last_v_;
  std::vector<double> last_row_t_;
  std::vector<std::uint8_t> in_obstacle_contact_;
  std::vector<std::uint8_t> in_robot_contact_;  // pair (i, j), i < j, row-major N x N
  std::vector<TrajectoryRow> rows_;
  double t0_ = 0.0, last_t_ = 0.0;
  bool started_ = false;
};

/// Summary of a run from its per-robot metrics (what MetricsRecorder::summary() returns).
RunSummary summarize(std::span<const RobotMetrics> robots);
/// Means over repeated runs (see the header comment).
RunSummary aggregate_runs(std::span<const RunSummary> runs);

/// Everything metrics.json says about the run besides the metrics.
struct RunInfo {
  std::string scenario, method;
  std::size_t robots = 0;
  std::array<double, 3> fov_deg = {360.0, 0.0, 0.0};  ///< [fx, fz, fa]
  double delta = 0.2;
  double tau = kNaN;
  std::uint64_t seed = 0;
  double wall_s = kNaN, sim_s = kNaN;
  /// false: wall_s and the speed-up are written as null, so equal seeds give equal files.
  bool include_wall_time = true;
  /// How the robots sensed: "upright" / "inverted" LiDAR mount, ground truth, and the elevation band
  /// W was kept in (cell::SensorBand; NaN: none).
  std::string lidar_mount = "upright";
  bool perfect_sensing = false;
  std::array<double, 2> band_deg = {kNaN, kNaN};
};

/// metrics.json text: scenario, method, robots, fov, delta, tau, seed, wall_s, sim_s,
/// realtime_factor (sim_s / wall_s), goal_radius, acc_limit, acc_tolerance,
/// sensing: {lidar_mount, perfect, band_deg: [min, max] or null},
/// per_robot: [{l, t, v_mean, v_max, d_min, d_obs_min, reached, acc_ok, safe (obstacle and robot
/// clearance, see above), a_max, robot_collisions, obstacle_collisions, overflows: {scan_points: n,
/// ...: every capacity, in pipeline::Capacity order}}], summary: {l, t, v_mean, v_max, d_min,
/// d_obs_min, sr: [acc, goal, safety], collisions, robot_collisions, obstacle_collisions, reached,
/// overflows: {per capacity, summed over the robots}}. NaN and inf are written as null.
std::string metrics_json(const RunInfo& info, const MetricsConfig& cfg, std::span<const RobotMetrics> robots,
                         const RunSummary& summary);
bool write_text_file(const std::string& path, const std::string& text, std::string* error = nullptr);
/// trajectories.csv: header "robot,t,x,y,z,vx,vy,vz,speed", fixed 4 decimals (t: 3).
std::string trajectories_csv(std::span<const TrajectoryRow> rows);

}  // namespace irbl::sim
