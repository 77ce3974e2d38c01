#pragma once
// --hal replay --rosbag FILE: the flight binary on a recorded ROS 1 bag (Point-LIO odometry,
// Livox PointCloud2, optionally an IMU), replayed in real time under the RT executive. A replay
// thread reads the bag (hal/ros RosbagReader, librosbag, no roscore) paced by the monotonic
// clock, restamps every sample into that clock and hands it to the rate groups through lock-free
// SPSC queues / triple buffers (no lock, no allocation in the groups). With an IMU topic the
// attitude group runs Mahony + SE(3) + mixer and its ESC commands go to a loopback bus (counted,
// sent nowhere); without one the position reference is computed and not flown.
// Built only when ROS 1 is found (app/flight/CMakeLists.txt).
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "flight_backend.hpp"
#include "irbl/hal/clock.hpp"

namespace irbl::app {

struct RosbagBackendOptions {
  std::string bag;
  std::string cloud_topic = "/livox/lidar";
  std::string odom_topic = "/aft_mapped_to_init";
  std::string imu_topic;  ///< empty: no IMU (reference only)
  std::string goal;       ///< X,Y,Z in the odometry frame
  std::string twist = "child";
};

/// Registers --rosbag, --cloud-topic, --imu-topic, --odom-topic, --goal, --twist.
void add_rosbag_options(CLI::App& cli, RosbagBackendOptions& o);
/// Opens and checks the bag (topics, types, first odometry); null and `err` set when unusable.
std::unique_ptr<FlightBackend> make_rosbag_backend(const RosbagBackendOptions& o, const hal::Clock& clock,
                                                   std::string& err);

}  // namespace irbl::app
