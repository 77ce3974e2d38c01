#include "irbl/estimation/mahony_filter.hpp"

#include <algorithm>
#include <cmath>

namespace irbl::estimation {

Vec3 quaternion_log(const Eigen::Quaterniond& qin) {
  Eigen::Quaterniond q = qin.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

Eigen::Quaterniond quaternion_exp(const Vec3& r) {
  const double th = r.norm();
  if (th < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * r.x(), 0.5 * r.y(), 0.5 * r.z()).normalized();
  const Vec3 v = (std::sin(0.5 * th) / th) * r;
  return Eigen::Quaterniond(std::cos(0.5 * th), v.x(), v.y(), v.z());
}

EstimatorStatus MahonyFilter::configure(const MahonyConfig& cfg) {
  if (!(cfg.k_p >= 0.0) || !(cfg.k_i >= 0.0) || !(cfg.k_odom >= 0.0) || !(cfg.k_i_odom >= 0.0) ||
      !(cfg.gravity > 0.0) || !(cfg.accel_gate > 0.0) || !(cfg.max_bias > 0.0)) {
    return EstimatorStatus::kBadInput;
  }
  cfg_ = cfg;
  return EstimatorStatus::kOk;
}

void MahonyFilter::reset(const Eigen::Quaterniond& q0, const Vec3& bias0) {
  q_ = q0.normalized();
  bias_ = bias0;
  w_.setZero();
}

EstimatorStatus MahonyFilter::update_imu(const Vec3& gyro, const Vec3& accel, double dt) {
  if (!gyro.allFinite() || !accel.allFinite() || !(dt > 0.0) || !std::isfinite(dt)) return EstimatorStatus::kBadInput;
  EstimatorStatus status = EstimatorStatus::kOk;
  Vec3 correction = Vec3::Zero();
  const double an = accel.norm();
  const double weight = std::max(0.0, 1.0 - std::fabs(an - cfg_.gravity) / (cfg_.accel_gate * cfg_.gravity));
  if (weight > 0.0 && an > 1e-6) {
    const Vec3 v_est = q_.conjugate() * Vec3::UnitZ();  // expected specific-force direction
    const Vec3 e = (accel / an).cross(v_est);
    correction = weight * cfg_.k_p * e;
    bias_ -= weight * cfg_.k_i * e * dt;
  } else {
    status = EstimatorStatus::kAccelRejected;
  }
  bias_ = bias_.cwiseMax(-cfg_.max_bias).cwiseMin(cfg_.max_bias);
  w_ = gyro - bias_;
  q_ = (q_ * quaternion_exp((w_ + correction) * dt)).normalized();
  return status;
}

EstimatorStatus MahonyFilter::update_odometry(const Eigen::Quaterniond& q_odom, double dt_since_last) {
  if (!q_odom.coeffs().allFinite() || q_odom.coeffs().norm() < 1e-9 || !(dt_since_last > 0.0) ||
      !std::isfinite(dt_since_last)) {
    return EstimatorStatus::kBadInput;
  }
  const Vec3 e = quaternion_log(q_.conjugate() * q_odom.normalized());
  q_ = (q_ * quaternion_exp(std::min(1.0, cfg_.k_odom * dt_since_last) * e)).normalized();
  bias_ -= cfg_.k_i_odom * dt_since_last * e;
  bias_ = bias_.cwiseMax(-cfg_.max_bias).cwiseMin(cfg_.max_bias);
  return EstimatorStatus::kOk;
}

EstimatorStatus MahonyFilter::update_gyro(const Vec3& gyro, double dt) {
  if (!gyro.allFinite() || !(dt > 0.0) || !std::isfinite(dt)) return EstimatorStatus::kBadInput;
  w_ = gyro - bias_;
  q_ = (q_ * quaternion_exp(w_ * dt)).normalized();
  return EstimatorStatus::kOk;
}

EstimatorStatus MahonyFilter::follow_odometry(const Eigen::Quaterniond& q_odom, double dt_since_last) {
  if (!q_odom.coeffs().allFinite() || q_odom.coeffs().norm() < 1e-9 || !(dt_since_last > 0.0) ||
      !std::isfinite(dt_since_last)) {
    return EstimatorStatus::kBadInput;
  }
  const Eigen::Quaterniond q = q_odom.normalized();
  w_ = quaternion_log(q_.conjugate() * q) / dt_since_last;  // body-frame rate: q = q_ exp(w dt)
  q_ = q;
  return EstimatorStatus::kOk;
}

void MahonyFilter::coast(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) return;
  q_ = (q_ * quaternion_exp(w_ * dt)).normalized();
}

}  // namespace irbl::estimation
