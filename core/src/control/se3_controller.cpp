#include "irbl/control/se3_controller.hpp"

#include <algorithm>
#include <cmath>

namespace irbl::control {
namespace {
Vec3 vee(const Mat3& m) { return Vec3(m(2, 1), m(0, 2), m(1, 0)); }
bool finite(const Eigen::Quaterniond& q) { return q.coeffs().allFinite() && q.coeffs().norm() > 1e-9; }
}  // namespace

Se3Status Se3Controller::configure(const Se3Params& params) {
  if (!(params.mass > 0.0) || !(params.inertia.minCoeff() > 0.0) || !(params.max_tilt > 0.0) ||
      !(params.max_tilt < 1.5) || !(params.thrust_min >= 0.0) || !(params.thrust_max > params.thrust_min)) {
    return Se3Status::kBadInput;
  }
  prm_ = params;
  last_b1d_ = Vec3::UnitX();
  return Se3Status::kOk;
}

Se3Status Se3Controller::update(const Se3Reference& ref, const Se3State& st, Se3Output& out) {
  const Se3Gains& k = prm_.gains;
  const double m = prm_.mass;
  out.tilt_limited = false;
  out.thrust_limited = false;
  if (!ref.p.allFinite() || !ref.v.allFinite() || !ref.a.allFinite() || !ref.j.allFinite() ||
      !std::isfinite(ref.heading) || !std::isfinite(ref.heading_rate) || !st.p.allFinite() || !st.v.allFinite() ||
      !finite(st.q) || !st.w.allFinite()) {
    out.thrust = m * prm_.gravity;
    out.torque.setZero();
    out.e_r.setZero();
    return Se3Status::kBadInput;
  }
  const Mat3 r = st.q.normalized().toRotationMatrix();
  const Vec3 e3 = Vec3::UnitZ();
  Vec3 f = -k.k_p.cwiseProduct(st.p - ref.p) - k.k_v.cwiseProduct(st.v - ref.v) + m * (ref.a + prm_.gravity * e3);
  // Tilt limit (and a floor on the vertical part: never command thrust downwards).
  const double fz_min = 0.1 * m * prm_.gravity;
  if (f.z() < fz_min) {
    f.z() = fz_min;
    out.tilt_limited = true;
  }
  const double fxy = f.head<2>().norm();
  const double fxy_max = f.z() * std::tan(prm_.max_tilt);
  if (fxy > fxy_max) {
    f.head<2>() *= fxy_max / fxy;
    out.tilt_limited = true;
  }
  const double fn = f.norm();
  const Vec3 b3d = f / fn;
  double thrust = f.dot(r * e3);
  if (thrust < prm_.thrust_min || thrust > prm_.thrust_max) {
    thrust = std::clamp(thrust, prm_.thrust_min, prm_.thrust_max);
    out.thrust_limited = true;
  }
  const Vec3 b1c(std::cos(ref.heading), std::sin(ref.heading), 0.0);
  Vec3 b2d = b3d.cross(b1c);
  if (b2d.norm() < 1e-6) {
    b2d = b3d.cross(last_b1d_);  // heading undefined at 90 deg tilt: keep the last one
  }
  b2d.normalize();
  const Vec3 b1d = b2d.cross(b3d);
  last_b1d_ = b1d;
  Mat3 rd;
  rd.col(0) = b1d;
  rd.col(1) = b2d;
  rd.col(2) = b3d;
  // Feed-forward body rates of the desired attitude from the reference jerk.
  const Vec3 h = (m / fn) * (ref.j - b3d.dot(ref.j) * b3d);
  const Vec3 w_d(-h.dot(b2d), h.dot(b1d), ref.heading_rate * e3.dot(b3d));
  const Vec3 e_r = 0.5 * vee(rd.transpose() * r - r.transpose() * rd);
  const Vec3 e_w = st.w - r.transpose() * rd * w_d;
  const Vec3 jw = prm_.inertia.cwiseProduct(st.w);
  out.torque = -k.k_r.cwiseProduct(e_r) - k.k_w.cwiseProduct(e_w) + st.w.cross(jw);
  out.thrust = thrust;
  out.e_r = e_r;
  out.q_desired = Eigen::Quaterniond(rd);
  return (out.tilt_limited || out.thrust_limited) ? Se3Status::kLimited : Se3Status::kOk;
}

}  // namespace irbl::control
