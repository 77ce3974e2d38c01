#pragma once
// First-order ESC + motor model of the simulated DroneCAN ESCs (irbl-esc-sim on a real CAN
// interface, the SITL's in-process ESC nodes): rpm follows the commanded fraction of max rpm
// with time constant tau; current grows with the cube of speed (propeller load); the battery sags
// under current; temperature rises with current and relaxes to ambient.
#include <cstdint>

namespace irbl::models {

struct EscMotorParams {
  double max_rpm = 20000.0;
  double tau_s = 0.05;
  double max_current_a = 30.0;
  double battery_v = 16.8;
  double internal_ohm = 0.02;
  double ambient_k = 298.15;
  double heat_k_per_a2s = 0.002;
  double cool_per_s = 0.05;
};

struct EscMotorState {
  double rpm = 0, current = 0, voltage = 16.8, temperature_k = 298.15;
};

inline void step_motor(const EscMotorParams& p, std::int16_t raw_cmd, double dt, EscMotorState& s) {
  const double frac = raw_cmd <= 0 ? 0.0 : (raw_cmd >= 8191 ? 1.0 : raw_cmd / 8191.0);  // no reverse
  const double target = frac * p.max_rpm;
  const double a = dt >= p.tau_s ? 1.0 : dt / p.tau_s;
  s.rpm += (target - s.rpm) * a;
  const double w = s.rpm / p.max_rpm;
  s.current = p.max_current_a * w * w * w;
  s.voltage = p.battery_v - p.internal_ohm * s.current;
  s.temperature_k += (p.heat_k_per_a2s * s.current * s.current - p.cool_per_s * (s.temperature_k - p.ambient_k)) * dt;
}

}  // namespace irbl::models
