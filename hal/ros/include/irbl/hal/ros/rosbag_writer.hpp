#pragma once
// ROS-free header (C++17/C++20; implementation C++17). Rosbag output: HAL samples (and any ROS message) into a ROS 1 bag with librosbag, no roscore.
// Record time = the sample's stamp, so a replay (or `rosbag play`) reproduces the timing.
// Not real-time (serialisation allocates): called from the simulator or a logging thread.
#include <cstdint>
#include <memory>
#include <string>

#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/odometry_source.hpp"

namespace rosbag {
class Bag;
}

namespace irbl::hal::rosbridge {

class BagWriter {
 public:
  BagWriter();
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Creates (truncates) the file. Empty on success, else the reason.
  std::string open(const std::string& path);
  void close();
  [[nodiscard]] bool is_open() const;

  void write_cloud(const std::string& topic, const std::string& frame_id, const LidarFrame& frame);
  void write_imu(const std::string& topic, const std::string& frame_id, const ImuSample& s);
  void write_odometry(const std::string& topic, const std::string& frame_id, const std::string& child_frame_id,
                      const OdometrySample& s);
  /// The librosbag handle, for C++17 (ROS) code writing other message types (markers, state);
  /// call count_message() after each write. ROS time 0 is invalid in bags: stamps must be > 0.
  rosbag::Bag* native() { return bag_.get(); }
  void count_message() { ++messages_; }

  [[nodiscard]] std::uint64_t messages() const { return messages_; }

 private:
  std::unique_ptr<rosbag::Bag> bag_;
  std::uint64_t messages_ = 0;
};

}  // namespace irbl::hal::rosbridge

