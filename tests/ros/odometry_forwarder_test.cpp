// body_odometry() on analytic cases: a body spinning in place with the LiDAR on a lever arm (the
// body's velocity must come out zero), the mount rotation undone, the world transform applied;
// parse_transform's angle order and refusals.
#include "odometry_forwarder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using irbl::Vec3;
using irbl::rosapp::BodyOdometry;
using irbl::rosapp::RigidTransform;
using irbl::rosapp::SensorOdometry;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(OdometryForwarder, SpinningBodyWithALeverArmStandsStill) {
  // The body sits at (1, 2, 3) yawing at 0.8 rad/s; the LiDAR is 0.3 m ahead and 0.1 m up, pitched 20 deg down.
  RigidTransform mount;
  mount.t = Vec3(0.3, 0.0, 0.1);
  mount.q = Eigen::Quaterniond(Eigen::AngleAxisd(20.0 * kDeg, Vec3::UnitY()));
  const Eigen::Quaterniond q_wb(Eigen::AngleAxisd(0.7, Vec3::UnitZ()));
  const Vec3 p_wb(1.0, 2.0, 3.0), w_body(0.0, 0.0, 0.8);
  SensorOdometry s;
  s.attitude = q_wb * mount.q;
  s.position = p_wb + q_wb * mount.t;
  s.velocity = (q_wb * w_body).cross(q_wb * mount.t);  // the arm's tip moves on its circle
  s.angular_rate = mount.q.conjugate() * w_body;
  const BodyOdometry b = irbl::rosapp::body_odometry(s, mount, RigidTransform{});
  EXPECT_NEAR((b.position - p_wb).norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.attitude.angularDistance(q_wb), 0.0, 1e-12);
  EXPECT_NEAR(b.velocity.norm(), 0.0, 1e-12) << b.velocity.transpose();
  EXPECT_NEAR((b.angular_rate - w_body).norm(), 0.0, 1e-12);
}

TEST(OdometryForwarder, WorldTransformMovesPoseAndVelocity) {
  RigidTransform world;
  world.t = Vec3(10.0, 0.0, -1.0);
  world.q = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()));
  SensorOdometry s;
  s.position = Vec3(1.0, 0.0, 0.0);
  s.velocity = Vec3(2.0, 0.0, 0.0);
  const BodyOdometry b = irbl::rosapp::body_odometry(s, RigidTransform{}, world);
  EXPECT_NEAR((b.position - Vec3(10.0, 1.0, -1.0)).norm(), 0.0, 1e-12);  // x of the odometry is y of the mission
  EXPECT_NEAR((b.velocity - Vec3(0.0, 2.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.attitude.angularDistance(world.q), 0.0, 1e-12);
}

TEST(OdometryForwarder, TransformTextIsRollPitchYawInDegrees) {
  RigidTransform t;
  ASSERT_TRUE(irbl::rosapp::parse_transform("1,2,3,10,20,30", &t));
  EXPECT_EQ(t.t, Vec3(1.0, 2.0, 3.0));
  const Eigen::Quaterniond want = Eigen::AngleAxisd(30 * kDeg, Vec3::UnitZ()) *
                                  Eigen::AngleAxisd(20 * kDeg, Vec3::UnitY()) *
                                  Eigen::AngleAxisd(10 * kDeg, Vec3::UnitX());
  EXPECT_NEAR(t.q.angularDistance(want), 0.0, 1e-12);
  // Rz Ry Rx: the x axis under (0, 90, 0) points down.
  ASSERT_TRUE(irbl::rosapp::parse_transform("0,0,0,0,90,0", &t));
  EXPECT_NEAR((t.q * Vec3::UnitX() - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
  for (const char* bad : {"", "1,2,3", "1,2,3,4,5,6,7", "1,2,3,4,5,x", "nan,0,0,0,0,0", "1,2,3,4,5,6 "}) {
    EXPECT_FALSE(irbl::rosapp::parse_transform(bad, &t)) << bad;
  }
}

TEST(OdometryForwarder, RefusesBadAddressesAndKeys) {
  irbl::rosapp::OdometryForwarder f;
  EXPECT_NE(f.open("127.0.0.1", "", ""), "");
  EXPECT_NE(f.open("127.0.0.1:0", "", ""), "");
  EXPECT_NE(f.open("127.0.0.1:70000", "", ""), "");
  EXPECT_NE(f.open("host:7400", "", ""), "");
  irbl::rosapp::OdometryForwarder g;
  EXPECT_NE(g.open("127.0.0.1:7400", "1.2.3", ""), "");
  irbl::rosapp::OdometryForwarder h;
  EXPECT_NE(h.open("127.0.0.1:7400", "", "/nonexistent/odom.key"), "");
}

}  // namespace
