#pragma once
// Motor layout shared by the mixer and the quadrotor model. Body frame FLU (x forward, y left,
// z up); world frame ENU. A motor at (x, y) with thrust f (along +z body) gives the body torque
// (y f, -x f, spin c_tau f): spin = +1 when the rotor's reaction torque is about +z.
#include <array>
#include <cmath>
#include <cstddef>

#include "irbl/config/capacities.hpp"

namespace irbl::control {

struct MotorPosition {
  double x = 0.0;     ///< m, body forward
  double y = 0.0;     ///< m, body left
  double spin = 1.0;  ///< +1 / -1: sign of the reaction (yaw) torque
};

struct MotorGeometry {
  std::array<MotorPosition, cap::kMaxMotors> motor{};
  std::size_t count = 0;
  double torque_coefficient = 0.016;  ///< c_tau (m): yaw torque per newton of thrust
  double thrust_max = 12.0;           ///< N per motor at command 1.0
  double thrust_min = 0.3;            ///< N per motor: idle (motors never stop in flight)

  /// Quad X, arm length L (centre to motor): motors 0 front-left, 1 rear-left, 2 rear-right,
  /// 3 front-right at 45 deg; spins +1, -1, +1, -1 (diagonal pairs turn the same way).
  static MotorGeometry quad_x(double arm_length, double thrust_max_n, double c_tau) {
    MotorGeometry g;
    const double d = arm_length / std::sqrt(2.0);
    g.motor[0] = {d, d, 1.0};
    g.motor[1] = {-d, d, -1.0};
    g.motor[2] = {-d, -d, 1.0};
    g.motor[3] = {d, -d, -1.0};
    g.count = 4;
    g.torque_coefficient = c_tau;
    g.thrust_max = thrust_max_n;
    g.thrust_min = 0.025 * thrust_max_n;
    return g;
  }
};

}  // namespace irbl::control
