#pragma once
// Attitude estimator: Mahony complementary filter on SO(3) (Mahony, Hamel, Pflimlin, IEEE TAC
// 2008, "explicit complementary filter") with gyro-bias estimation, fused with the odometry's
// attitude when it arrives. Runs at the IMU rate (200-400 Hz).
//   IMU step:  e_a = a_meas/|a_meas| x R^T e3            (gravity direction error, body)
//              w   = gyro - b + k_p e_a + (odometry term), b' = -k_i e_a
//              q  <- q (x) Exp(w dt)
//   Odometry:  e_o = Log(q^-1 (x) q_odom)  (rotation vector, body) applied over the interval since
//              the previous odometry sample: q <- q (x) Exp(min(1, k_o dt_o) e_o), b <- b - k_io dt_o e_o.
// The accelerometer measures the specific force, which equals gravity only when not
// accelerating: its gain is scaled down when | |a| - g | grows (accel_gate), and in flight the
// odometry term carries yaw and the bias about the thrust axis.
#include <cstdint>

#include <Eigen/Geometry>

#include "irbl/geometry/types.hpp"

namespace irbl::estimation {

struct MahonyConfig {
  double k_p = 1.0;            ///< accel proportional gain (rad/s per unit error)
  double k_i = 0.05;           ///< accel bias gain
  double k_odom = 2.0;         ///< odometry attitude gain (1/s)
  double k_i_odom = 0.2;       ///< odometry bias gain (1/s^2)
  double gravity = 9.81;
  double accel_gate = 0.3;     ///< accel weight = max(0, 1 - | |a| - g | / (accel_gate g))
  double max_bias = 0.2;       ///< rad/s: bias estimate clamp
};

enum class EstimatorStatus : std::uint8_t {
  kOk = 0,
  kAccelRejected,  ///< accel far from 1 g (or ~0): gyro-only step
  kBadInput,       ///< NaN/inf or dt <= 0: sample ignored, state unchanged
};

class MahonyFilter {
 public:
  [[nodiscard]] EstimatorStatus configure(const MahonyConfig& cfg);
  void reset(const Eigen::Quaterniond& q0, const Vec3& bias0 = Vec3::Zero());
  [[nodiscard]] EstimatorStatus update_imu(const Vec3& gyro, const Vec3& accel, double dt);
  /// Odometry attitude (body to world); dt_since_last: its sample interval (s).
  [[nodiscard]] EstimatorStatus update_odometry(const Eigen::Quaterniond& q_odom, double dt_since_last);
  /// Gyro only, bias kept: without the odometry's attitude a multirotor's accelerometer reads the
  /// thrust axis, not gravity, and its correction would level the estimate instead of the vehicle.
  [[nodiscard]] EstimatorStatus update_gyro(const Vec3& gyro, double dt);
  /// Without the IMU (a failsafe landing): the attitude is the odometry's and the body rate its
  /// finite difference over dt_since_last; the bias estimate is kept for the IMU's return.
  [[nodiscard]] EstimatorStatus follow_odometry(const Eigen::Quaterniond& q_odom, double dt_since_last);
  /// Without the IMU and without a new odometry sample: the attitude moves on at the last rate.
  void coast(double dt);
  [[nodiscard]] const Eigen::Quaterniond& attitude() const { return q_; }
  [[nodiscard]] const Vec3& gyro_bias() const { return bias_; }
  /// Bias-corrected body rate of the last IMU sample (or the odometry's, see follow_odometry).
  [[nodiscard]] const Vec3& angular_velocity() const { return w_; }

 private:
  MahonyConfig cfg_{};
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Vec3 bias_ = Vec3::Zero();
  Vec3 w_ = Vec3::Zero();
};

/// Rotation vector of a unit quaternion (shortest: w >= 0).
Vec3 quaternion_log(const Eigen::Quaterniond& q);
/// Unit quaternion of a rotation vector.
Eigen::Quaterniond quaternion_exp(const Vec3& r);

}  // namespace irbl::estimation
