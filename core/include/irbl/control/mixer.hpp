#pragma once
// Motor mixer: collective thrust + body torques -> per-motor thrusts -> ESC commands.
//
// Allocation: w = B f with B (4 x n) = [1; y_i; -x_i; spin_i c_tau], f = B^+ w (pseudo-inverse,
// computed at configure()). Saturation keeps attitude authority, in priority order:
//   1. roll/pitch torque: kept in full if some collective shift fits it inside [f_min, f_max],
//      else scaled down (direction kept) to the largest scale that fits;
//   2. yaw torque: the largest scale in [0, 1] that still fits next to (1);
//   3. collective thrust: moved to the nearest value that fits next to (1) and (2).
// So under saturation the thrust gives way first, then yaw, then roll/pitch magnitude; the
// roll/pitch torque direction (sign of each) is never changed.
// ESC: thrust is quadratic in rotor speed and the ESC command is linear in speed, so
// command = sqrt(f / f_max) in [0, 1]; DroneCAN RawCommand value = round(command * 8191).
#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "irbl/control/motor_geometry.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::control {

enum class MixerStatus : std::uint8_t {
  kOk = 0,
  kSaturated,  ///< limits reached: priorities applied (see flags of MixerOutput)
  kBadInput,   ///< NaN/inf request: all motors at idle
  kBadConfig,  ///< geometry cannot produce independent thrust/roll/pitch/yaw, or not configured
};

inline constexpr std::int32_t kRawCommandMax = 8191;

struct MixerOutput {
  std::array<double, cap::kMaxMotors> thrust{};        ///< N
  std::array<double, cap::kMaxMotors> command{};       ///< normalised ESC command 0..1
  std::array<std::int32_t, cap::kMaxMotors> raw{};     ///< DroneCAN RawCommand 0..8191
  std::size_t count = 0;
  double achieved_thrust = 0.0;
  Vec3 achieved_torque = Vec3::Zero();
  double roll_pitch_scale = 1.0;  ///< < 1: roll/pitch torque reduced
  double yaw_scale = 1.0;         ///< < 1: yaw torque reduced
  bool thrust_limited = false;
};

class Mixer {
 public:
  [[nodiscard]] MixerStatus configure(const MotorGeometry& geometry);
  [[nodiscard]] MixerStatus mix(double thrust, const Vec3& torque, MixerOutput& out) const;
  /// B f: thrust and torques produced by per-motor thrusts (the inverse of mix when unsaturated).
  void unmix(const std::array<double, cap::kMaxMotors>& thrust, double& total, Vec3& torque) const;
  [[nodiscard]] double command_of_thrust(double f) const;
  [[nodiscard]] double thrust_of_command(double c) const;
  [[nodiscard]] const MotorGeometry& geometry() const { return geo_; }

 private:
  using Alloc = Eigen::Matrix<double, 4, static_cast<int>(cap::kMaxMotors)>;
  using Pinv = Eigen::Matrix<double, static_cast<int>(cap::kMaxMotors), 4>;
  using Col = Eigen::Matrix<double, static_cast<int>(cap::kMaxMotors), 1>;
  bool fits(const Col& u, double& lo, double& hi) const;

  MotorGeometry geo_{};
  Alloc b_ = Alloc::Zero();
  Pinv pinv_ = Pinv::Zero();
  bool configured_ = false;
};

}  // namespace irbl::control
