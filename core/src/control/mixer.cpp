#include "irbl/control/mixer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace irbl::control {

MixerStatus Mixer::configure(const MotorGeometry& geometry) {
  configured_ = false;
  if (geometry.count < 4 || geometry.count > cap::kMaxMotors || !(geometry.thrust_max > 0.0) ||
      !(geometry.thrust_min >= 0.0) || !(geometry.thrust_min < geometry.thrust_max) ||
      !std::isfinite(geometry.torque_coefficient)) {
    return MixerStatus::kBadConfig;
  }
  geo_ = geometry;
  b_.setZero();
  for (std::size_t i = 0; i < geo_.count; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    const MotorPosition& m = geo_.motor[i];
    b_(0, c) = 1.0;
    b_(1, c) = m.y;
    b_(2, c) = -m.x;
    b_(3, c) = m.spin * geo_.torque_coefficient;
  }
  const Eigen::Matrix4d bbt = b_ * b_.transpose();
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(bbt);
  if (lu.rank() < 4) return MixerStatus::kBadConfig;
  pinv_ = b_.transpose() * lu.inverse();
  // The collective direction must raise every motor (else "shift the thrust" cannot fit).
  for (std::size_t i = 0; i < geo_.count; ++i)
    if (!(pinv_(static_cast<Eigen::Index>(i), 0) > 0.0)) return MixerStatus::kBadConfig;
  configured_ = true;
  return MixerStatus::kOk;
}

// Interval [lo, hi] of collective thrust T such that f_min <= u_i + T t_i <= f_max for all motors.
bool Mixer::fits(const Col& u, double& lo, double& hi) const {
  lo = -1e300;
  hi = 1e300;
  for (std::size_t i = 0; i < geo_.count; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    const double t = pinv_(r, 0);
    lo = std::max(lo, (geo_.thrust_min - u[r]) / t);
    hi = std::min(hi, (geo_.thrust_max - u[r]) / t);
  }
  return lo <= hi;
}

MixerStatus Mixer::mix(double thrust, const Vec3& torque, MixerOutput& out) const {
  out.count = geo_.count;
  out.roll_pitch_scale = 1.0;
  out.yaw_scale = 1.0;
  out.thrust_limited = false;
  if (!configured_) {
    out.thrust.fill(0.0);
    out.command.fill(0.0);
    out.raw.fill(0);
    out.achieved_thrust = 0.0;
    out.achieved_torque.setZero();
    return MixerStatus::kBadConfig;
  }
  MixerStatus status = MixerStatus::kOk;
  Col f;
  if (!std::isfinite(thrust) || !torque.allFinite()) {
    f.setConstant(geo_.thrust_min);
    status = MixerStatus::kBadInput;
  } else {
    const Col f_rp = pinv_.col(1) * torque.x() + pinv_.col(2) * torque.y();
    const Col f_yaw = pinv_.col(3) * torque.z();
    double lo = 0.0, hi = 0.0;
    // 1. roll/pitch: largest scale in [0, 1] that fits (fits(0) always holds: f_min < f_max).
    double alpha = 1.0;
    if (!fits(f_rp, lo, hi)) {
      double a0 = 0.0, a1 = 1.0;
      for (int it = 0; it < 40; ++it) {
        const double am = 0.5 * (a0 + a1);
        if (fits(Col(am * f_rp), lo, hi)) a0 = am; else a1 = am;
      }
      alpha = a0;
      status = MixerStatus::kSaturated;
    }
    const Col u_rp = alpha * f_rp;
    // 2. yaw.
    double beta = 1.0;
    if (!fits(Col(u_rp + f_yaw), lo, hi)) {
      double b0 = 0.0, b1 = 1.0;
      for (int it = 0; it < 40; ++it) {
        const double bm = 0.5 * (b0 + b1);
        if (fits(Col(u_rp + bm * f_yaw), lo, hi)) b0 = bm; else b1 = bm;
      }
      beta = b0;
      status = MixerStatus::kSaturated;
    }
    const Col u = u_rp + beta * f_yaw;
    // 3. collective thrust into the interval that fits.
    (void)fits(u, lo, hi);
    const double t_eff = std::clamp(thrust, lo, hi);
    if (t_eff != thrust) {
      out.thrust_limited = true;
      status = MixerStatus::kSaturated;
    }
    f = u + t_eff * pinv_.col(0);
    out.roll_pitch_scale = alpha;
    out.yaw_scale = beta;
  }
  out.thrust.fill(0.0);
  out.command.fill(0.0);
  out.raw.fill(0);
  for (std::size_t i = 0; i < geo_.count; ++i) {
    const double fi = std::clamp(f[static_cast<Eigen::Index>(i)], geo_.thrust_min, geo_.thrust_max);
    out.thrust[i] = fi;
    out.command[i] = command_of_thrust(fi);
    out.raw[i] = static_cast<std::int32_t>(std::lround(out.command[i] * static_cast<double>(kRawCommandMax)));
  }
  unmix(out.thrust, out.achieved_thrust, out.achieved_torque);
  return status;
}

void Mixer::unmix(const std::array<double, cap::kMaxMotors>& thrust, double& total, Vec3& torque) const {
  Eigen::Vector4d w = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < geo_.count; ++i) w += b_.col(static_cast<Eigen::Index>(i)) * thrust[i];
  total = w[0];
  torque = w.tail<3>();
}

double Mixer::command_of_thrust(double f) const {
  if (!(f > 0.0)) return 0.0;
  return std::clamp(std::sqrt(f / geo_.thrust_max), 0.0, 1.0);
}

double Mixer::thrust_of_command(double c) const {
  const double cc = std::isfinite(c) ? std::clamp(c, 0.0, 1.0) : 0.0;
  return geo_.thrust_max * cc * cc;
}

}  // namespace irbl::control
