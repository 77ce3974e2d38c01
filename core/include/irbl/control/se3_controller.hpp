#pragma once
// Geometric tracking controller on SE(3) (Lee, Leok, McClamroch, CDC 2010), frames ENU / FLU.
//   force   F = -k_p e_p - k_v e_v + m (a_ref + g e3)        (e_p = p - p_ref, e_v = v - v_ref)
//   tilt    the angle of F from e3 is limited to max_tilt (horizontal part scaled down), F_z >= a
//           small positive floor, so the vehicle never commands an inverted attitude;
//   thrust  T = F . R e3, clamped to [thrust_min, thrust_max];
//   attitude b3d = F/|F|, b1c = (cos psi, sin psi, 0), b2d = b3d x b1c / |.|, b1d = b2d x b3d;
//   feed-forward w_d from the reference jerk: h = m/|F| (j - (b3d.j) b3d),
//           w_d = (-h.b2d, h.b1d, psi_rate * (e3.b3d))  (Mellinger-Kumar);
//   torque  M = -k_R e_R - k_w e_w + w x J w,  e_R = 1/2 vee(Rd'R - R'Rd), e_w = w - R'Rd w_d.
// Runs at the attitude rate (400 Hz) on the latest MPC reference.
#include <cstdint>

#include <Eigen/Geometry>

#include "irbl/geometry/types.hpp"

namespace irbl::control {

struct Se3Gains {
  Vec3 k_p = Vec3(18.0, 18.0, 22.0);   ///< N/m   (per axis, world)
  Vec3 k_v = Vec3(12.0, 12.0, 14.0);   ///< N s/m
  Vec3 k_r = Vec3(4.9, 4.9, 1.4);      ///< N m/rad (body)
  Vec3 k_w = Vec3(0.60, 0.60, 0.48);   ///< N m s/rad
};

struct Se3Params {
  double mass = 2.0;
  Vec3 inertia = Vec3(0.0217, 0.0217, 0.040);
  double gravity = 9.81;
  double max_tilt = 0.6;        ///< rad (~34 deg)
  double thrust_min = 2.0;      ///< N collective
  double thrust_max = 44.0;     ///< N collective (leave ~8% of 48 N for attitude)
  Se3Gains gains{};
};

struct Se3Reference {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 a = Vec3::Zero();
  Vec3 j = Vec3::Zero();
  double heading = 0.0;
  double heading_rate = 0.0;
};

struct Se3State {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< body to world
  Vec3 w = Vec3::Zero();                                  ///< body rates
};

struct Se3Output {
  double thrust = 0.0;              ///< N collective along body z
  Vec3 torque = Vec3::Zero();       ///< N m body
  Eigen::Quaterniond q_desired = Eigen::Quaterniond::Identity();
  Vec3 e_r = Vec3::Zero();
  bool tilt_limited = false;
  bool thrust_limited = false;
};

enum class Se3Status : std::uint8_t {
  kOk = 0,
  kLimited,   ///< tilt or thrust limit active (output valid)
  kBadInput,  ///< NaN/inf in reference or state: hover thrust (m g), zero torque
};

class Se3Controller {
 public:
  [[nodiscard]] Se3Status configure(const Se3Params& params);
  [[nodiscard]] Se3Status update(const Se3Reference& ref, const Se3State& state, Se3Output& out);
  [[nodiscard]] const Se3Params& params() const { return prm_; }

 private:
  Se3Params prm_{};
  Vec3 last_b1d_ = Vec3::UnitX();
};

}  // namespace irbl::control
