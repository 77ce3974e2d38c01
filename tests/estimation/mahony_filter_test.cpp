// Mahony filter vs the true attitude of a simulated rotating body (the truth is integrated at
// 1.6 kHz with the exact exponential map; the filter sees 400 Hz gyro with a constant bias plus
// white noise and the accelerometer's specific force; odometry attitude at 30 Hz with noise).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "alloc_guard.hpp"
#include "irbl/estimation/mahony_filter.hpp"

namespace {

using irbl::Vec3;
using irbl::estimation::EstimatorStatus;
using irbl::estimation::MahonyConfig;
using irbl::estimation::MahonyFilter;
using irbl::estimation::quaternion_exp;
using irbl::estimation::quaternion_log;

Vec3 body_rate(double t) { return Vec3(0.6 * std::sin(0.7 * t), 0.5 * std::cos(0.45 * t), 0.3 + 0.2 * std::sin(0.3 * t)); }

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return quaternion_log(a.conjugate() * b).norm();
}

struct Result {
  double max_att_err = 0.0;       // after the transient
  double max_tilt_err = 0.0;      // gravity direction error
  Vec3 bias_err = Vec3::Zero();
};

Result run(bool with_odometry, std::uint64_t allocs_budget_check, std::uint64_t& allocs) {
  MahonyFilter f;
  EXPECT_EQ(f.configure(MahonyConfig{}), EstimatorStatus::kOk);
  const Vec3 bias(0.03, -0.02, 0.015);
  std::mt19937 rng(42);
  std::normal_distribution<double> gyro_noise(0.0, 0.003), acc_noise(0.0, 0.05), odo_noise(0.0, 0.004);
  Eigen::Quaterniond q_true = Eigen::AngleAxisd(0.3, Vec3::UnitX()) * Eigen::AngleAxisd(-0.2, Vec3::UnitY()) *
                              Eigen::Quaterniond::Identity();
  f.reset(Eigen::Quaterniond::Identity());  // 0.36 rad initial error
  const int sub = 4;
  const double dt = 1.0 / 400.0;
  Result r;
  irbl::test::AllocGuard guard;
  for (int k = 0; k < 400 * 60; ++k) {
    const double t = k * dt;
    for (int s = 0; s < sub; ++s) {
      const double ts = t + (s + 0.5) * dt / sub;
      q_true = (q_true * quaternion_exp(body_rate(ts) * dt / sub)).normalized();
    }
    const Vec3 gyro = body_rate(t + dt) + bias + Vec3(gyro_noise(rng), gyro_noise(rng), gyro_noise(rng));
    const Vec3 acc = q_true.conjugate() * Vec3(0.0, 0.0, 9.81) + Vec3(acc_noise(rng), acc_noise(rng), acc_noise(rng));
    EXPECT_NE(f.update_imu(gyro, acc, dt), EstimatorStatus::kBadInput);
    if (with_odometry && k % 13 == 0) {
      const Eigen::Quaterniond q_odo =
          q_true * quaternion_exp(Vec3(odo_noise(rng), odo_noise(rng), odo_noise(rng)));
      EXPECT_EQ(f.update_odometry(q_odo, 13 * dt), EstimatorStatus::kOk);
    }
    if (t > 40.0) {
      r.max_att_err = std::max(r.max_att_err, angle_between(q_true, f.attitude()));
      const Vec3 g_true = q_true.conjugate() * Vec3::UnitZ();
      const Vec3 g_est = f.attitude().conjugate() * Vec3::UnitZ();
      r.max_tilt_err = std::max(r.max_tilt_err, std::acos(std::clamp(g_true.dot(g_est), -1.0, 1.0)));
    }
  }
  allocs = guard.allocations();
  (void)allocs_budget_check;
  r.bias_err = f.gyro_bias() - bias;
  return r;
}

TEST(MahonyFilter, WithOdometryTracksTrueAttitudeAndBias) {
  std::uint64_t allocs = 1;
  const Result r = run(true, 0, allocs);
  std::printf("with odometry: max attitude error %.3f deg, bias error %.4f rad/s\n", r.max_att_err * 180 / M_PI,
              r.bias_err.norm());
  EXPECT_LT(r.max_att_err, 1.0 * M_PI / 180.0);
  EXPECT_LT(r.bias_err.norm(), 0.004);
  EXPECT_EQ(allocs, 0u);
}

// IMU only: yaw is not observable from gravity, the tilt (gravity direction) is; the rotating
// body makes every body-axis bias component observable over time.
TEST(MahonyFilter, ImuOnlyTracksGravityDirection) {
  std::uint64_t allocs = 1;
  const Result r = run(false, 0, allocs);
  std::printf("imu only: max tilt error %.3f deg, bias error %.4f rad/s\n", r.max_tilt_err * 180 / M_PI,
              r.bias_err.norm());
  EXPECT_LT(r.max_tilt_err, 1.5 * M_PI / 180.0);
  EXPECT_LT(r.bias_err.norm(), 0.01);
}

TEST(MahonyFilter, BadInputIgnored) {
  MahonyFilter f;
  ASSERT_EQ(f.configure(MahonyConfig{}), EstimatorStatus::kOk);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
  f.reset(q0);
  EXPECT_EQ(f.update_imu(Vec3(std::nan(""), 0, 0), Vec3(0, 0, 9.81), 0.0025), EstimatorStatus::kBadInput);
  EXPECT_EQ(f.update_imu(Vec3::Zero(), Vec3(0, 0, 9.81), -1.0), EstimatorStatus::kBadInput);
  EXPECT_EQ(f.update_odometry(Eigen::Quaterniond(0, 0, 0, 0), 0.03), EstimatorStatus::kBadInput);
  EXPECT_LT(angle_between(f.attitude(), q0), 1e-12);
  EXPECT_EQ(f.update_imu(Vec3::Zero(), Vec3(0, 0, 30.0), 0.0025), EstimatorStatus::kAccelRejected);
}

// Without the IMU: the attitude is the odometry's and the rate its finite difference; a body
// turning at a constant rate w gives q_k = q0 exp(w k dt), so the filter must return w exactly
// (to rounding), and coast() must continue the same rotation.
TEST(MahonyFilter, FollowsTheOdometryWithoutTheImuAndCoastsAtItsRate) {
  MahonyFilter f;
  ASSERT_EQ(f.configure(MahonyConfig{}), EstimatorStatus::kOk);
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  const Vec3 bias(0.01, -0.02, 0.005);
  f.reset(q0, bias);
  const Vec3 w(0.4, -0.2, 0.9);
  const double dt = 0.01;
  for (int k = 1; k <= 50; ++k) {
    const Eigen::Quaterniond qk = q0 * quaternion_exp(w * (k * dt));
    ASSERT_EQ(f.follow_odometry(qk, dt), EstimatorStatus::kOk);
    EXPECT_LT(angle_between(f.attitude(), qk), 1e-12);
    EXPECT_LT((f.angular_velocity() - w).norm(), 1e-9) << k;
  }
  EXPECT_LT((f.gyro_bias() - bias).norm(), 1e-15) << "the bias waits for the IMU";
  const Eigen::Quaterniond q50 = f.attitude();
  f.coast(0.25);
  EXPECT_LT(angle_between(f.attitude(), q50 * quaternion_exp(w * 0.25)), 1e-12);
  EXPECT_EQ(f.follow_odometry(Eigen::Quaterniond(0, 0, 0, 0), dt), EstimatorStatus::kBadInput);
  EXPECT_EQ(f.follow_odometry(q0, 0.0), EstimatorStatus::kBadInput);
}

// Gyro only: the integration of gyro - bias, with no pull toward the accelerometer's "up" (a
// tilted multirotor's specific force is along its own z axis, which that pull would call level).
TEST(MahonyFilter, GyroOnlyIntegratesWithoutTheAccelerometer) {
  MahonyFilter g, with_accel;
  ASSERT_EQ(g.configure(MahonyConfig{}), EstimatorStatus::kOk);
  ASSERT_EQ(with_accel.configure(MahonyConfig{}), EstimatorStatus::kOk);
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.1, Vec3::UnitX()));
  const Vec3 bias(0.0, 0.0, 0.02);
  g.reset(tilted, bias);
  with_accel.reset(tilted, bias);
  const Vec3 gyro = Vec3(0.0, 0.0, 0.5) + bias;
  const Vec3 thrust_axis(0.0, 0.0, 9.81);  // what the accelerometer of a multirotor reads
  for (int k = 0; k < 400; ++k) {
    ASSERT_EQ(g.update_gyro(gyro, 0.0025), EstimatorStatus::kOk);
    (void)with_accel.update_imu(gyro, thrust_axis, 0.0025);
  }
  const Eigen::Quaterniond truth = tilted * quaternion_exp(Vec3(0.0, 0.0, 0.5));
  EXPECT_LT(angle_between(g.attitude(), truth), 1e-9);
  EXPECT_GT(angle_between(with_accel.attitude(), truth), 0.05) << "the accelerometer pulled the estimate level";
  EXPECT_EQ(g.update_gyro(Vec3(std::nan(""), 0, 0), 0.0025), EstimatorStatus::kBadInput);
}

}  // namespace
