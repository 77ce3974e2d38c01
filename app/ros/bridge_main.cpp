// irbl-ros-bridge: the iRBL module on live ROS 1 topics. Subscribes to Point-LIO's
// nav_msgs/Odometry and a Livox sensor_msgs/PointCloud2 (optionally sensor_msgs/Imu), runs the
// per-robot pipeline in lockstep with the odometry stamps (same step functions, rates and HAL
// interfaces as the simulator and the rosbag replay), and publishes the Fig. 6 markers and the
// module state at the cell rate (20 Hz):
//   PREFIX/robot0/markers  visualization_msgs/MarkerArray      PREFIX/robot0/state  std_msgs/String (JSON)
//
//   irbl-ros-bridge --goal X,Y,Z [--cloud-topic /livox/lidar] [--odom-topic /aft_mapped_to_init]
//                   [--imu-topic T] [--twist child|parent] [--prefix /irbl_bridge] [--exit-after-idle S]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "fig6_publisher.hpp"
#include "irbl/hal/ros/ros_live_sources.hpp"
#include "irbl/hal/ros/sensor_queues.hpp"
#include "lockstep_runner.hpp"
#include "pipeline_view.hpp"

using namespace irbl;
using namespace irbl::hal::rosbridge;

namespace {

bool parse_vec3(const std::string& s, Vec3* out) {
  double x = 0, y = 0, z = 0;
  char tail = 0;
  if (std::sscanf(s.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3) return false;
  *out = Vec3(x, y, z);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"irbl-ros-bridge: iRBL on live ROS 1 topics (Point-LIO odometry + Livox cloud in, Fig. 6 markers out)"};
  cli.allow_extras();  // ROS remappings (name:=value) pass through to ros::init
  std::string goal_s, prefix = "/irbl_bridge", twist = "child";
  RosTopics topics{"/livox/lidar", "/aft_mapped_to_init", ""};
  double delta = 0.2, idle_exit = -1.0;
  cli.add_option("--goal", goal_s, "goal e_i in the odometry frame: X,Y,Z (m)")->required();
  cli.add_option("--cloud-topic", topics.cloud, "sensor_msgs/PointCloud2 (Livox: /livox/lidar)");
  cli.add_option("--odom-topic", topics.odom, "nav_msgs/Odometry (Point-LIO: /aft_mapped_to_init)");
  cli.add_option("--imu-topic", topics.imu, "sensor_msgs/Imu (optional: runs the attitude group too)");
  cli.add_option("--twist", twist, "odometry twist frame: child (nav_msgs definition) | parent")
      ->check(CLI::IsMember({"child", "parent"}));
  cli.add_option("--prefix", prefix, "output topic prefix");
  cli.add_option("--delta", delta, "robot radius delta (m)")->check(CLI::Range(0.05, 2.0));
  cli.add_option("--exit-after-idle", idle_exit, "exit when no input arrived for this many seconds (after the first)");
  CLI11_PARSE(cli, argc, argv);
  topics.twist = twist == "parent" ? TwistFrame::kParent : TwistFrame::kChild;
  Vec3 goal;
  if (!parse_vec3(goal_s, &goal)) {
    std::fprintf(stderr, "irbl-ros-bridge: bad --goal '%s' (X,Y,Z)\n", goal_s.c_str());
    return 2;
  }

  auto queues = std::make_unique<SensorQueues>();
  QueueSink sink(*queues);
  RosLiveSources live;
  const std::string err = live.start(argc, argv, "irbl_bridge", topics, sink);
  if (!err.empty()) {
    std::fprintf(stderr, "irbl-ros-bridge: %s\n", err.c_str());
    return 1;
  }
  rosapp::Fig6Publisher pub;
  pub.advertise(prefix, 0);
  std::fprintf(stderr, "irbl-ros-bridge: %s + %s%s%s -> %s, %s\n", topics.odom.c_str(), topics.cloud.c_str(),
               topics.imu.empty() ? "" : " + ", topics.imu.c_str(), pub.markers_topic().c_str(), pub.state_topic().c_str());

  std::unique_ptr<pipeline::RobotPipeline> pipe;
  std::unique_ptr<rosapp::LockstepRunner> run;
  std::int64_t next_tick = 0;
  std::uint64_t seen = 0;
  auto last_input = std::chrono::steady_clock::now();
  std::uint64_t published = 0;
  while (live.spin_once()) {
    const RosInputStats& st = live.stats();
    const std::uint64_t now_seen = st.clouds + st.odometry + st.imu;
    if (now_seen != seen) {
      seen = now_seen;
      last_input = std::chrono::steady_clock::now();
    } else if (idle_exit > 0 && seen > 0 &&
               std::chrono::duration<double>(std::chrono::steady_clock::now() - last_input).count() > idle_exit) {
      break;
    }
    const std::int64_t odom_ns = queues->odometry.last_sample_ns();
    if (!pipe && st.odometry > 0) {
      // Init at the first odometry: the global map is centred between here and the goal.
      hal::OdometrySample first;
      (void)queues->odometry.peek_oldest(&first);
      pipeline::PipelineConfig pc;
      pc.goal = goal;
      pipeline::set_robot_radius(pc, delta);
      pc.waypoint.r_s = pc.cell.r_s;
      const Vec3 mid = 0.5 * (first.position + goal);
      pc.global_map.origin = Vec3(mid.x() - 50.0, mid.y() - 50.0, first.position.z() - 3.0);
      pipe = std::make_unique<pipeline::RobotPipeline>(pc, pipeline::SensorMount{});
      if (const char* e = pipe->configure_error()) {
        std::fprintf(stderr, "irbl-ros-bridge: pipeline: %s\n", e);
        return 2;
      }
      run = std::make_unique<rosapp::LockstepRunner>(*pipe, queues->lidar, queues->odometry,
                                                     topics.imu.empty() ? nullptr : &queues->imu);
      next_tick = first.stamp_ns;
    }
    if (!run) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (odom_ns < next_tick) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    // Lockstep with the odometry clock: every tick up to the newest odometry stamp.
    for (; next_tick <= odom_ns; next_tick += rosapp::kLockstepTickNs) {
      run->tick(next_tick);
      if (!run->cell_ran()) continue;
      pub.publish(rosapp::view_of(*pipe, run->pose(), 0, next_tick));
      rosapp::ModuleState s;
      s.stamp_ns = next_tick;
      const cell::CellOutput& out = pipe->last_cell_output();
      s.cell_status = cell::to_string(run->last_cell());
      s.plan_status = map::to_string(run->last_plan());
      s.goal_reached = pipe->goal_reached();
      s.beta = out.beta;
      s.cell_samples = out.diag.sample_count;
      s.neighbours = static_cast<std::uint32_t>(pipe->last_neighbours().size());
      s.markers = run->last_markers();
      s.cell_failures = run->cell_failures();
      s.frames = run->frames();
      s.frames_dropped = queues->lidar.frames_dropped() + queues->lidar.frames_stale();
      s.points_dropped = run->points_dropped();
      pub.publish_state(s);
      ++published;
    }
  }
  const RosInputStats& st = live.stats();
  std::fprintf(stderr,
               "irbl-ros-bridge: done: %llu clouds, %llu odometry, %llu imu in (%llu rejected); %llu marker arrays out\n",
               static_cast<unsigned long long>(st.clouds), static_cast<unsigned long long>(st.odometry),
               static_cast<unsigned long long>(st.imu), static_cast<unsigned long long>(st.rejected),
               static_cast<unsigned long long>(published));
  return 0;
}
