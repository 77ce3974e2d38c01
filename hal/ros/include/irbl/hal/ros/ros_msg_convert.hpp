#pragma once
// C++17 only (ROS 1 message headers). Conversions between ROS 1 messages and the HAL types, in both directions (bag replay, bag
// output, live bridge). Reading validates every field it uses and reports the first problem as a
// typed error naming the field; the caller adds the topic (describe()). Reading a cloud does not
// allocate: points are copied into the caller's fixed-capacity LidarFrame, the excess counted.
//
// Message layouts are those of the ROS 1 message definitions (sensor_msgs/PointCloud2,
// sensor_msgs/PointField, sensor_msgs/Imu, nav_msgs/Odometry in Debian's ros-*-msgs 1.13):
//   PointField datatypes INT8=1 UINT8=2 INT16=3 UINT16=4 INT32=5 UINT32=6 FLOAT32=7 FLOAT64=8;
//   nav_msgs/Odometry: pose in header.frame_id, twist in child_frame_id.
// Per-point time, when present, is read from the first of these fields (they are the layouts of
// the drivers whose bags are common):
//   timestamp   FLOAT64 absolute ns (livox_ros_driver2 PointXYZRTLT, what Point-LIO reads)
//   offset_time UINT32  ns after header.stamp (Livox CustomMsg-style)
//   t           UINT32  ns after header.stamp (Ouster)
//   time        FLOAT32 s after header.stamp (Velodyne, Hesai)
#include <cstdint>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/PointCloud2.h>
#include <string>

#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/hal/ros/sample_sink.hpp"

namespace irbl::hal::rosbridge {

enum class MsgError : std::uint8_t {
  kOk = 0,
  kMissingField,   ///< a required field is absent
  kBadFieldType,   ///< a field has a datatype or count we cannot read
  kBadLayout,      ///< sizes/offsets inconsistent (data shorter than width*height*point_step, ...)
  kBigEndian,      ///< is_bigendian clouds are not supported
  kNonFinite,      ///< NaN/inf in a field that must be finite
  kBadQuaternion,  ///< orientation not a unit quaternion
  kTimeOutOfRange, ///< per-point time too far from the header stamp (wrong unit?)
};
[[nodiscard]] const char* to_string(MsgError e);

struct ConvertResult {
  MsgError error = MsgError::kOk;
  const char* field = "";   ///< the offending field (message path)
  const char* detail = "";  ///< what was expected
  std::uint32_t capacity_dropped = 0;  ///< cloud points beyond cap::kMaxScanPoints
  std::uint32_t invalid_points = 0;    ///< cloud points with non-finite x/y/z (skipped, counted)
  [[nodiscard]] bool ok() const { return error == MsgError::kOk; }
};
/// "topic '/livox/lidar': field 'intensity' missing (need intensity or reflectivity)"
[[nodiscard]] std::string describe(const ConvertResult& r, const std::string& topic);

[[nodiscard]] std::int64_t to_ns(const ros::Time& t);
[[nodiscard]] ros::Time from_ns(std::int64_t ns);

/// PointCloud2 -> one LidarFrame (stamp = header.stamp). Needs x, y, z (FLOAT32/FLOAT64) and
/// intensity or reflectivity (any numeric type, clamped to 0..255). frame.dropped counts both
/// capacity drops and non-finite points (also reported separately in the result).
[[nodiscard]] ConvertResult cloud_to_frame(const sensor_msgs::PointCloud2& msg, LidarFrame* out);
/// LidarFrame -> PointCloud2 in livox_ros_driver2's layout (x y z intensity: FLOAT32, tag line:
/// UINT8, timestamp: FLOAT64 absolute ns; point_step 26, dense, little endian).
void frame_to_cloud(const LidarFrame& frame, const std::string& frame_id, sensor_msgs::PointCloud2* out);

[[nodiscard]] ConvertResult imu_from_msg(const sensor_msgs::Imu& msg, ImuSample* out);
/// orientation is marked "not provided" (orientation_covariance[0] = -1, as the message defines).
void imu_to_msg(const ImuSample& s, const std::string& frame_id, sensor_msgs::Imu* out);

[[nodiscard]] ConvertResult odometry_from_msg(const nav_msgs::Odometry& msg, TwistFrame twist, OdometrySample* out);
/// Writes the twist in the child frame (message definition).
void odometry_to_msg(const OdometrySample& s, const std::string& frame_id, const std::string& child_frame_id,
                     nav_msgs::Odometry* out);

}  // namespace irbl::hal::rosbridge
