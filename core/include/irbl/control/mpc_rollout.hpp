#pragma once
// Roll a jerk sequence out into the command's reference trajectory (both MPC backends use it, so
// their outputs are built the same way), plus the one-step-feasible fallback jerk.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "irbl/control/mpc_types.hpp"

namespace irbl::control {

/// Fills out.now[c], out.node[c][*], out.cost[c] from x0 and the jerks u (eq. 9 cost, see
/// mpc_types.hpp). p_target is the (unwrapped) target of this channel.
template <std::size_t N>
void mpc_rollout_channel(const MpcConfig& cfg, std::size_t c, const MpcAxisState& x0, double p_target,
                         const std::array<double, N>& u, MpcCommand<N>& out) {
  const MpcChannelWeights& w = cfg.channel[c].weights;
  MpcAxisState x = x0;
  out.now[c] = MpcAxisReference{x.p, x.v, x.a, u[0]};
  double cost = 0.0;
  double t = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    const double h = mpc_step_duration(cfg, k);
    x = mpc_propagate(x, u[k], h);
    t += h;
    out.t[k] = t;
    const double e = x.p - p_target;
    cost += w.q_p * e * e + w.q_v * x.v * x.v + w.q_a * x.a * x.a + w.r_j * u[k] * u[k];
    out.node[c][k] = MpcAxisReference{x.p, x.v, x.a, k + 1 < N ? u[k + 1] : 0.0};
  }
  out.cost[c] = cost;
}

/// Jerk for one step of h seconds that keeps |u| <= j_max and, when possible, |a_1| <= a_max and
/// |v_1| <= v_max, as close as possible to u_wanted. This is the "feasible command" of the
/// not-converged and infeasible statuses: the next reference state stays inside the bounds.
inline double mpc_one_step_feasible_jerk(const MpcChannelLimits& lim, const MpcAxisState& x0, double h,
                                         double u_wanted) {
  double lo = -lim.j_max;
  double hi = lim.j_max;
  // a_1 = a0 + h u
  const double a_lo = (-lim.a_max - x0.a) / h;
  const double a_hi = (lim.a_max - x0.a) / h;
  // v_1 = v0 + h a0 + h^2/2 u
  const double hh = 0.5 * h * h;
  const double v_lo = (-lim.v_max - x0.v - h * x0.a) / hh;
  const double v_hi = (lim.v_max - x0.v - h * x0.a) / hh;
  const double lo2 = std::max({lo, a_lo, v_lo});
  const double hi2 = std::min({hi, a_hi, v_hi});
  if (lo2 <= hi2) {
    lo = lo2;
    hi = hi2;
  }
  if (!std::isfinite(u_wanted)) u_wanted = 0.0;
  return std::clamp(u_wanted, lo, hi);
}

/// Angle wrapped into [-pi, pi).
inline double mpc_wrap_angle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  if (!std::isfinite(a)) return 0.0;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace irbl::control
