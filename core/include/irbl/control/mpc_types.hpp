#pragma once
// Data of the MPC tracker (paper sec. III-D, eqs. 9-10; MRS-style tracker, Baca et al. 2021).
//
// Every channel (x, y, z, heading) is an independent triple integrator: state [p, p', p''] as the
// paper writes x_k, input u = jerk (held constant over a step, so the discrete model is exact).
// Jerk as the input makes the reference C2-smooth, which the SE(3) controller needs (its attitude
// feed-forward uses the jerk).
//
// Step schedule (MRS): step 0 lasts dt_first = the control period (0.01 s at 100 Hz) so the first
// predicted state is exactly the next control tick; steps 1..N-1 last dt_rest = 0.2 s, so N = 40
// covers 0.01 + 39 * 0.2 = 7.81 s, long enough to brake from 5 m/s under the jerk/acc limits.
//
// Move blocking: the jerk of step 0 (0.01 s) equals the jerk of step 1 (0.2 s), so the N - 1
// decisions are d_0 = u_0 = u_1, d_k = u_{k+1}. Without it the applied jerk u_0 barely moves the
// cost (it acts for 0.01 s), so it is not the plan's intended jerk and the receding-horizon loop
// oscillates with growing amplitude (seen in the static-target test); with it the applied jerk is
// the one the plan follows for its first 0.21 s.
//
// Cost of one channel, the same in the RT backend and the NLopt reference (eq. 9, with the
// position and heading errors of eq. 10):
//   J = sum_{k=1..N} [ q_p (p_k - p^D)^2 + q_v v_k^2 + q_a a_k^2 ] + sum_{k=0..N-1} r_j u_k^2
// Constraints (eq. 9 bounds): |v_k| <= v_max, |a_k| <= a_max (k = 1..N), |u_k| <= j_max (k = 0..N-1),
// and recoverability of the next initial state: |v_1 + c a_1| <= v_max with c = a_max / j_max.
// Why the last one: constraints hold at the nodes only, and with 0.2 s steps a plan can pass a
// velocity peak between nodes; fed back MRS-style, node 1 then becomes an initial state from
// which braking the acceleration at full jerk overshoots v_max (v + a|a|/(2 j_max) > v_max), i.e.
// an infeasible problem. |v_1 + c a_1| <= v_max is a linear inner bound of the recoverable set
// (a|a|/(2 j_max) <= c a for 0 <= a <= a_max) that is also invariant over the next first step under
// full braking jerk (d/dt (v + c a) = a - c j_max <= 0), so the fed-back problem stays feasible.
// The heading channel is the same structure on the heading angle (rad) with its own limits;
// the target heading is unwrapped to within pi of the current heading before solving.
#include <array>
#include <cstddef>
#include <cstdint>

#include "irbl/config/capacities.hpp"
#include "irbl/config/rate_groups.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::control {

enum class MpcStatus : std::uint8_t {
  kOk = 0,
  /// x0 was outside the recoverable set (some bound violation is unavoidable, e.g. after a state
  /// reset or the shifted time grid): solved with v/a bounds relaxed to the unavoidable peak.
  kRecovered,
  kNotConverged,  ///< iteration cap hit: the command is the one-step-feasible clip of the last iterate
  kInfeasible,    ///< constraints cannot all hold from this state: one-step-feasible braking command
  kBadInput,      ///< NaN/inf in state or target, or a bad configuration: braking/zero command
  kNotConfigured, ///< solve() before configure()
};

constexpr const char* to_string(MpcStatus s) {
  switch (s) {
    case MpcStatus::kOk: return "ok";
    case MpcStatus::kRecovered: return "recovered";
    case MpcStatus::kNotConverged: return "not_converged";
    case MpcStatus::kInfeasible: return "infeasible";
    case MpcStatus::kBadInput: return "bad_input";
    case MpcStatus::kNotConfigured: return "not_configured";
  }
  return "unknown";
}

/// Channels of the tracker, in storage order.
enum class MpcChannel : std::uint8_t { kX = 0, kY = 1, kZ = 2, kHeading = 3 };
inline constexpr std::size_t kMpcChannels = 4;

struct MpcChannelLimits {
  double v_max;  ///< |p'| bound (m/s or rad/s)
  double a_max;  ///< |p''| bound
  double j_max;  ///< |u| = |p'''| bound
};

struct MpcChannelWeights {
  double q_p;  ///< position (heading) error
  double q_v;  ///< velocity: damps the approach, keeps overshoot small
  double q_a;  ///< acceleration
  double r_j;  ///< control effort (jerk); > 0 keeps the QP strictly convex
};

struct MpcChannelConfig {
  MpcChannelLimits limits;
  MpcChannelWeights weights;
};

struct MpcConfig {
  /// Step 0: the control period (the position task's, config/rate_groups.hpp).
  double dt_first = static_cast<double>(rates::task_period_ns("position")) / 1e9;
  double dt_rest = 0.2;    ///< steps 1..N-1 (MRS dt2)
  std::array<MpcChannelConfig, kMpcChannels> channel{
      MpcChannelConfig{{5.0, 4.0, 20.0}, {1.0, 0.5, 0.02, 0.002}},   // x
      MpcChannelConfig{{5.0, 4.0, 20.0}, {1.0, 0.5, 0.02, 0.002}},   // y
      MpcChannelConfig{{2.0, 4.0, 20.0}, {1.0, 0.5, 0.02, 0.002}},   // z
      MpcChannelConfig{{1.0, 2.0, 10.0}, {1.0, 0.5, 0.02, 0.002}}};  // heading (rad)
  /// RT backend: cap on active-set changes per channel and solve (bounded run time).
  int max_iterations = 400;
  /// RT backend: a constraint counts as violated above this (units of the constraint).
  double feasibility_tolerance = 1e-9;
};

/// c of the recoverability row |v_1 + c a_1| <= v_max.
constexpr double mpc_recoverability_coefficient(const MpcChannelLimits& lim) { return lim.a_max / lim.j_max; }

/// Duration of prediction step k (0-based) under the MRS schedule.
constexpr double mpc_step_duration(const MpcConfig& cfg, std::size_t k) {
  return k == 0 ? cfg.dt_first : cfg.dt_rest;
}

/// Exact one-step propagation of a triple integrator under constant jerk u for h seconds.
struct MpcAxisState {
  double p = 0.0;
  double v = 0.0;
  double a = 0.0;
};
constexpr MpcAxisState mpc_propagate(const MpcAxisState& x, double u, double h) {
  const double h2 = h * h;
  return MpcAxisState{x.p + h * x.v + 0.5 * h2 * x.a + h2 * h * u / 6.0, x.v + h * x.a + 0.5 * h2 * u,
                      x.a + h * u};
}

/// Initial state of the tracker. Like MRS, feed back the tracker's own reference state (the
/// previous command's `next`), not the measured one: that state is always recoverable, so the
/// constrained problem stays feasible; the SE(3) controller closes the loop on the real state.
struct MpcState {
  Vec3 p = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 a = Vec3::Zero();
  double heading = 0.0;       ///< rad
  double heading_rate = 0.0;  ///< rad/s
  double heading_acc = 0.0;   ///< rad/s^2
};

/// Targets of eq. 10: p^D and the heading angle of h^D = (c_B - p)/|c_B - p| (atan2 of it).
struct MpcTarget {
  Vec3 p = Vec3::Zero();
  double heading = 0.0;
};

/// Reference of one channel at one time.
struct MpcAxisReference {
  double p = 0.0;
  double v = 0.0;
  double a = 0.0;
  double j = 0.0;  ///< jerk applied from this node on (0 for the last node)
};

/// Solver output: the predicted reference trajectory. node(c, 0) is the state after the first
/// step (t + dt_first) with the jerk of step 1; `now` holds the current state with jerk u_0.
template <std::size_t N>
struct MpcCommand {
  std::array<MpcAxisReference, kMpcChannels> now{};
  std::array<std::array<MpcAxisReference, N>, kMpcChannels> node{};  ///< k = 1..N at t_k
  std::array<double, N> t{};                                         ///< time of node k from now
  std::array<MpcStatus, kMpcChannels> channel_status{};
  std::array<int, kMpcChannels> iterations{};
  std::array<double, kMpcChannels> cost{};  ///< J of each channel at the returned jerks
  MpcStatus status = MpcStatus::kNotConfigured;

  /// The state to give the next solve (MRS-style, see MpcState).
  MpcState next_state() const {
    MpcState s;
    for (std::size_t c = 0; c < 3; ++c) {
      s.p[static_cast<Eigen::Index>(c)] = node[c][0].p;
      s.v[static_cast<Eigen::Index>(c)] = node[c][0].v;
      s.a[static_cast<Eigen::Index>(c)] = node[c][0].a;
    }
    s.heading = node[3][0].p;
    s.heading_rate = node[3][0].v;
    s.heading_acc = node[3][0].a;
    return s;
  }
};

/// The one interface of both backends (RT: MpcTracker; reference: NloptMpcTracker).
template <std::size_t N>
class MpcSolver {
 public:
  [[nodiscard]] virtual MpcStatus solve(const MpcState& x0, const MpcTarget& target, MpcCommand<N>& out) = 0;

 virtual ~MpcSolver() = default;

 protected:
  MpcSolver() = default;
  MpcSolver(const MpcSolver&) = default;
  MpcSolver& operator=(const MpcSolver&) = default;
};

/// Worse of two statuses (ok < recovered < not converged < infeasible < bad input < not configured).
constexpr MpcStatus mpc_worse(MpcStatus a, MpcStatus b) {
  return static_cast<std::uint8_t>(a) >= static_cast<std::uint8_t>(b) ? a : b;
}

}  // namespace irbl::control
