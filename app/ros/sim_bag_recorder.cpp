#include "sim_bag_recorder.hpp"

#include "fig6_bag_writer.hpp"
#include "multi_robot_sim.hpp"
#include "pipeline_view.hpp"

namespace irbl::rosapp {
namespace {

class SimBagRecorder final : public simulator::StepRecorder {
 public:
  std::string open(const std::string& path) { return bag_.open(path); }

  void on_window(std::size_t i, std::int64_t t0_ns, const simulator::RobotRecord& r) override {
    const std::int64_t off = kSimBagEpochNs;
    hal::OdometrySample o;
    o.stamp_ns = r.odometry.stamp_ns + off;
    o.position = r.odometry.p;
    o.attitude = r.odometry.q;
    o.velocity = r.odometry.v;
    bag_.write_odometry(i, o);
    models::to_hal_frame(*r.scan, frame_.get());
    frame_->stamp_ns += off;
    bag_.write_cloud(i, *frame_);
    // The world-frame copy is for display only: every 5th frame (RViz accumulates with a decay).
    if ((t0_ns / 100'000'000) % 5 == 0) {
      const auto pts = r.scan->world_points();
      frame_->count = static_cast<std::uint32_t>(pts.size());
      for (std::size_t k = 0; k < pts.size(); ++k) {
        frame_->points[k].x = static_cast<float>(pts[k].p.x());
        frame_->points[k].y = static_cast<float>(pts[k].p.y());
        frame_->points[k].z = static_cast<float>(pts[k].p.z());
      }
      bag_.write_world_cloud(i, *frame_);
    }
    const std::int64_t stamp = o.stamp_ns;
    bag_.write_view(view_of(*r.pipe, r.odometry, i, stamp));
    ModuleState s;
    s.stamp_ns = stamp;
    const auto& out = r.pipe->last_cell_output();
    s.cell_status = cell::to_string(out.diag.status);
    s.goal_reached = r.pipe->goal_reached();
    s.beta = out.beta;
    s.cell_samples = out.diag.sample_count;
    s.neighbours = static_cast<std::uint32_t>(r.pipe->last_neighbours().size());
    s.cell_failures = r.cell_failures;
    bag_.write_state(i, s);
  }

 private:
  Fig6BagWriter bag_;
  std::unique_ptr<hal::LidarFrame> frame_ = std::make_unique<hal::LidarFrame>();
};

}  // namespace

std::unique_ptr<simulator::StepRecorder> make_sim_bag_recorder(const std::string& path, std::string* error) {
  auto r = std::make_unique<SimBagRecorder>();
  *error = r->open(path);
  if (!error->empty()) return nullptr;
  return r;
}

}  // namespace irbl::rosapp
