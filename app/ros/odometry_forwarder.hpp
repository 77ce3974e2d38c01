#pragma once
// Point-LIO's odometry as the odometry message irbl-flight --hal linux reads. Point-LIO publishes
// the pose of its sensor frame (the MID-360's) in its own world frame (the sensor's first pose);
// the flight wants the body's pose in the mission frame. body_odometry() re-expresses one estimate
// through the LiDAR-to-body extrinsic and the odometry-to-mission transform; OdometryForwarder
// stamps it on this computer's CLOCK_MONOTONIC, signs it when given a key, and sends it over UDP.
// ROS-free (the C++17 node and the C++20 tests both include it).
#include <netinet/in.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>

#include "irbl/geometry/types.hpp"

namespace irbl::rosapp {

/// Maps frame B into frame A: x_A = q * x_B + t.
struct RigidTransform {
  Vec3 t = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

/// "x,y,z,roll,pitch,yaw": metres and degrees, q = Rz(yaw) Ry(pitch) Rx(roll). False when malformed.
bool parse_transform(const std::string& text, RigidTransform* out);

/// One estimate as the odometry publishes it.
struct SensorOdometry {
  Vec3 position = Vec3::Zero();                                  ///< sensor origin, odometry world frame
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< sensor to odometry world
  Vec3 velocity = Vec3::Zero();                                  ///< of the sensor origin, odometry world frame
  Vec3 angular_rate = Vec3::Zero();                              ///< sensor frame
};

/// The same motion, of the body, in the mission frame.
struct BodyOdometry {
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body to mission
  Vec3 velocity = Vec3::Zero();                                  ///< mission frame
  Vec3 angular_rate = Vec3::Zero();                              ///< body frame
};

/// body_from_sensor: the LiDAR's pose in the body frame (the mount extrinsic);
/// mission_from_odom: the odometry's world frame in the mission frame.
BodyOdometry body_odometry(const SensorOdometry& s, const RigidTransform& body_from_sensor,
                           const RigidTransform& mission_from_odom);

class OdometryForwarder {
 public:
  OdometryForwarder() = default;
  OdometryForwarder(const OdometryForwarder&) = delete;
  OdometryForwarder& operator=(const OdometryForwarder&) = delete;
  ~OdometryForwarder();

  /// to: "IP:PORT"; from: "" or "IP[:PORT]" to bind (the flight accepts one source address);
  /// key_file: "" sends unsigned messages, else signed ones (the flight's key file rules apply).
  /// Returns "" or what is wrong.
  std::string open(const std::string& to, const std::string& from, const std::string& key_file);
  /// One message stamped `stamp_mono_ns` (CLOCK_MONOTONIC). False when the send failed (counted).
  bool send(const BodyOdometry& b, std::int64_t stamp_mono_ns);

  [[nodiscard]] std::uint64_t sent() const { return sent_; }
  [[nodiscard]] std::uint64_t send_errors() const { return send_errors_; }
  [[nodiscard]] bool signing() const { return sign_; }

 private:
  int fd_ = -1;
  sockaddr_in dst_{};
  bool sign_ = false;
  std::array<std::uint8_t, 32> key_{};
  std::uint32_t sequence_ = 0;
  std::uint64_t counter_ = 0;
  std::uint64_t sent_ = 0;
  std::uint64_t send_errors_ = 0;
};

}  // namespace irbl::rosapp
