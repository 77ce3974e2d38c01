#pragma once
// Live output of the bridge: Fig. 6 markers (visualization_msgs/MarkerArray) on
// PREFIX/robotI/markers and the module state (std_msgs/String, JSON) on PREFIX/robotI/state.
// Call after ros::init (RosLiveSources::start). ROS-free header, C++17 implementation.
#include <memory>
#include <string>

#include "fig6_view.hpp"

namespace irbl::rosapp {

class Fig6Publisher {
 public:
  Fig6Publisher();
  ~Fig6Publisher();
  void advertise(const std::string& prefix, std::size_t robot);
  void publish(const RobotView& v);
  void publish_state(const ModuleState& s);
  [[nodiscard]] std::string markers_topic() const { return markers_topic_; }
  [[nodiscard]] std::string state_topic() const { return state_topic_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string markers_topic_, state_topic_;
};

}  // namespace irbl::rosapp
