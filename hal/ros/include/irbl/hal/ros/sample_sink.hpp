#pragma once
// Where a ROS backend (bag reader, live subscriptions) delivers converted samples. ROS-free and
// valid C++17: ROS 1's generated message headers do not compile as C++20 (they use
// std::allocator<void>::rebind), so the ROS-facing translation units are C++17 and meet the
// C++20 pipeline code only through plain HAL types and interfaces like this one.
#include <cstdint>
#include <string>

#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/odometry_source.hpp"

namespace irbl::hal::rosbridge {

class SampleSink {
 public:
  virtual ~SampleSink() = default;
  /// A frame to fill, or nullptr when none is free (the sink counts the drop; the message is skipped).
  virtual LidarFrame* begin_cloud() = 0;
  virtual void commit_cloud(LidarFrame* frame) = 0;
  virtual void abort_cloud(LidarFrame* frame) = 0;
  virtual void on_imu(const ImuSample& s) = 0;
  virtual void on_odometry(const OdometrySample& s) = 0;
};

/// Where the odometry's twist is expressed. kChild is what nav_msgs/Odometry defines;
/// kParent for publishers that put the world-frame velocity there.
enum class TwistFrame : std::uint8_t { kChild, kParent };

struct RosTopics {
  std::string cloud;  ///< sensor_msgs/PointCloud2 (required)
  std::string odom;   ///< nav_msgs/Odometry (required)
  std::string imu;    ///< sensor_msgs/Imu (optional: empty = none)
  TwistFrame twist = TwistFrame::kChild;
};

struct RosInputStats {
  std::uint64_t clouds = 0, imu = 0, odometry = 0;
  std::uint64_t rejected = 0;                 ///< live: bad messages dropped (replay stops instead)
  std::uint64_t points_capacity_dropped = 0;  ///< beyond cap::kMaxScanPoints per frame
  std::uint64_t points_invalid = 0;           ///< non-finite x/y/z
};

}  // namespace irbl::hal::rosbridge
