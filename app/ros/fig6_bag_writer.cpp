#include "fig6_bag_writer.hpp"

#include <rosbag/bag.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include "fig6_markers.hpp"
#include "irbl/hal/ros/ros_msg_convert.hpp"

namespace irbl::rosapp {

void Fig6BagWriter::write_odometry(std::size_t robot, const hal::OdometrySample& s) {
  const std::string base = "robot" + std::to_string(robot) + "/base_link";
  bag_.write_odometry(robot_topic(prefix_, robot, "odom"), "world", base, s);
  // /tf: world -> robotI/base_link (the odometry) and robotI/base_link -> robotI/livox (identity
  // mount), so RViz has its fixed frame and can also show the sensor-frame clouds.
  tf2_msgs::TFMessage tf;
  geometry_msgs::TransformStamped t;
  t.header.stamp = hal::rosbridge::from_ns(s.stamp_ns);
  t.header.frame_id = "world";
  t.child_frame_id = base;
  t.transform.translation.x = s.position.x();
  t.transform.translation.y = s.position.y();
  t.transform.translation.z = s.position.z();
  t.transform.rotation.w = s.attitude.w();
  t.transform.rotation.x = s.attitude.x();
  t.transform.rotation.y = s.attitude.y();
  t.transform.rotation.z = s.attitude.z();
  tf.transforms.push_back(t);
  t.header.frame_id = base;
  t.child_frame_id = "robot" + std::to_string(robot) + "/livox";
  t.transform = geometry_msgs::Transform();
  t.transform.rotation.w = 1.0;
  tf.transforms.push_back(t);
  bag_.native()->write("/tf", hal::rosbridge::from_ns(s.stamp_ns), tf);
  bag_.count_message();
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
