#pragma once
// Flight configuration: one TOML file for rates, budgets, RT placement, cell parameters, FoV,
// robot radius, sensor mounting, ESC mapping and failsafe limits. Loaded and validated at start;
// any error names the offending key (unknown keys are errors too: a typo must not fly silently).
#include <array>
#include <string>
#include <string_view>

#include "irbl/cell/cell_params.hpp"
#include "irbl/config/rate_groups.hpp"
#include "irbl/geometry/types.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"

namespace irbl::app {

struct RateGroupSpec {
  double rate_hz = 0;
  double budget_us = 0;
  int priority = 0;  ///< SCHED_FIFO priority when permitted (0 = normal scheduling)
  int cpu = -1;      ///< pinned CPU, -1 = any
};

/// The [rates] default of a task: its row of the rate-group table (config/rate_groups.hpp); a task
/// sharing its group's thread (the planner) has the group's priority.
constexpr RateGroupSpec default_rates(std::string_view task) {
  const rates::TaskEntry& t = rates::task_entry(task);
  return {1e9 / static_cast<double>(rates::task_period_ns(task)), static_cast<double>(t.budget_ns) / 1e3,
          rates::group(t.group).priority, -1};
}

struct LidarConfig {
  double pitch_deg = 0.0;               ///< sensor pitch in the body frame (f_a of the paper's FoV)
  double roll_deg = 0.0;                ///< sensor roll about body +x (180: hung upside down)
  /// The sensor's vertical window in its own frame (MID-360 user manual: -7..52 deg).
  double window_min_deg = -7.0;
  double window_max_deg = 52.0;
  /// W stays inside the elevations this window sees at every azimuth (cell::SensorBand).
  bool cell_within_window = true;
  Vec3 offset = Vec3(0.0, 0.0, 0.1);    ///< sensor origin in the body frame (m)
  std::string host_ip = "192.168.1.50";
  std::string sensor_ip = "192.168.1.12";
  /// "" (unicast to host_ip) or a group in 224.0.0.0/4 the sensor streams points and IMU to, so the
  /// odometry's driver and the flight both receive them (Livox-SDK2's multicast_ip).
  std::string multicast_group;
  int point_port = 56300;               ///< Livox SDK2 default ports (see shared/specs)
  int imu_port = 56400;
  int control_port = 56100;
  bool require_crc = true;
  /// irbl-flight --hal linux: how long discovery is repeated (once a second) before the start is
  /// refused; a MID-360 powered with the computer answers only after its boot.
  double discovery_timeout_s = 10.0;
};

/// The external odometry input (hal/odometry_udp, --hal linux): where its datagrams arrive, the
/// only sender taken, and the key of signed messages. --odom-bind / --odom-port override the first two.
struct OdometryConfig {
  std::string bind_ip = "127.0.0.1";    ///< the odometry process runs on the flight computer
  int port = 5600;
  std::string source_ip = "127.0.0.1";  ///< only datagrams from this address ("0.0.0.0": any)
  int source_port = 0;                  ///< and from this port (0: any)
  std::string key_file;                 ///< HMAC key (32 raw bytes, mode 0600): only signed messages; "": none
};

struct EscConfig {
  std::string interface = "can0";
  int motor_count = 4;
  std::array<int, 8> esc_index{0, 1, 2, 3, 4, 5, 6, 7};  ///< DroneCAN RawCommand array slot of motor i
  int node_id = 100;                                     ///< our DroneCAN node ID
};

// ---- deployment: what the preflight and the systemd unit check on the target ------------------
struct DeployConfig {
  std::string lidar_interface = "eth0";  ///< Ethernet port of the LiDAR (must hold lidar.host_ip)
  int can_bitrate = 1000000;             ///< expected ESC bus bitrate (DroneCAN buses run 1 Mbit/s)
  std::string log_dir = "/var/log/irbl"; ///< flight logs and timing reports (free space checked)
  int min_free_disk_mb = 512;            ///< preflight FAILs below this, WARNs below 4x
  double discovery_timeout_s = 1.0;      ///< LiDAR discovery answer timeout (preflight)
  double can_listen_s = 1.5;             ///< how long the preflight listens for ESC NodeStatus
};

struct FlightConfig {
  RateGroupSpec attitude = default_rates("attitude");
  RateGroupSpec position = default_rates("position");
  RateGroupSpec cell = default_rates("cell");
  RateGroupSpec map = default_rates("map");
  RateGroupSpec planner = default_rates("planner");  ///< runs in the map thread (both touch the global map)
  cell::CellParams cell_params;
  LidarConfig lidar;
  OdometryConfig odometry;
  /// map.early_stop_free_beams (map::LocalMapConfig): a 20,000-point MID-360 frame inserts 2.9x
  /// faster (BM_LocalMapInsertEarlyStop), at the price of stale hits cleared later. On by default,
  /// as in pipeline::default_local_map() (the simulator's setting): false gives OctoMap's whole beams.
  bool map_early_stop_free_beams = true;
  /// cell.blind_neighbour_lead_s / _max (pipeline::PipelineConfig): the separation we take alone
  /// from a neighbour whose sensor band does not hold us.
  double blind_neighbour_lead_s = pipeline::kBlindNeighbourLeadS;
  double blind_neighbour_lead_max = pipeline::kBlindNeighbourLeadMax;
  double blind_neighbour_margin_deg = pipeline::kBlindNeighbourMarginDeg;
  EscConfig esc;
  pipeline::FailsafeConfig failsafe;
  Vec3 goal = Vec3(0.0, 0.0, 1.5);
  bool goal_set = false;  ///< [mission] goal given: --hal linux flies to it when --goal is not
  DeployConfig deploy;
};

/// Loads `path` into `out` (starting from defaults). Returns an empty string on success, else a
/// one-line error naming the key, e.g. "cell.d_u: must be >= 0 (got -1)".
std::string load_flight_config(const std::string& path, FlightConfig& out);
/// Same from TOML text (tests, embedded defaults).
std::string parse_flight_config(const std::string& toml_text, FlightConfig& out);
/// The LiDAR's sensor-to-body transform (lidar.pitch_deg like f_a: positive tilts the sensor's
/// forward axis up, i.e. a rotation of -pitch about body +y, applied after lidar.roll_deg about
/// body +x; then the offset):
/// what the pipeline needs to put sensor-frame points into the world.
pipeline::SensorMount sensor_mount(const LidarConfig& lidar);
/// The pipeline's config for this flight: cell parameters, goal, and the neighbour model sized
/// from the robot radius delta (CWVD radius, marker detector).
pipeline::PipelineConfig pipeline_config(const FlightConfig& fc, const Vec3& goal);
/// Semantic checks shared by both (rates, budgets vs periods, cell params).
std::string validate_flight_config(const FlightConfig& cfg);

}  // namespace irbl::app
