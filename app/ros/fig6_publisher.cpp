#include "fig6_publisher.hpp"

#include <ros/ros.h>
#include <std_msgs/String.h>

#include "fig6_markers.hpp"

namespace irbl::rosapp {

struct Fig6Publisher::Impl {
  ros::NodeHandle nh;
  ros::Publisher markers, state;
};

Fig6Publisher::Fig6Publisher() = default;
Fig6Publisher::~Fig6Publisher() = default;

void Fig6Publisher::advertise(const std::string& prefix, std::size_t robot) {
  impl_ = std::make_unique<Impl>();
  markers_topic_ = robot_topic(prefix, robot, "markers");
  state_topic_ = robot_topic(prefix, robot, "state");
  impl_->markers = impl_->nh.advertise<visualization_msgs::MarkerArray>(markers_topic_, 10);
  impl_->state = impl_->nh.advertise<std_msgs::String>(state_topic_, 10);
}

void Fig6Publisher::publish(const RobotView& v) { impl_->markers.publish(fig6_markers(v, "world")); }

void Fig6Publisher::publish_state(const ModuleState& s) {
  std_msgs::String m;
  m.data = to_json(s);
  impl_->state.publish(m);
}

}  // namespace irbl::rosapp
