#include "fig6_bag_writer.hpp"

#include <rosbag/bag.h>
#include <std_msgs/String.h>

#include "fig6_markers.hpp"
#include "irbl/hal/ros/ros_msg_convert.hpp"

namespace irbl::rosapp {

void Fig6BagWriter::write_odometry(std::size_t robot, const hal::OdometrySample& s) {
  bag_.write_odometry(robot_topic(prefix_, robot, "odom"), "world", "robot" + std::to_string(robot) + "/base_link", s);
}

void Fig6BagWriter::write_cloud(std::size_t robot, const hal::LidarFrame& f) {
  bag_.write_cloud(robot_topic(prefix_, robot, "cloud"), "robot" + std::to_string(robot) + "/livox", f);
}

void Fig6BagWriter::write_world_cloud(std::size_t robot, const hal::LidarFrame& f) {
  bag_.write_cloud(robot_topic(prefix_, robot, "cloud_world"), "world", f);
}

void Fig6BagWriter::write_view(const RobotView& v) {
  bag_.native()->write(robot_topic(prefix_, v.robot, "markers"), hal::rosbridge::from_ns(v.stamp_ns),
                       fig6_markers(v, "world"));
  bag_.count_message();
}

void Fig6BagWriter::write_state(std::size_t robot, const ModuleState& s) {
  std_msgs::String m;
  m.data = to_json(s);
  bag_.native()->write(robot_topic(prefix_, robot, "state"), hal::rosbridge::from_ns(s.stamp_ns), m);
  bag_.count_message();
}

}  // namespace irbl::rosapp
