#include "irbl/hal/ros/ros_live_sources.hpp"

#include <ros/ros.h>

#include <cstdio>

#include "irbl/hal/ros/ros_msg_convert.hpp"

namespace irbl::hal::rosbridge {

struct RosLiveSources::Impl {
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Subscriber cloud, odom, imu;
};

RosLiveSources::RosLiveSources() : impl_(std::make_unique<Impl>()) {}
RosLiveSources::~RosLiveSources() = default;

void RosLiveSources::reject(const std::string& why) {
  ++stats_.rejected;
  if (why != last_error_) std::fprintf(stderr, "irbl ros: dropped message: %s\n", why.c_str());
  last_error_ = why;
}

std::string RosLiveSources::start(int argc, char** argv, const std::string& node_name, const RosTopics& topics,
                                  SampleSink& sink, double master_wait_s) {
  topics_ = topics;
  sink_ = &sink;
  if (topics.cloud.empty() || topics.odom.empty()) return "a cloud and an odometry topic are required";
  ros::init(argc, argv, node_name, ros::init_options::NoSigintHandler);
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(master_wait_s);
  while (!ros::master::check()) {
    if (ros::WallTime::now() > until) return "no ROS master at " + ros::master::getURI() + " (start roscore)";
    ros::WallDuration(0.1).sleep();
  }
  impl_->nh = std::make_unique<ros::NodeHandle>();
  ros::NodeHandle& nh = *impl_->nh;
  // Queue depths: a few frames, ~1 s of odometry, ~2 s of IMU; spin_once drains them each cycle.
  impl_->cloud = nh.subscribe<sensor_msgs::PointCloud2>(
      topics.cloud, 4, [this](const sensor_msgs::PointCloud2::ConstPtr& msg) {
        LidarFrame* f = sink_->begin_cloud();
        if (!f) return;  // counted by the sink
        const ConvertResult r = cloud_to_frame(*msg, f);
        if (!r.ok()) {
          sink_->abort_cloud(f);
          reject(describe(r, topics_.cloud));
          return;
        }
        stats_.points_capacity_dropped += r.capacity_dropped;
        stats_.points_invalid += r.invalid_points;
        sink_->commit_cloud(f);
        ++stats_.clouds;
      });
  impl_->odom = nh.subscribe<nav_msgs::Odometry>(topics.odom, 200, [this](const nav_msgs::Odometry::ConstPtr& msg) {
    OdometrySample s;
    const ConvertResult r = odometry_from_msg(*msg, topics_.twist, &s);
    if (!r.ok()) {
      reject(describe(r, topics_.odom));
      return;
    }
    sink_->on_odometry(s);
    ++stats_.odometry;
  });
  if (!topics.imu.empty()) {
    impl_->imu = nh.subscribe<sensor_msgs::Imu>(topics.imu, 1000, [this](const sensor_msgs::Imu::ConstPtr& msg) {
      ImuSample s;
      const ConvertResult r = imu_from_msg(*msg, &s);
      if (!r.ok()) {
        reject(describe(r, topics_.imu));
        return;
      }
      sink_->on_imu(s);
      ++stats_.imu;
    });
  }
  return {};
}

bool RosLiveSources::spin_once() {
  if (!ros::ok()) return false;
  ros::spinOnce();
  return ros::ok();
}

}  // namespace irbl::hal::rosbridge
