// The synthesiser's smooth trajectory against a motion with known derivatives: a level turn
// (1 m/s forward, 0.5 rad/s yaw, as hil/captures/gen_trajectory.py writes it) sampled at 100 Hz.
// The spline goes through every row, and its velocity, acceleration and body rate match the
// motion's own everywhere, ends included.
#include "smooth_trajectory.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "trajectory_csv.hpp"

using irbl::app::SmoothState;
using irbl::app::SmoothTrajectory;
using irbl::app::Trajectory;

namespace {
constexpr double kV = 1.0, kW = 0.5;
Eigen::Vector3d pos(double t) { return {-15.0 + kV * std::sin(kW * t) / kW, kV * (1.0 - std::cos(kW * t)) / kW, 1.5}; }
Eigen::Vector3d vel(double t) { return {kV * std::cos(kW * t), kV * std::sin(kW * t), 0}; }
Eigen::Vector3d acc(double t) { return {-kV * kW * std::sin(kW * t), kV * kW * std::cos(kW * t), 0}; }
}  // namespace

TEST(SmoothTrajectory, LevelTurnDerivativesMatchTheMotion) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("irbl-turn-" + std::to_string(getpid()) + ".csv")).string();
  {
    std::ofstream out(path);
    out << "t,x,y,z,qw,qx,qy,qz\n";
    char line[200];
    for (int k = 0; k <= 120; ++k) {
      const double t = 0.01 * k;
      const Eigen::Vector3d p = pos(t);
      std::snprintf(line, sizeof line, "%.2f,%.9f,%.9f,%.9f,%.12f,0,0,%.12f\n", t, p.x(), p.y(), p.z(),
                    std::cos(kW * t / 2), std::sin(kW * t / 2));
      out << line;
    }
  }
  Trajectory traj;
  std::string err;
  ASSERT_TRUE(traj.load(path, &err)) << err;
  std::filesystem::remove(path);
  SmoothTrajectory s;
  ASSERT_TRUE(s.build(traj, &err)) << err;
  for (const auto& row : traj.samples()) {
    const SmoothState st = s.at(row.t);
    EXPECT_NEAR((st.p - row.p).norm(), 0.0, 1e-9) << row.t;
    EXPECT_NEAR(st.q.angularDistance(row.q), 0.0, 1e-9) << row.t;
  }
  double worst_v = 0, worst_a = 0, worst_w = 0, worst_p = 0;
  for (int k = 0; k <= 1200; ++k) {  // every 1 ms, between the rows too
    const double t = 0.001 * k;
    const SmoothState st = s.at(t);
    worst_p = std::max(worst_p, (st.p - pos(t)).norm());
    worst_v = std::max(worst_v, (st.v - vel(t)).norm());
    worst_a = std::max(worst_a, (st.a - acc(t)).norm());
    worst_w = std::max(worst_w, (st.w_body - Eigen::Vector3d(0, 0, kW)).norm());
  }
  std::printf("level turn: worst p %.3g m, v %.3g m/s, a %.3g m/s^2, w %.3g rad/s\n", worst_p, worst_v, worst_a,
              worst_w);
  EXPECT_LT(worst_p, 1e-8);
  EXPECT_LT(worst_v, 1e-6);
  EXPECT_LT(worst_a, 1e-4);  // the rows carry 1e-9 m: their curvature is good to about 1e-5 m/s^2
  EXPECT_LT(worst_w, 1e-5);
  EXPECT_FALSE(s.build(Trajectory{}, &err)) << "no rows";
}
