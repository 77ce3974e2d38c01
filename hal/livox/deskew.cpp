#include "irbl/hal/livox/deskew.hpp"

#include <cmath>

namespace irbl::hal::livox {

void GyroDeskew::on_imu(const ImuRecord& imu) {
  ring_[head_] = imu;
  head_ = (head_ + 1) % kRing;
  if (size_ < kRing) ++size_;
}

void GyroDeskew::deskew(hal::LidarFrame& frame) {
  if (size_ == 0) {
    ++frames_without_imu_;
    return;
  }
  double w[3] = {0, 0, 0};
  std::size_t n = 0;
  const std::int64_t t0 = frame.stamp_ns, t1 = frame.stamp_ns + window_ns_;
  for (std::size_t k = 0; k < size_; ++k) {
    const ImuRecord& r = ring_[k];
    if (r.t_ns < t0 || r.t_ns >= t1) continue;
    for (int a = 0; a < 3; ++a) w[a] += r.gyro[static_cast<std::size_t>(a)];
    ++n;
  }
  if (n == 0) {  // no record inside the window: the newest one
    const ImuRecord& r = ring_[(head_ + kRing - 1) % kRing];
    for (int a = 0; a < 3; ++a) w[a] = r.gyro[static_cast<std::size_t>(a)];
    n = 1;
  }
  for (double& c : w) c /= static_cast<double>(n);
  const double rate = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  if (rate < 1e-9) return;
  const double u[3] = {w[0] / rate, w[1] / rate, w[2] / rate};
  for (std::uint32_t i = 0; i < frame.count; ++i) {
    hal::LidarPoint& p = frame.points[i];
    // Rodrigues: rotate p by angle rate * dt about u.
    const double ang = rate * static_cast<double>(p.dt_ns) * 1e-9;
    const double c = std::cos(ang), s = std::sin(ang);
    const double px = p.x, py = p.y, pz = p.z;
    const double dot = u[0] * px + u[1] * py + u[2] * pz;
    const double cx = u[1] * pz - u[2] * py, cy = u[2] * px - u[0] * pz, cz = u[0] * py - u[1] * px;
    p.x = static_cast<float>(px * c + cx * s + u[0] * dot * (1 - c));
    p.y = static_cast<float>(py * c + cy * s + u[1] * dot * (1 - c));
    p.z = static_cast<float>(pz * c + cz * s + u[2] * dot * (1 - c));
  }
}

}  // namespace irbl::hal::livox
