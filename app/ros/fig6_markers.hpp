#pragma once
// C++17 only (ROS 1 messages): RobotView -> visualization_msgs/MarkerArray in the colours of the
// paper's Fig. 6 caption: W_i magenta, c_B orange, A* path red, other robots grey boxes, p_i as
// an axis frame (x red, y green, z blue). Not given by the caption (our choice): proj_W(c_B)
// yellow, wp_i green, e_i blue. The obstacle cloud is coloured by z in RViz (app/ros/irbl.rviz).
#include <string>
#include <visualization_msgs/MarkerArray.h>

#include "fig6_view.hpp"

namespace irbl::rosapp {

/// First marker is DELETEALL (the neighbour count and path length change between arrays).
[[nodiscard]] visualization_msgs::MarkerArray fig6_markers(const RobotView& v, const std::string& frame_id);

}  // namespace irbl::rosapp
