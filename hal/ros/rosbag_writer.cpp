#include "irbl/hal/ros/rosbag_writer.hpp"

#include <rosbag/bag.h>

#include "irbl/hal/ros/ros_msg_convert.hpp"

namespace irbl::hal::rosbridge {

BagWriter::BagWriter() = default;
BagWriter::~BagWriter() { close(); }

std::string BagWriter::open(const std::string& path) {
  close();
  try {
    bag_ = std::make_unique<rosbag::Bag>();
    bag_->open(path, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    bag_.reset();
    return "cannot create bag '" + path + "': " + e.what();
  }
  return {};
}

void BagWriter::close() {
  if (bag_) bag_->close();
  bag_.reset();
}

bool BagWriter::is_open() const { return bag_ != nullptr; }

namespace {
template <typename Msg>
void put(rosbag::Bag& bag, const std::string& topic, std::int64_t stamp_ns, const Msg& m) {
  bag.write(topic, from_ns(stamp_ns), m);
}
}  // namespace

void BagWriter::write_cloud(const std::string& topic, const std::string& frame_id, const LidarFrame& frame) {
  sensor_msgs::PointCloud2 m;
  frame_to_cloud(frame, frame_id, &m);
  put(*bag_, topic, frame.stamp_ns, m);
  ++messages_;
}

void BagWriter::write_imu(const std::string& topic, const std::string& frame_id, const ImuSample& s) {
  sensor_msgs::Imu m;
  imu_to_msg(s, frame_id, &m);
  put(*bag_, topic, s.stamp_ns, m);
  ++messages_;
}

void BagWriter::write_odometry(const std::string& topic, const std::string& frame_id, const std::string& child_frame_id,
                               const OdometrySample& s) {
  nav_msgs::Odometry m;
  odometry_to_msg(s, frame_id, child_frame_id, &m);
  put(*bag_, topic, s.stamp_ns, m);
  ++messages_;
}

}  // namespace irbl::hal::rosbridge
