#include "pipeline_view.hpp"

#include <cmath>

#include "irbl/cell/field_of_view.hpp"

namespace irbl::rosapp {

RobotView view_of(const pipeline::RobotPipeline& pipe, const pipeline::PoseEstimate& pose, std::size_t robot,
                  std::int64_t stamp_ns, std::size_t max_w_points) {
  RobotView v;
  v.robot = robot;
  v.stamp_ns = stamp_ns;
  v.p = pose.p;
  v.q = pose.q;
  const cell::CellOutput& out = pipe.last_cell_output();
  v.cell_valid = out.diag.sample_count > 0 && !cell::is_failure(out.diag.status);
  if (v.cell_valid) {
    const Vec3 x = pose.q * Vec3::UnitX();
    const double yaw = std::atan2(x.y(), x.x());  // heading as the pipeline gives it to the cell
    const cell::FovFrame fov(pose.p, Vec3(std::cos(yaw), std::sin(yaw), 0.0), pipe.config().cell.effective_fov());
    for (const Vec3& q : pipe.cell().samples()) {
      if (fov.contains(q)) v.w_samples.push_back(q);
    }
    if (v.w_samples.size() > max_w_points) {  // fixed stride for display
      const std::size_t stride = (v.w_samples.size() + max_w_points - 1) / max_w_points;
      std::size_t k = 0;
      for (std::size_t i = 0; i < v.w_samples.size(); i += stride) v.w_samples[k++] = v.w_samples[i];
      v.w_samples.resize(k);
    }
    v.c_b = out.c_b;
    v.proj_w = out.proj_w;
  }
  v.waypoint = pipe.last_waypoint();
  v.goal = pipe.config().goal;
  for (const Vec3& q : pipe.current_path()) v.path.push_back(q);
  for (const cell::NeighbourEstimate& n : pipe.last_neighbours()) v.neighbours.push_back({n.position, n.radius});
  return v;
}

}  // namespace irbl::rosapp
