#pragma once
#include <Eigen/Geometry>
#include <cstdint>

#include "irbl/geometry/types.hpp"

namespace irbl::hal {

/// Pose and velocity of the robot in the mission (world) frame, from an onboard odometry
/// (Point-LIO on the real robots, the simulator's noisy truth in SITL).
struct OdometrySample {
  std::int64_t stamp_ns = 0;
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body to world
  Vec3 velocity = Vec3::Zero();
};

class OdometrySource {
 public:
  virtual ~OdometrySource() = default;
  virtual bool poll(OdometrySample& out) = 0;
  [[nodiscard]] virtual std::int64_t last_sample_ns() const = 0;
};

}  // namespace irbl::hal
