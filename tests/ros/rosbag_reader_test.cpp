// Rosbag reader: messages written with librosbag's own rosbag::Bag::write (the independent
// encoder) come back as HAL samples in record order, with header stamps; a missing topic, a
// wrong type and a bad field are typed errors naming the topic (and the field).
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cstdio>
#include <memory>
#include <vector>

#include "irbl/hal/ros/ros_msg_convert.hpp"
#include "irbl/hal/ros/rosbag_reader.hpp"
#include "irbl/hal/ros/rosbag_writer.hpp"

using namespace irbl;
using namespace irbl::hal::rosbridge;

namespace {

struct CollectSink final : SampleSink {
  std::unique_ptr<hal::LidarFrame> slot = std::make_unique<hal::LidarFrame>();
  std::vector<std::pair<std::int64_t, std::uint32_t>> clouds;  // stamp, count
  std::vector<hal::ImuSample> imu;
  std::vector<hal::OdometrySample> odom;
  hal::LidarFrame* begin_cloud() override { return slot.get(); }
  void commit_cloud(hal::LidarFrame* f) override { clouds.emplace_back(f->stamp_ns, f->count); }
  void abort_cloud(hal::LidarFrame*) override {}
  void on_imu(const hal::ImuSample& s) override { imu.push_back(s); }
  void on_odometry(const hal::OdometrySample& s) override { odom.push_back(s); }
};

std::string temp_bag(const char* name) { return std::string(::testing::TempDir()) + name; }

}  // namespace

TEST(RosbagReader, ReadsWhatLibrosbagWroteInRecordOrder) {
  const std::string path = temp_bag("irbl_reader_ok.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int k = 0; k < 5; ++k) {
      const std::int64_t t = 1'000'000'000LL + k * 100'000'000LL;
      nav_msgs::Odometry o;
      o.header.stamp = from_ns(t);
      o.pose.pose.orientation.w = 1.0;
      o.pose.pose.position.x = k;
      bag.write("/odom", from_ns(t), o);
      sensor_msgs::Imu m;
      m.header.stamp = from_ns(t + 1);
      m.linear_acceleration.z = 9.81;
      bag.write("/imu", from_ns(t + 1), m);
      sensor_msgs::PointCloud2 c;
      c.header.stamp = from_ns(t + 2);
      sensor_msgs::PointCloud2Modifier mod(c);
      mod.setPointCloud2Fields(4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32,
                               "z", 1, sensor_msgs::PointField::FLOAT32, "intensity", 1,
                               sensor_msgs::PointField::FLOAT32);
      mod.resize(static_cast<std::size_t>(10 + k));
      bag.write("/livox/lidar", from_ns(t + 2), c);
    }
  }
  RosbagReader r;
  ASSERT_EQ(r.open(path, RosTopics{"/livox/lidar", "/odom", "/imu"}), "");
  EXPECT_EQ(r.begin_ns(), 1'000'000'000LL);
  CollectSink sink;
  ASSERT_EQ(r.pump_until(1'200'000'000LL, sink), "");  // k = 0, 1, and odom of k = 2
  EXPECT_EQ(sink.odom.size(), 3u);
  EXPECT_EQ(sink.clouds.size(), 2u);
  ASSERT_EQ(r.pump_until(10'000'000'000LL, sink), "");
  EXPECT_TRUE(r.at_end());
  ASSERT_EQ(sink.clouds.size(), 5u);
  ASSERT_EQ(sink.imu.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(sink.clouds[k].first, 1'000'000'002LL + static_cast<std::int64_t>(k) * 100'000'000LL);
    EXPECT_EQ(sink.clouds[k].second, 10 + k);
    EXPECT_EQ(sink.odom[k].position.x(), static_cast<double>(k));
    EXPECT_EQ(sink.imu[k].accel.z(), 9.81);
  }
  EXPECT_EQ(r.stats().clouds, 5u);
}

TEST(RosbagReader, MissingTopicWrongTypeAndBadFieldAreNamed) {
  const std::string path = temp_bag("irbl_reader_bad.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    nav_msgs::Odometry o;
    o.header.stamp = from_ns(1'000'000'000LL);
    o.pose.pose.orientation.w = 1.0;
    bag.write("/odom", from_ns(1'000'000'000LL), o);
    sensor_msgs::PointCloud2 c;  // no intensity field
    c.header.stamp = from_ns(1'050'000'000LL);
    sensor_msgs::PointCloud2Modifier mod(c);
    mod.setPointCloud2FieldsByString(1, "xyz");
    mod.resize(3);
    bag.write("/cloud", from_ns(1'050'000'000LL), c);
  }
  {
    RosbagReader r;
    const std::string e = r.open(path, RosTopics{"/livox/lidar", "/odom", ""});
    EXPECT_NE(e.find("'/livox/lidar' not in"), std::string::npos) << e;
    EXPECT_NE(e.find("/cloud [sensor_msgs/PointCloud2]"), std::string::npos) << e;  // lists what is there
  }
  {
    RosbagReader r;
    const std::string e = r.open(path, RosTopics{"/odom", "/odom", ""});
    EXPECT_NE(e.find("'/odom' is nav_msgs/Odometry, expected sensor_msgs/PointCloud2"), std::string::npos) << e;
  }
  {
    RosbagReader r;
    ASSERT_EQ(r.open(path, RosTopics{"/cloud", "/odom", ""}), "");
    CollectSink sink;
    const std::string e = r.pump_until(2'000'000'000LL, sink);
    EXPECT_NE(e.find("topic '/cloud': field 'intensity' missing"), std::string::npos) << e;
    EXPECT_EQ(sink.odom.size(), 1u);
    EXPECT_TRUE(sink.clouds.empty());
  }
  {
    RosbagReader r;
    EXPECT_NE(r.open("/nonexistent/x.bag", RosTopics{"/cloud", "/odom", ""}).find("cannot open"), std::string::npos);
  }
}

TEST(RosbagReader, BagWriterOutputReadsBack) {
  const std::string path = temp_bag("irbl_writer.bag");
  auto f = std::make_unique<hal::LidarFrame>();
  f->stamp_ns = 2'000'000'000LL;
  f->count = 2;
  f->points[1].x = 3.5f;
  f->points[1].reflectivity = 240;
  f->points[1].dt_ns = 12'345;
  {
    BagWriter w;
    ASSERT_EQ(w.open(path), "");
    hal::OdometrySample o;
    o.stamp_ns = 1'990'000'000LL;
    o.position = Vec3(1, 2, 3);
    o.velocity = Vec3(0.5, 0, 0);
    w.write_odometry("/o", "world", "base_link", o);
    w.write_cloud("/c", "livox", *f);
    hal::ImuSample s;
    s.stamp_ns = 2'000'500'000LL;
    s.gyro = Vec3(0.1, 0.2, 0.3);
    w.write_imu("/i", "imu", s);
    EXPECT_EQ(w.messages(), 3u);
  }
  RosbagReader r;
  ASSERT_EQ(r.open(path, RosTopics{"/c", "/o", "/i"}), "");
  CollectSink sink;
  ASSERT_EQ(r.pump_until(3'000'000'000LL, sink), "");
  ASSERT_EQ(sink.clouds.size(), 1u);
  EXPECT_EQ(sink.slot->points[1].x, 3.5f);
  EXPECT_EQ(sink.slot->points[1].reflectivity, 240);
  EXPECT_EQ(sink.slot->points[1].dt_ns, 12'345);
  ASSERT_EQ(sink.odom.size(), 1u);
  EXPECT_EQ(sink.odom[0].position, Vec3(1, 2, 3));
  EXPECT_EQ(sink.odom[0].velocity, Vec3(0.5, 0, 0));
  ASSERT_EQ(sink.imu.size(), 1u);
  EXPECT_EQ(sink.imu[0].gyro, Vec3(0.1, 0.2, 0.3));
}
