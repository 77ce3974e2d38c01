#include "irbl/models/lidar_sim.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace irbl::models {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
// R2 sequence constants: g is the plastic number (real root of x^3 = x + 1).
constexpr double kPlastic = 1.32471795724474602596;
constexpr double kA1 = 1.0 / kPlastic;
constexpr double kA2 = 1.0 / (kPlastic * kPlastic);

inline double frac(double x) { return x - std::floor(x); }

// A sphere seen from the frame's origin o: oc = o - c and cc = |oc|^2 - r^2 do not depend on the ray.
struct SphereFromOrigin {
  Vec3 oc;
  double cc;
};
inline SphereFromOrigin sphere_from(const Vec3& o, const Vec3& c, double r) {
  const Vec3 oc = o - c;
  return {oc, oc.squaredNorm() - r * r};
}

// Nearest t in (t_min, t_max] where the unit ray o + t d enters the sphere; kNoHit otherwise.
inline double ray_sphere(const SphereFromOrigin& sp, const Vec3& d, double t_min, double t_max) {
  const Vec3& oc = sp.oc;
  const double b = oc.dot(d);
  const double cc = sp.cc;
  const double disc = b * b - cc;
  if (disc < 0.0) return kNoHit;
  const double s = std::sqrt(disc);
  double t = -b - s;
  if (!(t > t_min)) t = -b + s;
  return (t > t_min && t <= t_max) ? t : kNoHit;
}
}  // namespace

LidarSim::LidarSim(const LidarConfig& cfg) : cfg_(cfg), rng_(cfg.seed) {
  const double rate = cfg_.frame_rate_hz > 0.0 ? cfg_.frame_rate_hz : 10.0;
  const double want = std::max(0.0, std::round(cfg_.points_per_second / rate));
  truncated_ = want > static_cast<double>(cap::kMaxScanPoints);
  rays_per_frame_ = static_cast<std::size_t>(std::min(want, static_cast<double>(cap::kMaxScanPoints)));
  mount_q_ = Eigen::AngleAxisd(cfg_.mount_yaw_rad, Vec3::UnitZ()) *
             Eigen::AngleAxisd(cfg_.mount_pitch_rad, Vec3::UnitY()) *
             Eigen::AngleAxisd(cfg_.mount_roll_rad, Vec3::UnitX());
  az_span_ = std::clamp(cfg_.h_fov_deg, 0.0, 360.0) * kDeg;
  az0_ = -0.5 * az_span_;
  s0_ = std::sin(cfg_.v_min_deg * kDeg);
  s_span_ = std::sin(cfg_.v_max_deg * kDeg) - s0_;
  SimRng table_rng(cfg_.seed ^ 0x5DEECE66DULL);
  for (double& x : normals_) x = table_rng.normal();
}

std::int64_t LidarSim::frame_period_ns() const {
  const double rate = cfg_.frame_rate_hz > 0.0 ? cfg_.frame_rate_hz : 10.0;
  return static_cast<std::int64_t>(std::llround(1e9 / rate));
}

Vec3 LidarSim::pattern_direction(std::uint64_t n) const {
  const double nd = static_cast<double>(n);
  const double u = frac(0.5 + kA1 * nd);
  const double v = frac(0.5 + kA2 * nd);
  const double az = az0_ + az_span_ * u;
  const double s = s0_ + s_span_ * v;  // sin(elevation)
  const double c = std::sqrt(std::max(0.0, 1.0 - s * s));
  return Vec3(c * std::cos(az), c * std::sin(az), s);
}

void LidarSim::sensor_pose(const Vec3& body_position, const Eigen::Quaterniond& body_orientation, Vec3* position,
                           Eigen::Quaterniond* orientation) const {
  *position = body_position + body_orientation * cfg_.mount_offset;
  *orientation = (body_orientation * mount_q_).normalized();
}

LidarStatus LidarSim::scan(const World& world, const Vec3& body_position, const Eigen::Quaterniond& body_orientation,
                           std::span<const RobotMarker> others, std::int64_t t_ns, LidarScan* out) {
  if (out == nullptr) return LidarStatus::kBadInput;
  out->size = 0;
  out->emitted = 0;
  out->t_start_ns = t_ns;
  if (!body_position.allFinite() || !body_orientation.coeffs().allFinite()) return LidarStatus::kBadInput;
  Vec3 o;
  Eigen::Quaterniond q;
  sensor_pose(body_position, body_orientation, &o, &q);
  out->sensor_position = o;
  out->sensor_orientation = q;
  const Mat3 R = q.toRotationMatrix();
  const double dt_ns = cfg_.points_per_second > 0.0 ? 1e9 / cfg_.points_per_second : 0.0;
  const bool noisy = !cfg_.perfect;
  // The other robots' spheres from this frame's origin, once per frame instead of once per ray.
  std::array<SphereFromOrigin, kMaxOtherRobots> spheres;
  const std::size_t n_others = std::min(others.size(), kMaxOtherRobots);
  for (std::size_t j = 0; j < n_others; ++j) spheres[j] = sphere_from(o, others[j].centre, others[j].radius);
  fan_.build(world, o, cfg_.max_range);

  for (std::size_t k = 0; k < rays_per_frame_; ++k) {
    const Vec3 ds = pattern_direction(n_++);
    const Vec3 dw = R * ds;
    ++out->emitted;
    RayHit hit = fan_.raycast(world, dw, cfg_.max_range, 0.0);
    std::int32_t source = hit.obstacle;
    for (std::size_t j = 0; j < others.size(); ++j) {
      const SphereFromOrigin sp = j < n_others ? spheres[j] : sphere_from(o, others[j].centre, others[j].radius);
      const double t = ray_sphere(sp, dw, 0.0, std::min(hit.t, cfg_.max_range));
      if (t < hit.t) {
        hit.t = t;
        hit.reflectivity = others[j].reflectivity;
        source = kSourceRobot0 - static_cast<std::int32_t>(j);
      }
    }
    if (!hit.hit() || hit.t < cfg_.min_range) continue;
    double range = hit.t;
    double refl = hit.reflectivity;
    if (noisy) {
      if (cfg_.dropout_prob > 0.0 && rng_.uniform() < cfg_.dropout_prob) continue;
      // Normals from a table drawn at construction: Box-Muller per ray costs as much as the ray.
      const std::uint64_t r = rng_.next_u64();
      range = std::max(0.0, range + cfg_.range_noise_sigma * normals_[r & (kNormalTable - 1)]);
      refl = std::clamp(refl + cfg_.reflectivity_noise * normals_[(r >> 32) & (kNormalTable - 1)], 0.0, 255.0);
    }
    const std::size_t i = out->size++;
    const std::int64_t ts = t_ns + static_cast<std::int64_t>(std::llround(static_cast<double>(k) * dt_ns));
    out->world[i] = {o + range * dw, refl, ts};
    out->sensor[i] = {range * ds, refl, ts};
    out->source[i] = source;
  }
  return truncated_ ? LidarStatus::kTruncated : LidarStatus::kOk;
}

void to_hal_frame(const LidarScan& scan, hal::LidarFrame* out) {
  out->stamp_ns = scan.t_start_ns;
  out->count = static_cast<std::uint32_t>(scan.size);
  out->dropped = 0;
  for (std::size_t i = 0; i < scan.size; ++i) {
    const estimation::ScanPoint& s = scan.sensor[i];
    hal::LidarPoint& p = out->points[i];
    p.x = static_cast<float>(s.p.x());
    p.y = static_cast<float>(s.p.y());
    p.z = static_cast<float>(s.p.z());
    p.reflectivity = static_cast<std::uint8_t>(std::clamp(std::lround(s.reflectivity), 0L, 255L));
    p.tag = 0;
    p.dt_ns = static_cast<std::int32_t>(s.t_ns - scan.t_start_ns);
  }
}

}  // namespace irbl::models
