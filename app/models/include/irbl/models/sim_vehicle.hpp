#pragma once
// The simulated vehicle of one robot: what turns the pipeline's position reference into motion.
//   kReference  the vehicle flies the MPC reference exactly (kinematic; for fast sweeps and as
//               the idealised tracking the paper's MRS stack approximates)
// The full quadrotor chain (rigid body + SE(3) + mixer) is QuadrotorVehicle.
#include <Eigen/Geometry>

#include "irbl/geometry/types.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"

namespace irbl::models {

struct VehicleState {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 a = Vec3::Zero();  ///< kinematic acceleration (no gravity)
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

/// Flies the reference exactly (position, velocity, acceleration, heading).
class ReferenceVehicle {
 public:
  explicit ReferenceVehicle(const VehicleState& s0) : s_(s0) {}
  void step(double /*dt*/, const pipeline::PositionReference& ref) {
    if (!ref.valid) return;
    s_.p = ref.p;
    s_.v = ref.v;
    s_.a = ref.a;
    s_.q = Eigen::Quaterniond(Eigen::AngleAxisd(ref.heading, Vec3::UnitZ()));
  }
  [[nodiscard]] const VehicleState& state() const { return s_; }

 private:
  VehicleState s_;
};

}  // namespace irbl::models
