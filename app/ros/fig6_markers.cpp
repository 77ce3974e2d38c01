#include "fig6_markers.hpp"

#include <cstdio>

#include "irbl/hal/ros/ros_msg_convert.hpp"

namespace irbl::rosapp {
namespace {

std_msgs::ColorRGBA rgba(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

geometry_msgs::Point pt(const Vec3& v) {
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

visualization_msgs::Marker base(const RobotView& v, const std::string& frame, const char* ns, int id, int type) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = hal::rosbridge::from_ns(v.stamp_ns);
  m.ns = "robot" + std::to_string(v.robot) + "/" + ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  return m;
}

visualization_msgs::Marker sphere(const RobotView& v, const std::string& frame, const char* ns, const Vec3& at,
                                  double d, const std_msgs::ColorRGBA& c) {
  visualization_msgs::Marker m = base(v, frame, ns, 0, visualization_msgs::Marker::SPHERE);
  m.pose.position = pt(at);
  m.scale.x = m.scale.y = m.scale.z = d;
  m.color = c;
  return m;
}

visualization_msgs::Marker label(const RobotView& v, const std::string& frame, const char* ns, const Vec3& at,
                                 const std::string& text) {
  visualization_msgs::Marker m = base(v, frame, ns, 1, visualization_msgs::Marker::TEXT_VIEW_FACING);
  m.pose.position = pt(at + Vec3(0, 0, 0.6));
  m.scale.z = 0.5;
  m.color = rgba(1, 1, 1);
  m.text = text;
  return m;
}

}  // namespace

visualization_msgs::MarkerArray fig6_markers(const RobotView& v, const std::string& frame) {
  visualization_msgs::MarkerArray a;
  {
    visualization_msgs::Marker clear;
    clear.action = visualization_msgs::Marker::DELETEALL;
    a.markers.push_back(clear);
  }
  const std::string idx = std::to_string(v.robot);
  // p_i as an axis reference frame.
  {
    visualization_msgs::Marker m = base(v, frame, "pose", 0, visualization_msgs::Marker::LINE_LIST);
    m.scale.x = 0.1;
    const Eigen::Matrix3d r = v.q.toRotationMatrix();
    const std_msgs::ColorRGBA cols[3] = {rgba(1, 0, 0), rgba(0, 1, 0), rgba(0, 0.3f, 1)};
    for (int k = 0; k < 3; ++k) {
      m.points.push_back(pt(v.p));
      m.points.push_back(pt(v.p + 1.0 * r.col(k)));
      m.colors.push_back(cols[k]);
      m.colors.push_back(cols[k]);
    }
    a.markers.push_back(m);
    a.markers.push_back(label(v, frame, "pose", v.p, "p_" + idx));
  }
  if (v.cell_valid) {
    visualization_msgs::Marker w = base(v, frame, "W", 0, visualization_msgs::Marker::POINTS);
    w.scale.x = w.scale.y = 0.1;
    w.color = rgba(1, 0, 1, 0.8f);  // magenta (Fig. 6)
    for (const Vec3& q : v.w_samples) w.points.push_back(pt(q));
    a.markers.push_back(w);
    a.markers.push_back(sphere(v, frame, "c_B", v.c_b, 0.45, rgba(1, 0.5f, 0)));       // orange (Fig. 6)
    a.markers.push_back(sphere(v, frame, "proj_W", v.proj_w, 0.32, rgba(1, 1, 0)));   // yellow (ours)
  }
  if (v.path.size() >= 2) {
    visualization_msgs::Marker m = base(v, frame, "path", 0, visualization_msgs::Marker::LINE_STRIP);
    m.scale.x = 0.1;
    m.color = rgba(1, 0, 0);  // red (Fig. 6)
    for (const Vec3& q : v.path) m.points.push_back(pt(q));
    a.markers.push_back(m);
  }
  a.markers.push_back(sphere(v, frame, "wp", v.waypoint, 0.4, rgba(0, 0.8f, 0)));  // green (ours)
  a.markers.push_back(label(v, frame, "wp", v.waypoint, "wp_" + idx));
  a.markers.push_back(sphere(v, frame, "goal", v.goal, 0.5, rgba(0, 0.4f, 1)));    // blue (ours)
  a.markers.push_back(label(v, frame, "goal", v.goal, "e_" + idx));
  int id = 0;
  for (const NeighbourView& n : v.neighbours) {
    visualization_msgs::Marker m = base(v, frame, "neighbours", id++, visualization_msgs::Marker::CUBE);
    m.pose.position = pt(n.p);
    m.scale.x = m.scale.y = m.scale.z = 2.0 * n.radius;
    m.color = rgba(0.5f, 0.5f, 0.5f, 0.8f);  // grey box (Fig. 6)
    a.markers.push_back(m);
  }
  return a;
}

std::string robot_topic(const std::string& prefix, std::size_t robot, const char* leaf) {
  return prefix + "/robot" + std::to_string(robot) + "/" + leaf;
}

std::string to_json(const ModuleState& s) {
  char buf[768];
  std::snprintf(buf, sizeof buf,
                "{\"stamp_ns\":%lld,\"mode\":\"%s\",\"cell_status\":\"%s\",\"plan_status\":\"%s\",\"goal_reached\":%s,"
                "\"beta\":%.6g,\"cell_samples\":%u,\"neighbours\":%u,\"markers\":%u,\"cell_failures\":%llu,"
                "\"frames\":%llu,\"frames_dropped\":%llu,\"points_dropped\":%llu}",
                static_cast<long long>(s.stamp_ns), s.mode.c_str(), s.cell_status.c_str(), s.plan_status.c_str(),
                s.goal_reached ? "true" : "false", s.beta, s.cell_samples, s.neighbours, s.markers,
                static_cast<unsigned long long>(s.cell_failures), static_cast<unsigned long long>(s.frames),
                static_cast<unsigned long long>(s.frames_dropped), static_cast<unsigned long long>(s.points_dropped));
  return buf;
}

}  // namespace irbl::rosapp
