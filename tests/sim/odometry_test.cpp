// Odometry error model: perfect mode is the truth; drift grows as sigma sqrt(T) (random walk).
#include <gtest/gtest.h>

#include <cmath>

#include "irbl/models/odometry_sim.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::models;

TEST(OdometrySim, PerfectIsTruth) {
  OdometryConfig cfg;
  cfg.perfect = true;
  OdometrySim odo(cfg);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  for (int k = 0; k < 100; ++k) {
    const OdometryEstimate e = odo.measure(Vec3(k, 2, 3), Vec3(1, 0, 0), q, 0.01);
    EXPECT_EQ(e.position, Vec3(k, 2, 3));
    EXPECT_EQ(e.velocity, Vec3(1, 0, 0));
    EXPECT_TRUE(e.orientation.isApprox(q));
  }
}

TEST(OdometrySim, DriftIsARandomWalkOfTheConfiguredRate) {
  // After T seconds the bias per axis has standard deviation position_drift * sqrt(T).
  const double T = 50.0, dt = 0.05, drift = 0.01;
  const int runs = 400;
  double s2 = 0.0, y2 = 0.0;
  for (int r = 0; r < runs; ++r) {
    OdometryConfig cfg;
    cfg.position_drift = drift;
    cfg.yaw_drift = 0.001;
    cfg.seed = static_cast<std::uint64_t>(r + 1);
    OdometrySim odo(cfg);
    for (int k = 0; k < static_cast<int>(T / dt); ++k) (void)odo.measure(Vec3::Zero(), Vec3::Zero(), Eigen::Quaterniond::Identity(), dt);
    s2 += odo.position_bias().x() * odo.position_bias().x();
    y2 += odo.yaw_bias() * odo.yaw_bias();
  }
  EXPECT_NEAR(std::sqrt(s2 / runs), drift * std::sqrt(T), 0.12 * drift * std::sqrt(T));
  EXPECT_NEAR(std::sqrt(y2 / runs), 0.001 * std::sqrt(T), 0.12 * 0.001 * std::sqrt(T));
}

}  // namespace
