// irbl-odom-forward: Point-LIO's nav_msgs/Odometry (or any LiDAR-inertial odometry's) to the
// odometry message irbl-flight --hal linux reads, one UDP datagram per estimate. The pose is the
// sensor's in the odometry's world frame; --extrinsic (the LiDAR's pose in the body frame) and
// --world (the odometry's world frame in the mission frame) make it the body's in the mission
// frame. Stamps are this computer's CLOCK_MONOTONIC at reception less --latency-ms (the flight
// compares them with its own clock; ROS stamps may be the sensor's or another host's).
//
//   irbl-odom-forward --to 192.168.1.50:7400 [--from IP[:PORT]] [--key FILE]
//                     [--odom-topic /aft_mapped_to_init] [--twist child|parent]
//                     [--extrinsic x,y,z,roll,pitch,yaw] [--world x,y,z,roll,pitch,yaw]
//                     [--latency-ms 0] [--exit-after-idle S]
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "irbl/hal/ros/ros_msg_convert.hpp"
#include "odometry_forwarder.hpp"

using namespace irbl;

int main(int argc, char** argv) {
  CLI::App cli{"irbl-odom-forward: nav_msgs/Odometry (Point-LIO) to irbl-flight's UDP odometry message"};
  cli.allow_extras();  // ROS remappings (name:=value) pass through to ros::init
  std::string to, from, key_file, topic = "/aft_mapped_to_init", twist = "child";
  std::string extrinsic_s = "0,0,0,0,0,0", world_s = "0,0,0,0,0,0";
  double latency_ms = 0.0, idle_exit = -1.0;
  cli.add_option("--to", to, "where irbl-flight listens: IP:PORT (its [odometry] bind_ip and port)")->required();
  cli.add_option("--from", from, "bind the sender to IP[:PORT] (irbl-flight's odometry.source_ip)");
  cli.add_option("--key", key_file, "sign with this key file (32 bytes, mode 0600; irbl-flight's odometry.key_file)");
  cli.add_option("--odom-topic", topic, "nav_msgs/Odometry to forward (Point-LIO: /aft_mapped_to_init)");
  cli.add_option("--twist", twist, "the message's twist frame: child (nav_msgs definition) | parent")
      ->check(CLI::IsMember({"child", "parent"}));
  cli.add_option("--extrinsic", extrinsic_s,
                 "the odometry's child frame (the LiDAR) in the body frame: x,y,z,roll,pitch,yaw (m, deg)");
  cli.add_option("--world", world_s, "the odometry's world frame in the mission frame: x,y,z,roll,pitch,yaw (m, deg)");
  cli.add_option("--latency-ms", latency_ms, "subtracted from the reception time (the odometry's own delay)")
      ->check(CLI::Range(0.0, 1000.0));
  cli.add_option("--exit-after-idle", idle_exit,
                 "exit when no message arrived for this many seconds (after the first)");
  CLI11_PARSE(cli, argc, argv);
  rosapp::RigidTransform body_from_sensor, mission_from_odom;
  if (!rosapp::parse_transform(extrinsic_s, &body_from_sensor) ||
      !rosapp::parse_transform(world_s, &mission_from_odom)) {
    std::fprintf(stderr, "irbl-odom-forward: --extrinsic and --world take x,y,z,roll,pitch,yaw\n");
    return 2;
  }
  rosapp::OdometryForwarder fwd;
  if (const std::string e = fwd.open(to, from, key_file); !e.empty()) {
    std::fprintf(stderr, "irbl-odom-forward: %s\n", e.c_str());
    return 2;
  }
  const hal::rosbridge::TwistFrame frame =
      twist == "parent" ? hal::rosbridge::TwistFrame::kParent : hal::rosbridge::TwistFrame::kChild;

  ros::init(argc, argv, "irbl_odom_forward", ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  std::uint64_t received = 0, rejected = 0;
  auto last = std::chrono::steady_clock::now();
  const auto latency = std::chrono::nanoseconds(static_cast<std::int64_t>(latency_ms * 1e6));
  auto on_odometry = [&](const nav_msgs::Odometry::ConstPtr& msg) {
    ++received;
    last = std::chrono::steady_clock::now();
    hal::OdometrySample s;
    const hal::rosbridge::ConvertResult r = hal::rosbridge::odometry_from_msg(*msg, frame, &s);
    const auto& w = msg->twist.twist.angular;
    if (!r.ok() || !std::isfinite(w.x) || !std::isfinite(w.y) || !std::isfinite(w.z)) {
      if (rejected++ == 0) std::fprintf(stderr, "irbl-odom-forward: %s\n", hal::rosbridge::describe(r, topic).c_str());
      return;
    }
    rosapp::SensorOdometry so;
    so.position = s.position;
    so.attitude = s.attitude;
    so.velocity = s.velocity;
    const Vec3 rate(w.x, w.y, w.z);
    so.angular_rate = frame == hal::rosbridge::TwistFrame::kChild ? rate : Vec3(s.attitude.conjugate() * rate);
    const auto stamp = std::chrono::steady_clock::now() - latency;  // CLOCK_MONOTONIC on Linux
    (void)fwd.send(rosapp::body_odometry(so, body_from_sensor, mission_from_odom),
                   std::chrono::duration_cast<std::chrono::nanoseconds>(stamp.time_since_epoch()).count());
  };
  ros::Subscriber sub = nh.subscribe<nav_msgs::Odometry>(topic, 200, on_odometry, ros::VoidConstPtr(),
                                                         ros::TransportHints().tcpNoDelay());
  std::fprintf(stderr, "irbl-odom-forward: %s -> %s%s\n", topic.c_str(), to.c_str(), fwd.signing() ? " (signed)" : "");
  while (ros::ok()) {
    ros::spinOnce();
    if (idle_exit > 0 && received > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count() > idle_exit) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::fprintf(stderr, "irbl-odom-forward: received %llu, rejected %llu, sent %llu, send errors %llu\n",
               static_cast<unsigned long long>(received), static_cast<unsigned long long>(rejected),
               static_cast<unsigned long long>(fwd.sent()), static_cast<unsigned long long>(fwd.send_errors()));
  return 0;
}
