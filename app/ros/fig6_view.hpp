#pragma once
// What one robot's RViz view shows (the paper's Fig. 6): its pose p_i, the set W_i (samples),
// c_B, proj_W(c_B), the moving waypoint wp_i, the goal e_i, the A* path and the neighbours it
// estimates. Plain data (ROS-free, C++17): filled by C++20 pipeline code, drawn by C++17 ROS code.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "irbl/geometry/types.hpp"

namespace irbl::rosapp {

struct NeighbourView {
  Vec3 p = Vec3::Zero();
  double radius = 0.2;
};

struct RobotView {
  std::size_t robot = 0;
  std::int64_t stamp_ns = 0;
  Vec3 p = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  bool cell_valid = false;            ///< c_B / proj_W / W from a successful cell step
  std::vector<Vec3> w_samples;        ///< W_i = B_i ∩ FoV (decimated for display)
  Vec3 c_b = Vec3::Zero();
  Vec3 proj_w = Vec3::Zero();
  Vec3 waypoint = Vec3::Zero();       ///< wp_i
  Vec3 goal = Vec3::Zero();           ///< e_i
  std::vector<Vec3> path;             ///< A* path
  std::vector<NeighbourView> neighbours;
};

/// Module state published beside the markers (JSON text on a std_msgs/String topic).
struct ModuleState {
  std::int64_t stamp_ns = 0;
  std::string mode = "nominal";
  std::string cell_status = "ok";
  std::string plan_status = "none";
  bool goal_reached = false;
  double beta = 0.0;
  std::uint32_t cell_samples = 0, neighbours = 0, markers = 0;
  std::uint64_t cell_failures = 0, frames = 0, frames_dropped = 0, points_dropped = 0;
};
[[nodiscard]] std::string to_json(const ModuleState& s);

/// Topic names for robot i under `prefix` (default "/irbl"): PREFIX/robotI/{odom,cloud,cloud_world,markers,state}.
[[nodiscard]] std::string robot_topic(const std::string& prefix, std::size_t robot, const char* leaf);

}  // namespace irbl::rosapp
