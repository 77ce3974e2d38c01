#pragma once
// The full vehicle of the simulator: the core's quadrotor model (rigid body, rotor lag, drag, RK4)
// driven by the pipeline's attitude group (Mahony estimate + SE(3) + mixer), exactly as the
// flight binary drives its ESCs. The IMU is the model's (gyro + specific force) with noise.
#include "irbl/control/quadrotor_model.hpp"
#include "irbl/models/sim_rng.hpp"
#include "irbl/models/sim_vehicle.hpp"

namespace irbl::models {

class QuadrotorVehicle {
 public:
  QuadrotorVehicle(const VehicleState& s0, std::uint64_t seed, bool perfect_imu);
  /// One attitude-group tick: IMU -> pipeline.step_attitude -> motors -> model (dt).
  void step(double dt, std::int64_t now_ns, pipeline::RobotPipeline& pipe, const pipeline::PoseEstimate& odometry,
            bool odometry_fresh, double odometry_dt);
  [[nodiscard]] const VehicleState& state() const { return s_; }

 private:
  control::QuadrotorModel model_;
  models::SimRng rng_;
  bool perfect_;
  VehicleState s_;
  pipeline::AttitudeOutput out_;
};

}  // namespace irbl::models
