// Mixer: round trip against an independent physical sum (r x F + reaction torque), saturation
// priorities, ESC command encoding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Geometry>

#include "irbl/control/mixer.hpp"

namespace {

using namespace irbl::control;
using irbl::Vec3;

// Oracle: thrust and torque of per-motor thrusts, summed physically.
void physical(const MotorGeometry& g, const MixerOutput& o, double& t, Vec3& tau) {
  t = 0.0;
  tau.setZero();
  for (std::size_t i = 0; i < g.count; ++i) {
    const Vec3 r(g.motor[i].x, g.motor[i].y, 0.0);
    tau += r.cross(Vec3(0.0, 0.0, o.thrust[i])) + Vec3(0.0, 0.0, g.motor[i].spin * g.torque_coefficient * o.thrust[i]);
    t += o.thrust[i];
  }
}

TEST(Mixer, RoundTripWhenUnsaturated) {
  for (int layout = 0; layout < 2; ++layout) {
    MotorGeometry g = MotorGeometry::quad_x(0.25, 12.0, 0.016);
    if (layout == 1) {  // hexa X
      g.count = 6;
      for (std::size_t i = 0; i < 6; ++i) {
        const double ang = M_PI / 6.0 + static_cast<double>(i) * M_PI / 3.0;
        g.motor[i] = {0.3 * std::cos(ang), 0.3 * std::sin(ang), i % 2 == 0 ? 1.0 : -1.0};
      }
    }
    Mixer mixer;
    ASSERT_EQ(mixer.configure(g), MixerStatus::kOk);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    int checked = 0;
    for (int k = 0; k < 2000; ++k) {
      const double t = static_cast<double>(g.count) * 6.0 + 4.0 * uni(rng);
      const Vec3 tau(0.5 * uni(rng), 0.5 * uni(rng), 0.1 * uni(rng));
      MixerOutput o;
      const MixerStatus s = mixer.mix(t, tau, o);
      ASSERT_EQ(s, MixerStatus::kOk);
      double t2 = 0.0;
      Vec3 tau2;
      physical(g, o, t2, tau2);
      EXPECT_NEAR(t2, t, 1e-9);
      EXPECT_LT((tau2 - tau).norm(), 1e-9);
      // ESC encoding round trip
      for (std::size_t i = 0; i < g.count; ++i) {
        EXPECT_NEAR(mixer.thrust_of_command(o.command[i]), o.thrust[i], 1e-9);
        EXPECT_NEAR(o.raw[i], o.command[i] * 8191.0, 0.5 + 1e-9);
        EXPECT_GE(o.raw[i], 0);
        EXPECT_LE(o.raw[i], 8191);
      }
      ++checked;
    }
    EXPECT_EQ(checked, 2000);
  }
}

TEST(Mixer, SaturationKeepsRollPitchThenYawThenThrust) {
  const MotorGeometry g = MotorGeometry::quad_x(0.25, 12.0, 0.016);
  Mixer mixer;
  ASSERT_EQ(mixer.configure(g), MixerStatus::kOk);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double t = 48.0 * (0.5 + 0.5 * uni(rng));
    const Vec3 tau(4.0 * uni(rng), 4.0 * uni(rng), 0.8 * uni(rng));
    MixerOutput o;
    const MixerStatus s = mixer.mix(t, tau, o);
    ASSERT_TRUE(s == MixerStatus::kOk || s == MixerStatus::kSaturated);
    double ta = 0.0;
    Vec3 taua;
    physical(g, o, ta, taua);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_GE(o.thrust[i], g.thrust_min - 1e-12);
      EXPECT_LE(o.thrust[i], g.thrust_max + 1e-12);
    }
    // roll/pitch: same direction (scaled by roll_pitch_scale), signs kept
    EXPECT_NEAR(taua.x(), o.roll_pitch_scale * tau.x(), 1e-6);
    EXPECT_NEAR(taua.y(), o.roll_pitch_scale * tau.y(), 1e-6);
    if (std::fabs(tau.x()) > 1e-3) {
      EXPECT_EQ(std::signbit(taua.x()), std::signbit(tau.x()));
    }
    if (std::fabs(tau.y()) > 1e-3) {
      EXPECT_EQ(std::signbit(taua.y()), std::signbit(tau.y()));
    }
    EXPECT_NEAR(taua.z(), o.yaw_scale * tau.z(), 1e-6);
    // priority: torque is only reduced when the motors span the whole [f_min, f_max] range
    // (no collective shift could make more room), roll/pitch before yaw
    if (o.roll_pitch_scale < 1.0 || o.yaw_scale < 1.0) {
      double fmax = 0.0, fmin = 1e9;
      for (std::size_t i = 0; i < 4; ++i) {
        fmax = std::max(fmax, o.thrust[i]);
        fmin = std::min(fmin, o.thrust[i]);
      }
      EXPECT_NEAR(fmax, g.thrust_max, 1e-6);
      EXPECT_NEAR(fmin, g.thrust_min, 1e-6);
    }
    if (o.roll_pitch_scale < 1.0) {
      // with yaw removed, the scaled roll/pitch alone must also fill the range (yaw had lower priority)
      MixerOutput rp_only;
      (void)mixer.mix(t, Vec3(tau.x(), tau.y(), 0.0), rp_only);
      EXPECT_NEAR(rp_only.roll_pitch_scale, o.roll_pitch_scale, 1e-6);
    }
    // the thrust is kept unless it was the one that moved
    if (!o.thrust_limited) {
      EXPECT_NEAR(ta, t, 1e-6);
    }
  }
}

TEST(Mixer, RollPitchFullWhenOnlyThrustMustGiveWay) {
  const MotorGeometry g = MotorGeometry::quad_x(0.25, 12.0, 0.016);
  Mixer mixer;
  ASSERT_EQ(mixer.configure(g), MixerStatus::kOk);
  MixerOutput o;
  // full thrust + moderate roll torque: roll kept in full, thrust reduced
  EXPECT_EQ(mixer.mix(48.0, Vec3(1.0, 0.0, 0.0), o), MixerStatus::kSaturated);
  EXPECT_DOUBLE_EQ(o.roll_pitch_scale, 1.0);
  EXPECT_TRUE(o.thrust_limited);
  EXPECT_NEAR(o.achieved_torque.x(), 1.0, 1e-9);
  EXPECT_LT(o.achieved_thrust, 48.0);
}

TEST(Mixer, BadInputGivesIdle) {
  Mixer mixer;
  MixerOutput o;
  EXPECT_EQ(mixer.mix(10.0, Vec3::Zero(), o), MixerStatus::kBadConfig);
  ASSERT_EQ(mixer.configure(MotorGeometry::quad_x(0.25, 12.0, 0.016)), MixerStatus::kOk);
  EXPECT_EQ(mixer.mix(std::numeric_limits<double>::quiet_NaN(), Vec3::Zero(), o), MixerStatus::kBadInput);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(o.thrust[i], 0.3, 1e-12);
  MotorGeometry degenerate = MotorGeometry::quad_x(0.25, 12.0, 0.016);
  for (auto& m : degenerate.motor) m.spin = 1.0;  // no yaw authority
  EXPECT_EQ(mixer.configure(degenerate), MixerStatus::kBadConfig);
}

}  // namespace
