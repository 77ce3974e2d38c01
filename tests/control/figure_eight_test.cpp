// Closed loop: QuadrotorModel + MPC + SE(3) controller + mixer + Mahony estimator on a figure
// eight. Oracle: the closed-form curve and the model's true attitude. Host-only (label unit):
// ~10 s CPU in Debug+ASan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "irbl/control/mixer.hpp"
#include "irbl/control/mpc_tracker.hpp"
#include "irbl/control/quadrotor_model.hpp"
#include "irbl/control/se3_controller.hpp"
#include "irbl/estimation/mahony_filter.hpp"

namespace {

using namespace irbl::control;
using irbl::Vec3;
constexpr double kAttDt = 1.0 / 400.0;

struct Loop {
  QuadrotorModel model;
  Se3Controller se3;
  Mixer mixer;
  Loop() {
    EXPECT_EQ(model.configure(QuadrotorParams{}), ModelStatus::kOk);
    EXPECT_EQ(se3.configure(Se3Params{}), Se3Status::kOk);
    EXPECT_EQ(mixer.configure(QuadrotorParams{}.geometry), MixerStatus::kOk);
  }
  void step(const Se3Reference& ref, const Se3State& est) {
    Se3Output out;
    const Se3Status s = se3.update(ref, est, out);
    ASSERT_NE(s, Se3Status::kBadInput);
    MixerOutput mo;
    ASSERT_NE(mixer.mix(out.thrust, out.torque, mo), MixerStatus::kBadInput);
    ASSERT_EQ(model.step(kAttDt, std::span<const double>(mo.command.data(), mo.count)), ModelStatus::kOk);
  }
  Se3State truth() const {
    const QuadrotorState& x = model.state();
    return Se3State{x.p, x.v, x.q, x.w};
  }
};

// Figure eight x = 3 sin(w t), y = 1.5 sin(2 w t), z = 2 + 0.5 sin(w t), period 20 s (peak speed
// ~1.4 m/s). MPC at 100 Hz tracks the curve point 1.0 s ahead; the attitude loop at 400 Hz runs
// SE(3) on the Mahony estimate (IMU with gyro bias + odometry attitude at 30 Hz) and true
// position/velocity. Stated bounds after a 6 s transient:
//   |p - p_ref(MPC)| <= 0.10 m (SE(3) tracking), distance to the curve <= 0.3 m, attitude error <= 2 deg (20 s after the transient).
TEST(ClosedLoopFigureEight, MpcSe3TracksFigureEight) {
  Loop loop;
  auto mpc = std::make_unique<MpcTracker<>>();
  ASSERT_EQ(mpc->configure(MpcConfig{}), MpcStatus::kOk);
  auto cmd = std::make_unique<MpcCommand<irbl::cap::kMpcHorizon>>();
  irbl::estimation::MahonyFilter ahrs;
  ASSERT_EQ(ahrs.configure(irbl::estimation::MahonyConfig{}), irbl::estimation::EstimatorStatus::kOk);
  const double w = 2.0 * M_PI / 20.0;
  auto curve = [w](double t) { return Vec3(3.0 * std::sin(w * t), 1.5 * std::sin(2.0 * w * t), 2.0 + 0.5 * std::sin(w * t)); };
  QuadrotorState x0;
  x0.p = curve(0.0);
  x0.rotor.fill(loop.model.hover_command());
  loop.model.reset(x0);
  ahrs.reset(Eigen::Quaterniond::Identity());
  const Vec3 gyro_bias(0.02, -0.015, 0.01);
  MpcState ms;
  ms.p = x0.p;
  double max_track = 0.0, max_curve = 0.0, max_att = 0.0;
  for (int k = 0; k < 26 * 400; ++k) {
    const double t = k * kAttDt;
    if (k % 4 == 0) {
      MpcTarget tg;
      tg.p = curve(t + 1.0);
      const Vec3 d = curve(t + 1.0) - curve(t + 0.9);
      tg.heading = std::atan2(d.y(), d.x());
      const MpcStatus s = mpc->solve(ms, tg, *cmd);
      ASSERT_TRUE(s == MpcStatus::kOk || s == MpcStatus::kRecovered) << to_string(s);
      ms = cmd->next_state();
    }
    // reference inside the 10 ms MPC period: propagate the current node with its jerk
    const double tau = (k % 4) * kAttDt;
    Se3Reference ref;
    for (std::size_t c = 0; c < 3; ++c) {
      const MpcAxisState xa = mpc_propagate(MpcAxisState{cmd->now[c].p, cmd->now[c].v, cmd->now[c].a}, cmd->now[c].j, tau);
      ref.p[static_cast<Eigen::Index>(c)] = xa.p;
      ref.v[static_cast<Eigen::Index>(c)] = xa.v;
      ref.a[static_cast<Eigen::Index>(c)] = xa.a;
      ref.j[static_cast<Eigen::Index>(c)] = cmd->now[c].j;
    }
    ref.heading = cmd->now[3].p + cmd->now[3].v * tau;
    ref.heading_rate = cmd->now[3].v;
    // estimator
    const ImuSample imu = loop.model.imu();
    (void)ahrs.update_imu(imu.gyro + gyro_bias, imu.accel, kAttDt);
    if (k % 13 == 0) (void)ahrs.update_odometry(loop.model.state().q, 13 * kAttDt);
    Se3State est = loop.truth();
    est.q = ahrs.attitude();
    est.w = ahrs.angular_velocity();
    loop.step(ref, est);
    if (t > 6.0) {
      const QuadrotorState& x = loop.model.state();
      max_track = std::max(max_track, (x.p - ref.p).norm());
      if (k % 40 == 0) {
        double dmin = 1e9;
        for (int i = 0; i < 2000; ++i) dmin = std::min(dmin, (x.p - curve(i * 0.01)).norm());
        max_curve = std::max(max_curve, dmin);
      }
      max_att = std::max(max_att, 2.0 * std::asin(std::min(1.0, (x.q.conjugate() * ahrs.attitude()).vec().norm())));
    }
  }
  std::printf("figure eight: max |p - p_ref| %.3f m, max distance to curve %.3f m, max attitude error %.3f deg\n",
              max_track, max_curve, max_att * 180.0 / M_PI);
  EXPECT_LE(max_track, 0.10);
  EXPECT_LE(max_curve, 0.3);
  EXPECT_LE(max_att, 2.0 * M_PI / 180.0);
}

}  // namespace
