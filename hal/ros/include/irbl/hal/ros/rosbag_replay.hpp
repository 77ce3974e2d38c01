#pragma once
// Rosbag replay backend: a RosbagReader feeding SensorQueues, i.e. a bag's PointCloud2 (one
// LidarFrame per message), Imu and Odometry behind the HAL source interfaces, with time from the
// bag (the replay clock follows the record time of the messages taken, never going back).
// Not real-time: pump_until() reads and decodes (allocates); the pipeline reads the queues.
#include <cstdint>
#include <memory>
#include <string>

#include "irbl/hal/replay/capture_clock.hpp"
#include "irbl/hal/ros/rosbag_reader.hpp"
#include "irbl/hal/ros/sensor_queues.hpp"

namespace irbl::hal::rosbridge {

class RosbagReplay {
 public:
  RosbagReplay();
  std::string open(const std::string& path, const RosTopics& topics) { return reader_.open(path, topics); }
  /// Queues every message recorded at or before t_ns; empty, or the first bad message's reason.
  std::string pump_until(std::int64_t t_ns);
  [[nodiscard]] bool at_end() const { return reader_.at_end(); }
  [[nodiscard]] std::int64_t next_time_ns() const { return reader_.next_time_ns(); }
  [[nodiscard]] std::int64_t begin_ns() const { return reader_.begin_ns(); }
  [[nodiscard]] std::int64_t end_ns() const { return reader_.end_ns(); }

  LidarSource& lidar() { return queues_->lidar; }
  ImuSource& imu() { return queues_->imu; }
  OdometrySource& odometry() { return queues_->odometry; }
  [[nodiscard]] const SensorQueues& queues() const { return *queues_; }
  [[nodiscard]] const Clock& clock() const { return clock_; }
  [[nodiscard]] const RosInputStats& stats() const { return reader_.stats(); }

 private:
  RosbagReader reader_;
  std::unique_ptr<SensorQueues> queues_;
  std::unique_ptr<QueueSink> sink_;
  replay::CaptureClock clock_;
};

}  // namespace irbl::hal::rosbridge
