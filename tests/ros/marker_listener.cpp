// Subscriber for the live bridge test: waits for the bridge's Fig. 6 MarkerArrays and its state
// messages and checks their content (W_i points, c_B, proj_W, the robot's axes; a JSON state).
//   irbl_marker_listener MARKERS_TOPIC STATE_TOPIC MIN_ARRAYS TIMEOUT_S
// Exit 0 when MIN_ARRAYS complete arrays and one state arrived before the timeout, else 1.
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s MARKERS STATE MIN TIMEOUT_S\n", argv[0]);
    return 2;
  }
  ros::init(argc, argv, "irbl_marker_listener", ros::init_options::AnonymousName);
  ros::NodeHandle nh;
  const int min_arrays = std::atoi(argv[3]);
  const double timeout = std::atof(argv[4]);
  int complete = 0, arrays = 0, states = 0;
  std::string last_state;
  auto on_markers = [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
    ++arrays;
    std::set<std::string> ns;
    std::size_t w_points = 0;
    for (const auto& mk : m->markers) {
      ns.insert(mk.ns);
      if (mk.ns == "robot0/W") w_points = mk.points.size();
    }
    if (ns.count("robot0/pose") && ns.count("robot0/c_B") && ns.count("robot0/proj_W") && w_points > 0) ++complete;
  };
  auto on_state = [&](const std_msgs::String::ConstPtr& s) {
    ++states;
    last_state = s->data;
  };
  ros::Subscriber a = nh.subscribe<visualization_msgs::MarkerArray>(argv[1], 50, on_markers);
  ros::Subscriber b = nh.subscribe<std_msgs::String>(argv[2], 50, on_state);
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(timeout);
  std::fprintf(stderr, "listener: waiting for %d arrays on %s\n", min_arrays, argv[1]);
  while (ros::ok() && ros::WallTime::now() < until) {
    ros::spinOnce();
    if (complete >= min_arrays && states > 0 && last_state.find("\"cell_status\"") != std::string::npos) {
      std::printf("listener: %d marker arrays (%d with W_i, c_B, proj_W, p_i), %d states; last state %s\n", arrays,
                  complete, states, last_state.c_str());
      return 0;
    }
    ros::WallDuration(0.01).sleep();
  }
  std::printf("listener: TIMEOUT: %d arrays (%d complete), %d states\n", arrays, complete, states);
  return 1;
}
