#include "irbl/cell/projection.hpp"

#include <limits>

namespace irbl::cell {

ProjectionResult project_to_visible(std::span<const Vec3> samples, const Vec3& c_b, const FovFrame& fov,
                                    std::uint32_t refine_iterations) {
  ProjectionResult out;
  if (samples.empty()) return out;
  if (fov.contains(c_b)) {
    out.point = c_b;
    out.found = true;
    out.centroid_visible = true;
    return out;
  }
  double best = std::numeric_limits<double>::infinity();
  const double cx = c_b.x();
  const double cy = c_b.y();
  const double cz = c_b.z();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double* q = samples[i].data();
    const double d2 = (q[0] - cx) * (q[0] - cx) + (q[1] - cy) * (q[1] - cy) + (q[2] - cz) * (q[2] - cz);
    if (d2 < best && fov.contains(samples[i])) {  // FoV test only for improving candidates
      best = d2;
      out.nearest_sample = i;
      out.found = true;
    }
  }
  if (!out.found) return out;
  const Vec3 y0 = samples[out.nearest_sample];
  double t_in = 0.0;   // visible
  double t_out = 1.0;  // c_B: not visible
  for (std::uint32_t it = 0; it < refine_iterations; ++it) {
    const double t = 0.5 * (t_in + t_out);
    if (fov.contains(y0 + t * (c_b - y0))) {
      t_in = t;
    } else {
      t_out = t;
    }
  }
  out.point = y0 + t_in * (c_b - y0);
  return out;
}

}  // namespace irbl::cell
