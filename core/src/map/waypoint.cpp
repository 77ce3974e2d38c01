#include "irbl/map/waypoint.hpp"

#include <algorithm>

namespace irbl::map {

WaypointResult waypoint_on_path(std::span<const Vec3> path, const Vec3& robot, const WaypointConfig& cfg) {
  WaypointResult r;
  if (!all_finite(robot) || !std::isfinite(cfg.lookahead) || !(cfg.lookahead >= 0.0) || !std::isfinite(cfg.r_s) ||
      !(cfg.r_s > 0.0) || !std::isfinite(cfg.clamp_step) || !(cfg.clamp_step > 0.0)) {
    if (all_finite(robot)) r.wp = robot;
    return r;
  }
  for (const Vec3& v : path) {
    if (!all_finite(v)) {
      r.wp = robot;
      return r;
    }
  }
  if (path.empty()) {
    r.status = WaypointStatus::kEmptyPath;
    r.wp = robot;
    return r;
  }
  r.status = WaypointStatus::kOk;
  const PathProjection proj = project_on_path(path, robot);
  if (proj.distance > cfg.r_s) {
    r.wp = robot + (proj.point - robot) * (cfg.r_s / proj.distance);
    r.arc = proj.arc;
    r.limited_by_r_s = true;
    return r;
  }
  const double total = path_length(path);
  double s_c = std::min(proj.arc + cfg.lookahead, total);
  if (cfg.corner_lookahead > 0.0 && std::isfinite(cfg.corner_lookahead)) {
    double a = 0.0;
    for (std::size_t i = 0; i + 2 < path.size(); ++i) {  // interior vertices path[1..n-2]
      a += (path[i + 1] - path[i]).norm();
      if (a > proj.arc + cfg.corner_lookahead) {
        s_c = std::min(s_c, a);
        break;
      }
    }
  }
  // Walk the path from the projection to the candidate: wp is the candidate unless the path
  // leaves the ball of radius r_s before it; then the first exit point (the path from the
  // projection to wp stays inside the sensing ball).
  std::size_t seg = 0;
  (void)point_at_arc(path, proj.arc, &seg);
  double arc = 0.0;
  for (std::size_t i = 0; i < seg; ++i) arc += (path[i + 1] - path[i]).norm();
  const double r2 = cfg.r_s * cfg.r_s;
  for (std::size_t i = seg; i + 1 < path.size(); ++i) {
    const Vec3 a = path[i];
    const Vec3 d = path[i + 1] - a;
    const double len = d.norm();
    const double t0 = len > 0.0 ? std::clamp((proj.arc - arc) / len, 0.0, 1.0) : 0.0;
    // Largest t in [t0, 1] with |a + t d - robot| <= r_s, i.e. the exit root of the quadratic.
    const Vec3 f = a - robot;
    const double qa = d.squaredNorm();
    const double qb = 2.0 * f.dot(d);
    const double qc = f.squaredNorm() - r2;
    if (qa > 0.0) {
      const double disc = std::max(qb * qb - 4.0 * qa * qc, 0.0);
      const double t_exit = (-qb + std::sqrt(disc)) / (2.0 * qa);
      const double s_exit = arc + std::max(t_exit, t0) * len;
      if (t_exit < 1.0 && s_exit < s_c) {
        r.wp = point_at_arc(path, s_exit);
        r.arc = s_exit;
        r.limited_by_r_s = true;
        return r;
      }
    }
    arc += len;
    if (arc >= s_c) break;
  }
  r.wp = point_at_arc(path, s_c);
  r.arc = s_c;
  return r;
}

}  // namespace irbl::map
