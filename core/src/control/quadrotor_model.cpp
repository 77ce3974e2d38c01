#include "irbl/control/quadrotor_model.hpp"

#include <algorithm>
#include <cmath>

namespace irbl::control {

ModelStatus QuadrotorModel::configure(const QuadrotorParams& params) {
  configured_ = false;
  const MotorGeometry& g = params.geometry;
  if (!(params.mass > 0.0) || !(params.inertia.minCoeff() > 0.0) || !(params.motor_time_constant > 0.0) ||
      !(params.max_step > 0.0) || params.max_step > 0.002 || g.count == 0 || g.count > cap::kMaxMotors ||
      !(g.thrust_max > 0.0) || !params.drag.allFinite()) {
    return ModelStatus::kBadConfig;
  }
  prm_ = params;
  x_ = QuadrotorState{};
  cmd_.fill(0.0);
  t_ = 0.0;
  configured_ = true;
  return ModelStatus::kOk;
}

void QuadrotorModel::reset(const QuadrotorState& state) {
  x_ = state;
  x_.q.normalize();
  t_ = 0.0;
}

double QuadrotorModel::hover_command() const {
  const double n = static_cast<double>(prm_.geometry.count);
  return std::sqrt(prm_.mass * prm_.gravity / (n * prm_.geometry.thrust_max));
}

QuadrotorModel::Deriv QuadrotorModel::derivative(const QuadrotorState& x) const {
  const MotorGeometry& g = prm_.geometry;
  Deriv d{};
  double thrust = 0.0;
  Vec3 torque = Vec3::Zero();
  for (std::size_t i = 0; i < g.count; ++i) {
    const double s = x.rotor[i];
    const double f = g.thrust_max * s * s;
    thrust += f;
    // r x F with r = (x_i, y_i, 0), F = (0, 0, f), plus the rotor reaction torque
    torque += Vec3(g.motor[i].y * f, -g.motor[i].x * f, g.motor[i].spin * g.torque_coefficient * f);
    d.drotor[i] = (cmd_[i] - s) / prm_.motor_time_constant;
  }
  const Eigen::Quaterniond q = x.q.normalized();
  const Mat3 r = q.toRotationMatrix();
  const Vec3 v_body = r.transpose() * x.v;
  const Vec3 f_body = Vec3(0.0, 0.0, thrust) - prm_.drag.cwiseProduct(v_body);
  d.dp = x.v;
  d.dv = r * f_body / prm_.mass - Vec3(0.0, 0.0, prm_.gravity);
  // q' = 1/2 q (x) (0, w)
  const Eigen::Quaterniond wq(0.0, x.w.x(), x.w.y(), x.w.z());
  const Eigen::Quaterniond qd = q * wq;
  d.dq = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
  const Vec3 jw = prm_.inertia.cwiseProduct(x.w);
  d.dw = (torque - x.w.cross(jw)).cwiseQuotient(prm_.inertia);
  return d;
}

QuadrotorState QuadrotorModel::add(const QuadrotorState& x, const Deriv& d, double h, std::size_t n) {
  QuadrotorState y = x;
  y.p += h * d.dp;
  y.v += h * d.dv;
  y.q = Eigen::Quaterniond(x.q.w() + h * d.dq[0], x.q.x() + h * d.dq[1], x.q.y() + h * d.dq[2], x.q.z() + h * d.dq[3]);
  y.w += h * d.dw;
  for (std::size_t i = 0; i < n; ++i) y.rotor[i] += h * d.drotor[i];
  return y;
}

ModelStatus QuadrotorModel::step(double dt, std::span<const double> motor_commands) {
  if (!configured_) return ModelStatus::kBadConfig;
  ModelStatus status = ModelStatus::kOk;
  const std::size_t n = prm_.geometry.count;
  for (std::size_t i = 0; i < n; ++i) {
    double c = i < motor_commands.size() ? motor_commands[i] : 0.0;
    if (!std::isfinite(c)) {
      c = 0.0;
      status = ModelStatus::kBadInput;
    }
    cmd_[i] = std::clamp(c, 0.0, 1.0);
  }
  if (!(dt > 0.0) || !std::isfinite(dt)) return ModelStatus::kBadInput;
  const int sub = std::max(1, static_cast<int>(std::ceil(dt / prm_.max_step - 1e-9)));
  const double h = dt / static_cast<double>(sub);
  for (int s = 0; s < sub; ++s) {
    const Deriv k1 = derivative(x_);
    const Deriv k2 = derivative(add(x_, k1, 0.5 * h, n));
    const Deriv k3 = derivative(add(x_, k2, 0.5 * h, n));
    const Deriv k4 = derivative(add(x_, k3, h, n));
    Deriv sum{};
    sum.dp = k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp;
    sum.dv = k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv;
    sum.dq = k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq;
    sum.dw = k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw;
    for (std::size_t i = 0; i < n; ++i)
      sum.drotor[i] = k1.drotor[i] + 2.0 * k2.drotor[i] + 2.0 * k3.drotor[i] + k4.drotor[i];
    x_ = add(x_, sum, h / 6.0, n);
    x_.q.normalize();
    t_ += h;
  }
  return status;
}

ImuSample QuadrotorModel::imu() const {
  const Deriv d = derivative(x_);
  ImuSample s;
  s.gyro = x_.w;
  s.accel = x_.q.normalized().toRotationMatrix().transpose() * (d.dv + Vec3(0.0, 0.0, prm_.gravity));
  return s;
}

}  // namespace irbl::control
