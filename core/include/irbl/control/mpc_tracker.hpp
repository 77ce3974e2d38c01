#pragma once
// MpcTracker: the RT backend of the MPC tracker (paper sec. III-D, eqs. 9-10). Four independent
// channels (x, y, z, heading), each a condensed QP solved by MpcAxisQp (dual active set on
// pre-computed matrices). Fixed size, allocation-free, warm-started, bounded iterations.
//
// Usage (position rate group, 100 Hz):
//   auto mpc = std::make_unique<MpcTracker<>>();     // ~650 KB, once at init
//   if (mpc->configure(MpcConfig{}) != MpcStatus::kOk) ...
//   MpcState x = ...;                                // tracker's own reference state (MRS style)
//   MpcCommand<cap::kMpcHorizon> cmd;
//   const MpcStatus s = mpc->solve(x, target, cmd);  // cmd.node[c][0] = reference at t + 0.01 s
//   x = cmd.next_state();
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "irbl/config/capacities.hpp"
#include "irbl/control/mpc_axis_qp.hpp"
#include "irbl/control/mpc_rollout.hpp"
#include "irbl/control/mpc_types.hpp"

namespace irbl::control {

inline MpcStatus mpc_status_of(MpcAxisStatus s) {
  switch (s) {
    case MpcAxisStatus::kOk: return MpcStatus::kOk;
    case MpcAxisStatus::kRecovered: return MpcStatus::kRecovered;
    case MpcAxisStatus::kNotConverged: return MpcStatus::kNotConverged;
    case MpcAxisStatus::kInfeasible: return MpcStatus::kInfeasible;
    case MpcAxisStatus::kBadInput: return MpcStatus::kBadInput;
    case MpcAxisStatus::kNotConfigured: return MpcStatus::kNotConfigured;
  }
  return MpcStatus::kBadInput;
}

/// Splits an MpcState into per-channel initial states and targets; the heading target is
/// unwrapped to within pi of the current heading (the heading error of eq. 9 is an angle).
inline void mpc_channel_problem(const MpcState& x0, const MpcTarget& target, std::size_t c, MpcAxisState& xc,
                                double& target_c) {
  if (c < 3) {
    const auto i = static_cast<Eigen::Index>(c);
    xc = MpcAxisState{x0.p[i], x0.v[i], x0.a[i]};
    target_c = target.p[i];
  } else {
    xc = MpcAxisState{x0.heading, x0.heading_rate, x0.heading_acc};
    target_c = x0.heading + mpc_wrap_angle(target.heading - x0.heading);
    if (!std::isfinite(target.heading) || !std::isfinite(x0.heading)) target_c = target.heading + x0.heading;  // NaN
  }
}

template <std::size_t N = cap::kMpcHorizon>
class MpcTracker final : public MpcSolver<N> {
 public:
  /// Pre-computes all matrices (O(N^3), not real-time).
  [[nodiscard]] MpcStatus configure(const MpcConfig& cfg) {
    cfg_ = cfg;
    configured_ = false;
    for (std::size_t c = 0; c < kMpcChannels; ++c) {
      if (qp_[c].configure(cfg, c) != MpcAxisStatus::kOk) return MpcStatus::kBadInput;
    }
    configured_ = true;
    return MpcStatus::kOk;
  }

  /// One tracker step: all four channels. Always fills `out` with a finite command.
  [[nodiscard]] MpcStatus solve(const MpcState& x0, const MpcTarget& target, MpcCommand<N>& out) override {
    MpcStatus overall = MpcStatus::kOk;
    for (std::size_t c = 0; c < kMpcChannels; ++c) {
      MpcAxisState xc;
      double tc = 0.0;
      mpc_channel_problem(x0, target, c, xc, tc);
      int it = 0;
      const MpcStatus s = configured_ ? mpc_status_of(qp_[c].solve(xc, tc, u_, it)) : MpcStatus::kNotConfigured;
      if (!configured_) u_.fill(0.0);
      out.channel_status[c] = s;
      out.iterations[c] = it;
      overall = mpc_worse(overall, s);
      if (!std::isfinite(xc.p) || !std::isfinite(xc.v) || !std::isfinite(xc.a)) xc = MpcAxisState{};
      if (!std::isfinite(tc)) tc = xc.p;
      mpc_rollout_channel<N>(cfg_, c, xc, tc, u_, out);
    }
    out.status = overall;
    return overall;
  }

  /// Bounds the horizontal (x, y) norm of velocity, acceleration and jerk, not only each axis:
  /// the x and y limits are scaled by |d_x| / |d| and |d_y| / |d| for a planar direction d of
  /// motion (floored at kMinAxisScale so the other axis can still correct), so a diagonal move
  /// does not get sqrt(2) times the acceleration bound. The paper's acceleration constraint is
  /// on the vector (its SR counts violations of |a|). A direction shorter than 1 cm keeps the
  /// previous scales. sqrt(1 + kMinAxisScale^2) = 1.06 bounds the norm overshoot.
  static constexpr double kMinAxisScale = 0.35;
  void set_horizontal_direction(double dx, double dy) {
    const double n = std::hypot(dx, dy);
    if (!(n > 0.01)) return;
    qp_[0].set_limit_scale(std::max(kMinAxisScale, std::fabs(dx) / n));
    qp_[1].set_limit_scale(std::max(kMinAxisScale, std::fabs(dy) / n));
  }
  /// Back to the configured per-axis limits.
  void clear_horizontal_direction() {
    qp_[0].set_limit_scale(1.0);
    qp_[1].set_limit_scale(1.0);
  }
  [[nodiscard]] const MpcChannelLimits& channel_limits(std::size_t c) const { return qp_[c].limits(); }

  /// Forget the active sets (next solve starts cold).
  void reset_warm_start() {
    for (auto& q : qp_) q.reset_warm_start();
  }

  [[nodiscard]] const MpcConfig& config() const { return cfg_; }
  [[nodiscard]] std::size_t active_constraints(std::size_t c) const { return qp_[c].active_count(); }

 private:
  MpcConfig cfg_{};
  std::array<MpcAxisQp<N>, kMpcChannels> qp_{};
  typename MpcAxisQp<N>::Jerks u_{};
  bool configured_ = false;
};

}  // namespace irbl::control
