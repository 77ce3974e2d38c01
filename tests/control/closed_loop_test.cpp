// Closed loop: QuadrotorModel + SE(3) controller + mixer. Oracle: the hover equilibrium
// (analytic). The MPC + estimator figure eight is in figure_eight_test.cpp.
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

Eigen::Quaterniond rpy(double r, double p, double y) {
  return Eigen::AngleAxisd(y, Vec3::UnitZ()) * Eigen::AngleAxisd(p, Vec3::UnitY()) * Eigen::AngleAxisd(r, Vec3::UnitX());
}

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

TEST(ClosedLoop, HoverFromTiltedStartConverges) {
  const double starts[][3] = {{0.5, -0.35, 0.5}, {-0.6, 0.0, -2.0}, {0.2, 0.6, 3.0}};
  for (const auto& st : starts) {
    Loop loop;
    QuadrotorState x0;
    x0.q = rpy(st[0], st[1], st[2]);
    x0.w = Vec3(1.0, -0.5, 0.3);
    x0.rotor.fill(loop.model.hover_command());
    loop.model.reset(x0);
    Se3Reference ref;  // hover at the origin, heading 0
    double min_z = 0.0;
    for (int k = 0; k < 5 * 400; ++k) {
      loop.step(ref, loop.truth());
      min_z = std::min(min_z, loop.model.state().p.z());
    }
    const QuadrotorState& x = loop.model.state();
    EXPECT_LT(x.p.norm(), 0.02);
    EXPECT_LT(x.v.norm(), 0.01);
    EXPECT_LT(x.w.norm(), 0.01);
    const Vec3 b3 = x.q * Vec3::UnitZ();
    EXPECT_LT(std::acos(std::clamp(b3.z(), -1.0, 1.0)), 0.2 * M_PI / 180.0);
    const Vec3 b1 = x.q * Vec3::UnitX();
    EXPECT_LT(std::fabs(std::atan2(b1.y(), b1.x())), 0.2 * M_PI / 180.0);
    EXPECT_GT(min_z, -1.5) << "recovery altitude loss";
  }
}

TEST(ClosedLoop, Se3BadInputIsTyped) {
  Se3Controller se3;
  ASSERT_EQ(se3.configure(Se3Params{}), Se3Status::kOk);
  Se3Reference ref;
  ref.p.x() = std::nan("");
  Se3Output out;
  EXPECT_EQ(se3.update(ref, Se3State{}, out), Se3Status::kBadInput);
  EXPECT_NEAR(out.thrust, 2.0 * 9.81, 1e-12);
  EXPECT_EQ(out.torque.norm(), 0.0);
  // a 90 deg horizontal acceleration request is tilt-limited
  Se3Reference hard;
  hard.a = Vec3(30.0, 0.0, 0.0);
  EXPECT_EQ(se3.update(hard, Se3State{}, out), Se3Status::kLimited);
  EXPECT_TRUE(out.tilt_limited);
  const Vec3 b3d = out.q_desired * Vec3::UnitZ();
  EXPECT_NEAR(std::acos(b3d.z()), 0.6, 1e-9);
}

}  // namespace
