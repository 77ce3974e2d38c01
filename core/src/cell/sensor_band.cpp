#include "irbl/cell/sensor_band.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace irbl::cell {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kAzimuthSteps = 360;     // 1 deg
constexpr int kElevationSteps = 720;   // 0.25 deg over [-90, 90]
}  // namespace

bool SensorBand::valid() const {
  return std::isfinite(elevation_min_deg) && std::isfinite(elevation_max_deg) && elevation_min_deg >= -90.0 &&
         elevation_max_deg <= 90.0 && elevation_min_deg < elevation_max_deg;
}

bool SensorBand::sees(const Vec3& from, const Vec3& to) const {
  if (unlimited()) return true;
  const Vec3 r = to - from;
  const double horizontal = r.head<2>().norm();
  if (horizontal == 0.0 && r.z() == 0.0) return true;
  const double elevation_deg = std::atan2(r.z(), horizontal) * (180.0 / std::numbers::pi);
  return elevation_deg >= elevation_min_deg && elevation_deg <= elevation_max_deg;
}

SensorBand SensorBand::from_mount(const Eigen::Quaterniond& mount, double v_min_deg, double v_max_deg) {
  SensorBand out{0.0, 0.0};
  if (!mount.coeffs().allFinite() || !std::isfinite(v_min_deg) || !std::isfinite(v_max_deg) || v_min_deg >= v_max_deg) {
    return out;
  }
  const Mat3 body_to_sensor = mount.normalized().toRotationMatrix().transpose();
  const double s_lo = std::sin(std::max(v_min_deg, -90.0) * kDeg);
  const double s_hi = std::sin(std::min(v_max_deg, 90.0) * kDeg);
  // covered[e]: elevation sample e is inside the sensor window at every azimuth.
  std::array<bool, kElevationSteps + 1> covered{};
  for (int e = 0; e <= kElevationSteps; ++e) {
    const double el = (-90.0 + 180.0 * e / kElevationSteps) * kDeg;
    bool all = true;
    for (int a = 0; a < kAzimuthSteps && all; ++a) {
      const double az = 2.0 * std::numbers::pi * a / kAzimuthSteps;
      const Vec3 d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const double sz = (body_to_sensor * d).z();
      all = sz >= s_lo && sz <= s_hi;
    }
    covered[static_cast<std::size_t>(e)] = all;
  }
  // The longest run of covered samples. Its end samples are covered, so the band never reaches past
  // the true edge (which lies between them and the next, uncovered, sample).
  int best_lo = 0, best_len = 0;
  for (int e = 0; e <= kElevationSteps;) {
    if (!covered[static_cast<std::size_t>(e)]) {
      ++e;
      continue;
    }
    int f = e;
    while (f + 1 <= kElevationSteps && covered[static_cast<std::size_t>(f + 1)]) ++f;
    if (f - e + 1 > best_len) {
      best_lo = e;
      best_len = f - e + 1;
    }
    e = f + 1;
  }
  if (best_len < 2) return out;
  out.elevation_min_deg = -90.0 + 180.0 * best_lo / kElevationSteps;
  out.elevation_max_deg = -90.0 + 180.0 * (best_lo + best_len - 1) / kElevationSteps;
  return out;
}

}  // namespace irbl::cell
