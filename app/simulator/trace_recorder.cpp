#include "trace_recorder.hpp"

#include <limits>

#include "irbl/map/path_geometry.hpp"
#include "multi_robot_sim.hpp"

namespace irbl::simulator {

std::unique_ptr<TraceRecorder> TraceRecorder::open(const std::string& path, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    if (error) *error = "cannot write trace file " + path;
    return nullptr;
  }
  std::fputs(
      "robot,t,x,y,z,wp_x,wp_y,wp_z,path_n,path_len,cb_x,cb_y,cb_z,pw_x,pw_y,pw_z,pd_x,pd_y,pd_z,beta,"
      "pbar_x,pbar_y,pbar_z,status,faces,samples,neighbours,visible,advancing,rotated,reset,holding,"
      "escaping,step_capped,goal_reached,tracks,tracks_hidden,nb_dx,nb_dy,nb_dz,nb_r\n",
      f);
  return std::unique_ptr<TraceRecorder>(new TraceRecorder(f));
}

TraceRecorder::~TraceRecorder() {
  if (f_ != nullptr) std::fclose(f_);
}

bool TraceRecorder::finish(std::string* error) {
  const bool write_failed = std::ferror(f_) != 0;
  const bool close_failed = std::fclose(f_) != 0;
  f_ = nullptr;
  if (write_failed || close_failed) {
    if (error) *error = "writing the trace file failed";
    return false;
  }
  return true;
}

void TraceRecorder::on_window(std::size_t robot, std::int64_t t0_ns, const RobotRecord& r) {
  if (f_ == nullptr) return;
  const pipeline::RobotPipeline& p = *r.pipe;
  const cell::CellOutput& c = p.last_cell_output();
  const cell::CellDiagnostics& d = c.diag;
  const Vec3 x = r.state().p;
  const Vec3 wp = p.last_waypoint();
  const auto path = p.current_path();
  const double len = map::path_length(path);
  // The nearest neighbour the cell used (relative to p), and the tracks held outside the window.
  Vec3 nb = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  double nb_r = std::numeric_limits<double>::quiet_NaN();
  for (const cell::NeighbourEstimate& e : p.last_neighbours()) {
    if (!(nb.allFinite() && (nb - x).squaredNorm() <= (e.position - x).squaredNorm())) {
      nb = e.position;
      nb_r = e.radius;
    }
  }
  nb -= x;
  std::size_t hidden = 0;
  for (const estimation::NeighbourTrack& t : p.tracker().tracks()) hidden += t.hidden != estimation::HiddenSide::kNone;
  std::fprintf(f_,
               "%zu,%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%zu,%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
               "%.3f,%.3f,%.3f,%d,%u,%u,%u,%d,%d,%d,%d,%d,%d,%d,%d,%zu,%zu,%.3f,%.3f,%.3f,%.3f\n",
               robot, static_cast<double>(t0_ns) * 1e-9, x.x(), x.y(), x.z(), wp.x(), wp.y(), wp.z(), path.size(), len,
               c.c_b.x(), c.c_b.y(), c.c_b.z(), c.proj_w.x(), c.proj_w.y(), c.proj_w.z(), c.desired_position.x(),
               c.desired_position.y(), c.desired_position.z(), c.beta, c.p_bar.x(), c.p_bar.y(), c.p_bar.z(),
               static_cast<int>(d.status), d.face_count, d.sample_count, d.neighbours_used, d.centroid_visible ? 1 : 0,
               d.advancing ? 1 : 0, d.p_bar_rotated ? 1 : 0, d.p_bar_reset ? 1 : 0, d.holding ? 1 : 0,
               d.escaping ? 1 : 0, d.step_capped ? 1 : 0, p.goal_reached() ? 1 : 0, p.tracker().tracks().size(), hidden,
               nb.x(), nb.y(), nb.z(), nb_r);
}

}  // namespace irbl::simulator
