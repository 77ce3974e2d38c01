// Conversions ROS message <-> HAL types. Oracle: clouds built and read with sensor_msgs'
// PointCloud2Modifier / PointCloud2Iterator (Debian's libsensor-msgs-dev), an encoder/decoder
// independent of ours; analytic cases for the odometry twist frame.
#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "irbl/hal/ros/ros_msg_convert.hpp"

using namespace irbl;
using namespace irbl::hal::rosbridge;
using sensor_msgs::PointField;

namespace {

// A cloud with the given fields (name, datatype) and n points, filled by `fill(i, iterators...)`.
sensor_msgs::PointCloud2 make_cloud(std::uint32_t n, const std::vector<std::pair<std::string, int>>& fields) {
  sensor_msgs::PointCloud2 c;
  c.header.stamp = from_ns(5'000'000'000LL);
  sensor_msgs::PointCloud2Modifier mod(c);
  // setPointCloud2Fields takes (count, name, count, datatype, ...) varargs; build it by hand.
  int offset = 0;
  c.fields.clear();
  for (const auto& [name, type] : fields) {
    PointField f;
    f.name = name;
    f.offset = static_cast<std::uint32_t>(offset);
    f.datatype = static_cast<std::uint8_t>(type);
    f.count = 1;
    offset += sizeOfPointField(type);
    c.fields.push_back(f);
  }
  c.point_step = static_cast<std::uint32_t>(offset);
  mod.resize(n);
  return c;
}

// Packed layouts (Livox's 26-byte point) leave fields unaligned: go through byte iterators and
// memcpy (sensor_msgs' typed iterators dereference unaligned pointers, which UBSan rejects).
using ByteIt = sensor_msgs::PointCloud2Iterator<std::uint8_t>;
using ConstByteIt = sensor_msgs::PointCloud2ConstIterator<std::uint8_t>;
template <typename T>
T get(const ConstByteIt& it) {
  T v;
  std::memcpy(&v, &*it, sizeof v);
  return v;
}
template <typename T>
void set(ByteIt& it, T v) {
  std::memcpy(&*it, &v, sizeof v);
}

struct Frame {
  std::unique_ptr<hal::LidarFrame> f = std::make_unique<hal::LidarFrame>();
};

}  // namespace

TEST(RosConvert, LivoxDriver2LayoutRoundTripsThroughIndependentDecoder) {
  hal::LidarFrame f;
  f.stamp_ns = 3'600'123'456'789LL;  // below 2^53 ns: the FLOAT64 ns timestamp is exact
  f.count = 3;
  for (std::uint32_t i = 0; i < 3; ++i) {
    f.points[i].x = 1.5f * static_cast<float>(i) + 0.25f;
    f.points[i].y = -2.0f + static_cast<float>(i);
    f.points[i].z = 0.125f * static_cast<float>(i);
    f.points[i].reflectivity = static_cast<std::uint8_t>(100 + 70 * i);
    f.points[i].tag = static_cast<std::uint8_t>(i);
    f.points[i].dt_ns = static_cast<std::int32_t>(i * 33'333);
  }
  sensor_msgs::PointCloud2 c;
  frame_to_cloud(f, "livox_frame", &c);
  EXPECT_EQ(c.header.frame_id, "livox_frame");
  // Decode with sensor_msgs' iterators (independent of cloud_to_frame).
  ConstByteIt x(c, "x"), y(c, "y"), z(c, "z"), in(c, "intensity"), ts(c, "timestamp"), tag(c, "tag");
  for (std::uint32_t i = 0; i < 3; ++i, ++x, ++y, ++z, ++in, ++ts, ++tag) {
    EXPECT_EQ(get<float>(x), f.points[i].x);
    EXPECT_EQ(get<float>(y), f.points[i].y);
    EXPECT_EQ(get<float>(z), f.points[i].z);
    EXPECT_EQ(get<float>(in), static_cast<float>(f.points[i].reflectivity));
    EXPECT_EQ(*tag, f.points[i].tag);
    EXPECT_EQ(get<double>(ts), static_cast<double>(f.stamp_ns + f.points[i].dt_ns));
  }
  Frame back;
  const ConvertResult r = cloud_to_frame(c, back.f.get());
  ASSERT_TRUE(r.ok()) << describe(r, "/t");
  ASSERT_EQ(back.f->count, 3u);
  EXPECT_EQ(back.f->stamp_ns, f.stamp_ns);
  for (std::uint32_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.f->points[i].x, f.points[i].x);
    EXPECT_EQ(back.f->points[i].reflectivity, f.points[i].reflectivity);
    EXPECT_EQ(back.f->points[i].dt_ns, f.points[i].dt_ns);
    EXPECT_EQ(back.f->points[i].tag, f.points[i].tag);
  }
  // Unix-epoch stamps (~1.7e18 ns) exceed a double's 53-bit mantissa: the driver's format rounds
  // point times to 256 ns there; they must stay within that.
  f.stamp_ns = 1'700'000'000'123'456'789LL;
  frame_to_cloud(f, "livox_frame", &c);
  ASSERT_TRUE(cloud_to_frame(c, back.f.get()).ok());
  for (std::uint32_t i = 0; i < 3; ++i) EXPECT_LE(std::abs(back.f->points[i].dt_ns - f.points[i].dt_ns), 256);
}

TEST(RosConvert, ReadsOtherLayoutsBuiltWithIterators) {
  // Ouster-like: FLOAT64 xyz, UINT16 reflectivity, UINT32 t (ns after stamp).
  sensor_msgs::PointCloud2 c = make_cloud(2, {{"x", PointField::FLOAT64}, {"y", PointField::FLOAT64},
                                              {"z", PointField::FLOAT64}, {"reflectivity", PointField::UINT16},
                                              {"t", PointField::UINT32}});
  ByteIt x(c, "x"), y(c, "y"), z(c, "z"), r(c, "reflectivity"), t(c, "t");
  set(x, 1.0); set(y, 2.0); set(z, 3.0); set<std::uint16_t>(r, 300); set<std::uint32_t>(t, 1000);  // 300 clamps to 255
  ++x; ++y; ++z; ++r; ++t;
  set(x, -1.0); set(y, -2.0); set(z, -3.0); set<std::uint16_t>(r, 12); set<std::uint32_t>(t, 50'000'000);
  Frame f;
  ASSERT_TRUE(cloud_to_frame(c, f.f.get()).ok());
  ASSERT_EQ(f.f->count, 2u);
  EXPECT_EQ(f.f->points[0].reflectivity, 255);
  EXPECT_EQ(f.f->points[0].dt_ns, 1000);
  EXPECT_EQ(f.f->points[1].x, -1.0f);
  EXPECT_EQ(f.f->points[1].reflectivity, 12);
  EXPECT_EQ(f.f->points[1].dt_ns, 50'000'000);

  // Velodyne-like: FLOAT32 time in seconds after the stamp.
  sensor_msgs::PointCloud2 v = make_cloud(1, {{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32},
                                              {"z", PointField::FLOAT32}, {"intensity", PointField::FLOAT32},
                                              {"time", PointField::FLOAT32}});
  ByteIt vt(v, "time");
  set(vt, 0.0625f);
  ASSERT_TRUE(cloud_to_frame(v, f.f.get()).ok());
  EXPECT_EQ(f.f->points[0].dt_ns, 62'500'000);
}

TEST(RosConvert, MissingOrBadFieldsNameTopicAndField) {
  Frame f;
  sensor_msgs::PointCloud2 no_i =
      make_cloud(1, {{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32}, {"z", PointField::FLOAT32}});
  ConvertResult r = cloud_to_frame(no_i, f.f.get());
  EXPECT_EQ(r.error, MsgError::kMissingField);
  EXPECT_STREQ(r.field, "intensity");
  const std::string msg = describe(r, "/livox/lidar");
  EXPECT_NE(msg.find("/livox/lidar"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'intensity'"), std::string::npos) << msg;

  sensor_msgs::PointCloud2 no_z =
      make_cloud(1, {{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32}, {"intensity", PointField::FLOAT32}});
  r = cloud_to_frame(no_z, f.f.get());
  EXPECT_EQ(r.error, MsgError::kMissingField);
  EXPECT_STREQ(r.field, "z");

  sensor_msgs::PointCloud2 int_x = make_cloud(
      1, {{"x", PointField::INT16}, {"y", PointField::FLOAT32}, {"z", PointField::FLOAT32}, {"intensity", PointField::UINT8}});
  r = cloud_to_frame(int_x, f.f.get());
  EXPECT_EQ(r.error, MsgError::kBadFieldType);
  EXPECT_STREQ(r.field, "x");

  sensor_msgs::PointCloud2 shortc = make_cloud(
      4, {{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32}, {"z", PointField::FLOAT32}, {"intensity", PointField::UINT8}});
  shortc.data.resize(shortc.data.size() - 1);  // truncated
  r = cloud_to_frame(shortc, f.f.get());
  EXPECT_EQ(r.error, MsgError::kBadLayout);
  EXPECT_STREQ(r.field, "data");

  sensor_msgs::PointCloud2 be = make_cloud(
      1, {{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32}, {"z", PointField::FLOAT32}, {"intensity", PointField::UINT8}});
  be.is_bigendian = true;
  EXPECT_EQ(cloud_to_frame(be, f.f.get()).error, MsgError::kBigEndian);

  // Absolute timestamps in seconds instead of ns: more than 1 s off the stamp -> typed error.
  sensor_msgs::PointCloud2 secs = make_cloud(1, {{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32},
                                                 {"z", PointField::FLOAT32}, {"intensity", PointField::FLOAT32},
                                                 {"timestamp", PointField::FLOAT64}});
  ByteIt ts(secs, "timestamp");
  set(ts, 5.0);  // seconds
  r = cloud_to_frame(secs, f.f.get());
  EXPECT_EQ(r.error, MsgError::kTimeOutOfRange);
  EXPECT_STREQ(r.field, "timestamp");
}

TEST(RosConvert, CapacityAndNonFinitePointsAreCountedNotLost) {
  const std::uint32_t n = static_cast<std::uint32_t>(cap::kMaxScanPoints) + 100;
  sensor_msgs::PointCloud2 c = make_cloud(
      n, {{"x", PointField::FLOAT32}, {"y", PointField::FLOAT32}, {"z", PointField::FLOAT32}, {"intensity", PointField::UINT8}});
  ByteIt x(c, "x");
  for (std::uint32_t i = 0; i < n; ++i, ++x) set(x, (i < 7) ? std::numeric_limits<float>::quiet_NaN() : 1.0f);
  Frame f;
  const ConvertResult r = cloud_to_frame(c, f.f.get());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.invalid_points, 7u);
  EXPECT_EQ(f.f->count, cap::kMaxScanPoints);
  EXPECT_EQ(r.capacity_dropped, 93u);
  EXPECT_EQ(f.f->count + f.f->dropped, n);
}

TEST(RosConvert, OdometryTwistIsInChildFrameAndQuaternionChecked) {
  nav_msgs::Odometry m;
  m.header.stamp = from_ns(2'000'000'001LL);
  m.pose.pose.position.x = 1.0;
  // Yaw +90 deg: body x is world y.
  m.pose.pose.orientation.w = std::sqrt(0.5);
  m.pose.pose.orientation.z = std::sqrt(0.5);
  m.twist.twist.linear.x = 2.0;
  hal::OdometrySample s;
  ASSERT_TRUE(odometry_from_msg(m, TwistFrame::kChild, &s).ok());
  EXPECT_EQ(s.stamp_ns, 2'000'000'001LL);
  EXPECT_NEAR(s.velocity.x(), 0.0, 1e-12);
  EXPECT_NEAR(s.velocity.y(), 2.0, 1e-12);
  ASSERT_TRUE(odometry_from_msg(m, TwistFrame::kParent, &s).ok());
  EXPECT_EQ(s.velocity.x(), 2.0);
  nav_msgs::Odometry back;
  s.velocity = Vec3(0.0, 2.0, 0.0);
  odometry_to_msg(s, "world", "base_link", &back);
  EXPECT_NEAR(back.twist.twist.linear.x, 2.0, 1e-12);  // written in the child frame again
  EXPECT_EQ(back.child_frame_id, "base_link");

  m.pose.pose.orientation.w = 0.5;  // |q| != 1
  const ConvertResult r = odometry_from_msg(m, TwistFrame::kChild, &s);
  EXPECT_EQ(r.error, MsgError::kBadQuaternion);
  EXPECT_STREQ(r.field, "pose.pose.orientation");
  m.pose.pose.orientation.w = std::sqrt(0.5);
  m.pose.pose.position.y = std::nan("");
  EXPECT_EQ(odometry_from_msg(m, TwistFrame::kChild, &s).error, MsgError::kNonFinite);
}

TEST(RosConvert, ImuRejectsNonFinite) {
  sensor_msgs::Imu m;
  m.angular_velocity.z = 0.5;
  m.linear_acceleration.z = 9.81;
  hal::ImuSample s;
  ASSERT_TRUE(imu_from_msg(m, &s).ok());
  EXPECT_EQ(s.gyro.z(), 0.5);
  m.linear_acceleration.y = std::numeric_limits<double>::infinity();
  const ConvertResult r = imu_from_msg(m, &s);
  EXPECT_EQ(r.error, MsgError::kNonFinite);
  EXPECT_STREQ(r.field, "linear_acceleration");
}
