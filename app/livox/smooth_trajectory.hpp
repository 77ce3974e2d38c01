#pragma once
// The capture synthesiser's smooth trajectory: not-a-knot cubic splines through the rows of a
// trajectory file (position, and the quaternion's four components, normalised), so velocity,
// acceleration and body rates come from analytic derivatives rather than differences of sampled
// poses. It passes through every row, and for a trajectory sampled from a smooth motion at 100 Hz
// the acceleration is within about 1e-4 of the motion's own (error O(h^2)).
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "trajectory_csv.hpp"

namespace irbl::app {

struct SmoothState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();            ///< world position, m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();            ///< world velocity, m/s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();            ///< world acceleration, m/s^2
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< body to world
  Eigen::Vector3d w_body = Eigen::Vector3d::Zero();       ///< body angular rate, rad/s
};

class SmoothTrajectory {
 public:
  /// Needs at least 4 rows. Quaternion signs are made continuous first (q and -q are one attitude).
  bool build(const Trajectory& traj, std::string* error);
  /// `t` is clamped to the first and last row.
  [[nodiscard]] SmoothState at(double t) const;

 private:
  static constexpr int kChannels = 7;  // x, y, z, qw, qx, qy, qz
  struct Eval {
    std::array<double, kChannels> y{}, d1{}, d2{};
  };
  [[nodiscard]] Eval eval(double t) const;
  std::vector<double> t_;
  std::array<std::vector<double>, kChannels> y_, m_;  // values and second derivatives at the rows
};

}  // namespace irbl::app
