#pragma once
// Odometry error model: what a LiDAR-inertial odometry would report for a true state. The
// position estimate = truth + slowly drifting bias (random walk, sigma_drift m/sqrt(s)) + white
// noise; the yaw estimate drifts the same way (rad/sqrt(s)). Errors are additive: the coupling of
// a yaw error into position (real odometry) is not modelled. Velocity = truth + white noise.
// `perfect` returns the truth.
#include <Eigen/Geometry>
#include <cstdint>

#include "irbl/geometry/types.hpp"
#include "irbl/models/sim_rng.hpp"

namespace irbl::models {

struct OdometryConfig {
  double position_noise = 0.01;   ///< m, white, per sample
  double velocity_noise = 0.02;   ///< m/s, white, per sample
  double position_drift = 0.005;  ///< m/sqrt(s), random-walk bias per axis (z: half)
  double yaw_drift = 0.0005;      ///< rad/sqrt(s), random-walk yaw bias
  bool perfect = false;
  std::uint64_t seed = 1;
};

struct OdometryEstimate {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

class OdometrySim {
 public:
  explicit OdometrySim(const OdometryConfig& cfg = {}) : cfg_(cfg), rng_(cfg.seed) {}
  /// Advances the drift by dt seconds and returns the estimate of the true state.
  OdometryEstimate measure(const Vec3& position, const Vec3& velocity, const Eigen::Quaterniond& orientation,
                           double dt);
  [[nodiscard]] const Vec3& position_bias() const { return bias_; }
  [[nodiscard]] double yaw_bias() const { return yaw_bias_; }

 private:
  OdometryConfig cfg_;
  SimRng rng_;
  Vec3 bias_ = Vec3::Zero();
  double yaw_bias_ = 0.0;
};

}  // namespace irbl::models
