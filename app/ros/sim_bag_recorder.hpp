#pragma once
// irbl-sim --bag FILE: records every robot's odometry, LiDAR frames (sensor and world frame),
// Fig. 6 markers and module state into a rosbag (topics in fig6_bag_writer.hpp), once per
// sensing window (10 Hz). Bag time = simulated time + 1 s (ROS time 0 is not a valid bag time).
#include <memory>
#include <string>

#include "step_recorder.hpp"

namespace irbl::rosapp {

inline constexpr std::int64_t kSimBagEpochNs = 1'000'000'000;

/// nullptr and *error set when the file cannot be created.
std::unique_ptr<simulator::StepRecorder> make_sim_bag_recorder(const std::string& path, std::string* error);

}  // namespace irbl::rosapp
