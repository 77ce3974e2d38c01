#include "irbl/models/odometry_sim.hpp"

#include <cmath>

namespace irbl::models {

OdometryEstimate OdometrySim::measure(const Vec3& position, const Vec3& velocity, const Eigen::Quaterniond& orientation,
                                      double dt) {
  OdometryEstimate e{position, velocity, orientation};
  if (cfg_.perfect) return e;
  const double s = std::sqrt(std::max(0.0, dt));
  bias_ += Vec3(rng_.normal(), rng_.normal(), 0.5 * rng_.normal()) * (cfg_.position_drift * s);
  yaw_bias_ += rng_.normal() * cfg_.yaw_drift * s;
  e.position += bias_ + Vec3(rng_.normal(), rng_.normal(), rng_.normal()) * cfg_.position_noise;
  e.velocity += Vec3(rng_.normal(), rng_.normal(), rng_.normal()) * cfg_.velocity_noise;
  e.orientation = (Eigen::AngleAxisd(yaw_bias_, Vec3::UnitZ()) * orientation).normalized();
  return e;
}

}  // namespace irbl::models
