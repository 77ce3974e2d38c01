#pragma once
// A run as a rosbag that opens in RViz: per robot i, under PREFIX (default /irbl),
//   PREFIX/robotI/odom         nav_msgs/Odometry        frame "world", child "robotI/base_link"
//   PREFIX/robotI/cloud        sensor_msgs/PointCloud2  sensor frame "robotI/livox" (replay input,
//                                                       livox_ros_driver2 layout)
//   PREFIX/robotI/cloud_world  sensor_msgs/PointCloud2  the same returns in "world" (display)
//   PREFIX/robotI/markers      visualization_msgs/MarkerArray (Fig. 6, see fig6_markers.hpp)
//   PREFIX/robotI/state        std_msgs/String          module state (JSON)
//   /tf                        tf2_msgs/TFMessage       world -> robotI/base_link -> robotI/livox
// ROS-free header (C++17 implementation).
#include <memory>
#include <string>

#include "fig6_view.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/hal/ros/rosbag_writer.hpp"

namespace irbl::rosapp {

class Fig6BagWriter {
 public:
  explicit Fig6BagWriter(std::string prefix = "/irbl") : prefix_(std::move(prefix)) {}
  std::string open(const std::string& path) { return bag_.open(path); }
  void close() { bag_.close(); }
  void write_odometry(std::size_t robot, const hal::OdometrySample& s);
  void write_cloud(std::size_t robot, const hal::LidarFrame& sensor_frame);
  void write_world_cloud(std::size_t robot, const hal::LidarFrame& world_frame);
  void write_view(const RobotView& v);
  void write_state(std::size_t robot, const ModuleState& s);
  [[nodiscard]] std::uint64_t messages() const { return bag_.messages(); }

 private:
  std::string prefix_;
  hal::rosbridge::BagWriter bag_;
};

}  // namespace irbl::rosapp
