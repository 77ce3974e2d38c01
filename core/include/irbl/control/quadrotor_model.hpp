#pragma once
// Quadrotor model for simulation (simulator and SITL): rigid body, first-order rotor dynamics,
// linear drag, RK4 at >= 500 Hz (internal sub-steps of at most max_step), deterministic (no noise;
// noise belongs to the sensor models of the caller).
//
// Default parameters, a ~2 kg, 500 mm wheelbase quad X:
//   mass 2.0 kg; arm (centre to motor) 0.25 m; inertia diag(0.0217, 0.0217, 0.040) kg m^2
//   (point masses 0.12 kg at the motors + a 1.5 kg 0.15 m central body); 12 N max per motor
//   (thrust/weight 2.45); c_tau 0.016 m (yaw torque per newton); rotor time constant 0.03 s;
//   linear drag (body axes) 0.25, 0.25, 0.40 N s/m; g = 9.81 m/s^2.
// Frames: world ENU (z up), body FLU, attitude q rotates body to world. Rotor state is the
// normalised rotor speed s in [0, 1] (thrust f = f_max s^2); the motor command (the ESC's
// normalised command) is the speed set-point, so hover at command sqrt(m g / (4 f_max)).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include <Eigen/Geometry>

#include "irbl/control/motor_geometry.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::control {

struct QuadrotorParams {
  double mass = 2.0;
  Vec3 inertia = Vec3(0.0217, 0.0217, 0.040);
  Vec3 drag = Vec3(0.25, 0.25, 0.40);
  double gravity = 9.81;
  double motor_time_constant = 0.03;
  double max_step = 0.002;  ///< RK4 sub-step (500 Hz floor)
  MotorGeometry geometry = MotorGeometry::quad_x(0.25, 12.0, 0.016);
};

struct QuadrotorState {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 w = Vec3::Zero();  ///< body angular velocity
  std::array<double, cap::kMaxMotors> rotor{};  ///< normalised rotor speed
};

struct ImuSample {
  Vec3 gyro = Vec3::Zero();   ///< body angular velocity, rad/s
  Vec3 accel = Vec3::Zero();  ///< specific force in body, m/s^2 (hover: (0, 0, g))
};

enum class ModelStatus : std::uint8_t { kOk = 0, kBadInput, kBadConfig };

class QuadrotorModel {
 public:
  [[nodiscard]] ModelStatus configure(const QuadrotorParams& params);
  void reset(const QuadrotorState& state);
  /// Advances by dt with the motor commands (0..1, one per motor) held. NaN commands are
  /// treated as 0 and reported as kBadInput (the step still happens).
  [[nodiscard]] ModelStatus step(double dt, std::span<const double> motor_commands);
  [[nodiscard]] const QuadrotorState& state() const { return x_; }
  [[nodiscard]] const QuadrotorParams& params() const { return prm_; }
  /// Ideal IMU at the current state and held commands.
  [[nodiscard]] ImuSample imu() const;
  [[nodiscard]] double time() const { return t_; }
  /// Motor command of hover (each motor).
  [[nodiscard]] double hover_command() const;

 private:
  struct Deriv {
    Vec3 dp, dv;
    Eigen::Vector4d dq;
    Vec3 dw;
    std::array<double, cap::kMaxMotors> drotor;
  };
  Deriv derivative(const QuadrotorState& x) const;
  static QuadrotorState add(const QuadrotorState& x, const Deriv& d, double h, std::size_t n);

  QuadrotorParams prm_{};
  QuadrotorState x_{};
  std::array<double, cap::kMaxMotors> cmd_{};
  double t_ = 0.0;
  bool configured_ = false;
};

}  // namespace irbl::control
