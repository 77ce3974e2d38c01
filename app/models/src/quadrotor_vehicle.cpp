#include "irbl/models/quadrotor_vehicle.hpp"

#include <array>
#include <span>

namespace irbl::models {
namespace {
constexpr double kGyroNoise = 0.003;  // rad/s per sample (MEMS class)
constexpr double kAccelNoise = 0.05;  // m/s^2 per sample
}  // namespace

QuadrotorVehicle::QuadrotorVehicle(const VehicleState& s0, std::uint64_t seed, bool perfect_imu)
    : rng_(seed), perfect_(perfect_imu), s_(s0) {
  (void)model_.configure(control::QuadrotorParams{});
  control::QuadrotorState x;
  x.p = s0.p;
  x.v = s0.v;
  x.q = s0.q;
  x.rotor.fill(model_.hover_command());  // start in hover (airborne at the start position)
  model_.reset(x);
}

void QuadrotorVehicle::step(double dt, std::int64_t now_ns, pipeline::RobotPipeline& pipe,
                            const pipeline::PoseEstimate& odometry, bool odometry_fresh, double odometry_dt) {
  const control::ImuSample imu = model_.imu();
  pipeline::AttitudeInput in;
  in.gyro = imu.gyro;
  in.accel = imu.accel;
  if (!perfect_) {
    in.gyro += Vec3(rng_.normal(), rng_.normal(), rng_.normal()) * kGyroNoise;
    in.accel += Vec3(rng_.normal(), rng_.normal(), rng_.normal()) * kAccelNoise;
  }
  in.dt = dt;
  in.odometry = odometry;
  in.odometry_fresh = odometry_fresh;
  in.odometry_dt = odometry_dt;
  pipe.step_attitude(now_ns, in, pipeline::VehicleMode::kNominal, out_);
  const std::size_t n = pipe.config().motors.count;
  std::array<double, cap::kMaxMotors> cmd{};
  for (std::size_t i = 0; i < n; ++i) cmd[i] = out_.motors.command[i];
  const Vec3 v_before = model_.state().v;
  (void)model_.step(dt, std::span<const double>(cmd.data(), n));
  const control::QuadrotorState& x = model_.state();
  s_.p = x.p;
  s_.v = x.v;
  s_.a = (x.v - v_before) / dt;
  s_.q = x.q;
}

}  // namespace irbl::models
