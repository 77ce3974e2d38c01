#pragma once
// Reads a ROS 1 bag with librosbag (no roscore): sensor_msgs/PointCloud2, sensor_msgs/Imu and
// nav_msgs/Odometry messages of the chosen topics, in the bag's record order, converted to HAL
// samples (header stamps) and delivered to a SampleSink. ROS-free header (C++17/C++20); the
// implementation is a C++17 translation unit. Not real-time: decoding allocates.
#include <cstdint>
#include <memory>
#include <string>

#include "irbl/hal/ros/sample_sink.hpp"

namespace irbl::hal::rosbridge {

class RosbagReader {
 public:
  RosbagReader();
  ~RosbagReader();
  RosbagReader(const RosbagReader&) = delete;
  RosbagReader& operator=(const RosbagReader&) = delete;

  /// Opens the bag and checks each topic exists with the expected type. Empty when ready, else
  /// the reason (file; topic and its actual type; the bag's topics when one is missing).
  std::string open(const std::string& path, const RosTopics& topics);
  /// Delivers every message recorded at or before t_ns. Empty on success, else the first bad
  /// message ("topic '/x': field 'y' missing (...)"); reading stops at it.
  std::string pump_until(std::int64_t t_ns, SampleSink& sink);
  [[nodiscard]] bool at_end() const;
  /// Record time of the next unread message (end_ns() at the end).
  [[nodiscard]] std::int64_t next_time_ns() const;
  [[nodiscard]] std::int64_t begin_ns() const { return begin_ns_; }
  [[nodiscard]] std::int64_t end_ns() const { return end_ns_; }
  [[nodiscard]] const RosInputStats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RosTopics topics_;
  RosInputStats stats_;
  std::int64_t begin_ns_ = 0, end_ns_ = 0;
};

}  // namespace irbl::hal::rosbridge
