#include "irbl/cell/field_of_view.hpp"

#include <algorithm>

namespace irbl::cell {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}

SensorBand elevation_window(const FieldOfView& fov, const SensorBand& band) {
  if (fov.planar()) return SensorBand{};
  const bool preset_unlimited = !(fov.fz_deg < 360.0);
  SensorBand w{preset_unlimited ? -90.0 : std::clamp(fov.fa_deg - 0.5 * fov.fz_deg, -90.0, 90.0),
               preset_unlimited ? 90.0 : std::clamp(fov.fa_deg + 0.5 * fov.fz_deg, -90.0, 90.0)};
  if (!band.unlimited()) {
    // W = B ∩ FoV ∩ band: both bands on the same (world) elevation. Disjoint bands leave only p.
    w.elevation_min_deg = std::max(w.elevation_min_deg, std::clamp(band.elevation_min_deg, -90.0, 90.0));
    w.elevation_max_deg = std::min(w.elevation_max_deg, std::clamp(band.elevation_max_deg, -90.0, 90.0));
  }
  return w;
}

FovFrame::FovFrame(const Vec3& origin, const Vec3& heading, const FieldOfView& fov, const SensorBand& band)
    : origin_(origin) {
  const Vec3 horizontal(heading.x(), heading.y(), 0.0);
  const double len = horizontal.norm();
  x_ = (len > 1e-9 && std::isfinite(len)) ? Vec3(horizontal / len) : Vec3(Vec3::UnitX());
  y_ = Vec3(-x_.y(), x_.x(), 0.0);  // z × x with z = +z
  azimuth_unlimited_ = !(fov.fx_deg < 360.0);
  cos_half_azimuth_ = std::cos(0.5 * std::clamp(fov.fx_deg, 0.0, 360.0) * kDegToRad);
  const SensorBand w = elevation_window(fov, band);
  elevation_unlimited_ = w.unlimited();
  sin_elevation_lo_ = std::sin(w.elevation_min_deg * kDegToRad);
  sin_elevation_hi_ = std::sin(w.elevation_max_deg * kDegToRad);
}

bool FovFrame::contains(const Vec3& q) const {
  const Vec3 v = q - origin_;
  const double bx = v.dot(x_);
  const double by = v.dot(y_);
  const double bz = v.z();
  const double horizontal = std::sqrt(bx * bx + by * by);
  const double len = std::sqrt(horizontal * horizontal + bz * bz);
  if (len < 1e-12) return true;  // the robot's own position is in W (sec. III, step i)
  // |azimuth| <= f_x/2  <=>  cos(azimuth) >= cos(f_x/2), cos being monotone on [0, pi].
  if (!azimuth_unlimited_ && horizontal > 1e-12 && bx < horizontal * cos_half_azimuth_) return false;
  if (elevation_unlimited_) return true;
  // elevation in [lo, hi]  <=>  sin(elevation) in [sin lo, sin hi] on [-90, 90] deg.
  const double s = bz / len;
  return s >= sin_elevation_lo_ - 1e-12 && s <= sin_elevation_hi_ + 1e-12;
}

}  // namespace irbl::cell
