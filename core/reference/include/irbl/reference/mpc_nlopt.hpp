#pragma once
// NLopt (SLSQP) reference backend of the MPC tracker: the same problem as MpcTracker (cost,
// dynamics, step schedule and constraints of mpc_types.hpp), solved by a general NLP method.
// Offline/tests only: NLopt allocates on every call.
#include <array>
#include <cstddef>

#include "irbl/control/mpc_rollout.hpp"
#include "irbl/control/mpc_tracker.hpp"
#include "irbl/control/mpc_types.hpp"

namespace irbl::reference {

struct NloptMpcInfo {
  int nlopt_result = 0;  ///< nlopt_result code
  int evaluations = 0;
};

/// Solves one channel with horizon n; u has n entries (in: ignored, out: jerks).
[[nodiscard]] control::MpcStatus nlopt_mpc_solve_channel(const control::MpcConfig& cfg, std::size_t channel,
                                                         std::size_t n, const control::MpcAxisState& x0,
                                                         double target, double* u, NloptMpcInfo& info);

/// Cost of eq. 9 for one channel, by direct simulation (independent of both solvers' algebra).
[[nodiscard]] double mpc_reference_cost(const control::MpcConfig& cfg, std::size_t channel, std::size_t n,
                                        const control::MpcAxisState& x0, double target, const double* u);

/// Largest constraint violation (0 when feasible) of a jerk sequence, by direct simulation
/// (bounds and the recoverability row; the move blocking u_0 = u_1 is checked by the caller).
[[nodiscard]] double mpc_reference_violation(const control::MpcConfig& cfg, std::size_t channel, std::size_t n,
                                             const control::MpcAxisState& x0, const double* u);

template <std::size_t N = cap::kMpcHorizon>
class NloptMpcTracker final : public control::MpcSolver<N> {
 public:
  explicit NloptMpcTracker(const control::MpcConfig& cfg) : cfg_(cfg) {}

  [[nodiscard]] control::MpcStatus solve(const control::MpcState& x0, const control::MpcTarget& target,
                                         control::MpcCommand<N>& out) override {
    control::MpcStatus overall = control::MpcStatus::kOk;
    for (std::size_t c = 0; c < control::kMpcChannels; ++c) {
      control::MpcAxisState xc;
      double tc = 0.0;
      control::mpc_channel_problem(x0, target, c, xc, tc);
      NloptMpcInfo info;
      const control::MpcStatus s = nlopt_mpc_solve_channel(cfg_, c, N, xc, tc, u_.data(), info);
      out.channel_status[c] = s;
      out.iterations[c] = info.evaluations;
      overall = control::mpc_worse(overall, s);
      control::mpc_rollout_channel<N>(cfg_, c, xc, tc, u_, out);
    }
    out.status = overall;
    return overall;
  }

 private:
  control::MpcConfig cfg_;
  std::array<double, N> u_{};
};

}  // namespace irbl::reference
