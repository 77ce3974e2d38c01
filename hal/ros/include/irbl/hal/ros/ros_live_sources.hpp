#pragma once
// Live ROS 1 backend: joins a ROS master and subscribes to a PointCloud2 (e.g. Livox's
// /livox/lidar), an Odometry (e.g. Point-LIO's /aft_mapped_to_init) and optionally an Imu topic;
// each message is converted into HAL samples and handed to a SampleSink, exactly as the rosbag
// reader does. Callbacks run inside spin_once() in the caller's thread (single-threaded
// lockstep, no lock). A bad message is dropped, counted, and its reason kept and printed once
// per distinct reason. ROS-free header; C++17 implementation.
#include <cstdint>
#include <memory>
#include <string>

#include "irbl/hal/ros/sample_sink.hpp"

namespace irbl::hal::rosbridge {

class RosLiveSources {
 public:
  RosLiveSources();
  ~RosLiveSources();
  RosLiveSources(const RosLiveSources&) = delete;
  RosLiveSources& operator=(const RosLiveSources&) = delete;

  /// ros::init (argv remappings are honoured), waits up to `master_wait_s` for the master, then
  /// subscribes. Empty when running, else the reason.
  std::string start(int argc, char** argv, const std::string& node_name, const RosTopics& topics, SampleSink& sink,
                    double master_wait_s = 10.0);
  /// Processes pending callbacks; false once ROS is shutting down (Ctrl-C, rosnode kill).
  bool spin_once();
  [[nodiscard]] const RosInputStats& stats() const { return stats_; }
  [[nodiscard]] const std::string& last_error() const { return last_error_; }

 private:
  struct Impl;
  void reject(const std::string& why);
  std::unique_ptr<Impl> impl_;
  RosTopics topics_;
  SampleSink* sink_ = nullptr;
  RosInputStats stats_;
  std::string last_error_;
};

}  // namespace irbl::hal::rosbridge
