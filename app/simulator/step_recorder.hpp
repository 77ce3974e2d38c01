#pragma once
// Hook for recording a simulation (e.g. into a rosbag, app/ros/sim_bag_recorder.hpp): the
// simulator calls on_window() once per robot after every sensing window (100 ms), from its
// main thread after all robots stepped, so an implementation may read the robot's pipeline
// (inspection accessors) without racing the step threads. Kept here, ROS-free, so irbl-sim
// builds without ROS.
#include <cstddef>
#include <cstdint>

namespace irbl::simulator {

struct RobotRecord;

class StepRecorder {
 public:
  virtual ~StepRecorder() = default;
  /// `t0_ns`: start of the window just simulated (the LiDAR frame's time).
  virtual void on_window(std::size_t robot, std::int64_t t0_ns, const RobotRecord& r) = 0;
};

}  // namespace irbl::simulator
