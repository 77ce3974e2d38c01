#pragma once
// One MPC channel as a condensed box-constrained QP, solved by a dual active-set method
// (Goldfarb-Idnani 1983) on pre-computed, state-independent matrices.
//
// Condensing (eq. 9 with the dynamics eliminated): with e0 = p0 - p^D, x0' = [e0, v0, a0] and the
// jerks U in R^N,
//   J(U) = 1/2 U' H U + (F x0')' U + const,   y(U) = C U + D x0'   (y = [v_1..v_N, a_1..a_N, U])
//   s.t. |y_i| <= b_i   (3N two-sided box constraints on velocity, acceleration and jerk).
// The dynamics are LTI and the step schedule is fixed, so H, C and D depend only on the
// configuration. At configure() we pre-compute
//   K  = -H^-1 F          (unconstrained optimum U* = K x0')
//   Y  = C K + D          (constraint values at U*)
//   G  = H^-1 C'          (primal move of a unit multiplier)
//   M  = C H^-1 C'        (dual Hessian, 3N x 3N)
// so a solve never factorises anything of size N: each active-set change costs one triangular
// solve in the (small) active set plus an O(3N * |A|) update of the constraint values.
//
// Why a dual active set rather than ADMM: the comparison with the NLopt reference needs the cost
// to 1e-4 relative, i.e. the exact QP optimum. The dual method terminates finitely at it (every
// iterate is dual feasible; it stops when the primal is feasible), needs no tolerance tuning,
// and its iteration count is about the number of active constraints (typ. 0-30 of 120).
// ADMM would need hundreds of iterations for that accuracy. Warm start: the active set of the
// previous solve is re-entered (dropping members whose multipliers come out negative), which in
// closed loop at 100 Hz usually leaves 0-2 changes.
//
// Memory: ~(9N^2 + 3N^2 + ...) doubles inline (N = 40: ~160 KB). Make the object once at init.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "irbl/control/mpc_rollout.hpp"
#include "irbl/control/mpc_types.hpp"

namespace irbl::control {

enum class MpcAxisStatus : std::uint8_t { kOk = 0, kRecovered, kNotConverged, kInfeasible, kBadInput, kNotConfigured };

template <std::size_t N>
class MpcAxisQp {
  static_assert(N >= 2, "horizon of at least two steps");

 public:
  /// Decision that sets the jerk of step k (steps 0 and 1 share one: see mpc_types.hpp).
  static constexpr std::size_t decision_of_step(std::size_t k) { return k == 0 ? 0 : k - 1; }
  /// Rows of y: [v_1..v_N | a_1..a_N | d_0..d_{N-2} | v_1 + c a_1] (see mpc_types.hpp: the last
  /// row keeps the next initial state recoverable).
  static constexpr std::size_t kU = N - 1;  ///< decisions: u_0 = u_1 share decision 0 (blocking)
  static constexpr std::size_t kRows = 3 * N;  ///< v: N, a: N, decisions: N-1, recoverability: 1
  using Jerks = std::array<double, N>;

  /// Builds the condensed matrices. Not real-time (O(N^3)); call at init.
  [[nodiscard]] MpcAxisStatus configure(const MpcConfig& cfg, std::size_t channel) {
    configured_ = false;
    const MpcChannelConfig& cc = cfg.channel[channel];
    const MpcChannelWeights& w = cc.weights;
    const MpcChannelLimits& lim = cc.limits;
    if (!(cfg.dt_first > 0.0) || !(cfg.dt_rest > 0.0) || !(w.q_p >= 0.0) || !(w.q_v >= 0.0) ||
        !(w.q_a >= 0.0) || !(w.r_j > 0.0) || !(lim.v_max > 0.0) || !(lim.a_max > 0.0) ||
        !(lim.j_max > 0.0) || !std::isfinite(w.q_p + w.q_v + w.q_a + w.r_j + lim.v_max + lim.a_max + lim.j_max)) {
      return MpcAxisStatus::kBadInput;
    }
    using MatN = Eigen::Matrix<double, static_cast<int>(N), static_cast<int>(kU)>;
    using MatU = Eigen::Matrix<double, static_cast<int>(kU), static_cast<int>(kU)>;
    using MatN3 = Eigen::Matrix<double, static_cast<int>(N), 3>;
    using MatU3 = Eigen::Matrix<double, static_cast<int>(kU), 3>;
    // Impulse responses Gp/Gv/Ga (row k = node k+1, column j = jerk j) and free responses Fp/Fv/Fa.
    MatN gp = MatN::Zero(), gv = MatN::Zero(), ga = MatN::Zero();
    MatN3 fp, fv, fa;
    for (std::size_t j = 0; j < kU; ++j) {
      MpcAxisState x;
      for (std::size_t k = 0; k < N; ++k) {
        x = mpc_propagate(x, decision_of_step(k) == j ? 1.0 : 0.0, mpc_step_duration(cfg, k));
        gp(ix(k), ix(j)) = x.p;
        gv(ix(k), ix(j)) = x.v;
        ga(ix(k), ix(j)) = x.a;
      }
    }
    for (int c = 0; c < 3; ++c) {
      MpcAxisState x{c == 0 ? 1.0 : 0.0, c == 1 ? 1.0 : 0.0, c == 2 ? 1.0 : 0.0};
      for (std::size_t k = 0; k < N; ++k) {
        x = mpc_propagate(x, 0.0, mpc_step_duration(cfg, k));
        fp(ix(k), c) = x.p;
        fv(ix(k), c) = x.v;
        fa(ix(k), c) = x.a;
      }
    }
    MatU h = 2.0 * (w.q_p * gp.transpose() * gp + w.q_v * gv.transpose() * gv + w.q_a * ga.transpose() * ga);
    h.diagonal().array() += 2.0 * w.r_j;
    h(0, 0) += 2.0 * w.r_j;  // decision 0 is the jerk of two steps
    const MatU3 f = 2.0 * (w.q_p * gp.transpose() * fp + w.q_v * gv.transpose() * fv + w.q_a * ga.transpose() * fa);
    const Eigen::LLT<MatU> llt(h);
    if (llt.info() != Eigen::Success) return MpcAxisStatus::kBadInput;
    const MatU hinv = llt.solve(MatU::Identity());
    const MatU3 k = -hinv * f;
    for (std::size_t i = 0; i < kU; ++i)
      for (int c = 0; c < 3; ++c) k_[i * 3 + static_cast<std::size_t>(c)] = k(ix(i), c);
    // Rows of C: v rows = gv, a rows = ga, jerk rows = identity. D: fv, fa, 0.
    const double crec = mpc_recoverability_coefficient(lim);
    auto c_entry = [&](std::size_t r, std::size_t j) -> double {
      if (r < N) return gv(ix(r), ix(j));
      if (r < 2 * N) return ga(ix(r - N), ix(j));
      if (r < 3 * N - 1) return r - 2 * N == j ? 1.0 : 0.0;
      return gv(0, ix(j)) + crec * ga(0, ix(j));
    };
    for (std::size_t r = 0; r < kRows; ++r) {
      b_[r] = row_bound(lim, r);
      // G' row r = (H^-1 c_r')'
      for (std::size_t i = 0; i < kU; ++i) {
        double s = 0.0;
        for (std::size_t j = 0; j < kU; ++j) s += hinv(ix(i), ix(j)) * c_entry(r, j);
        gt_[r * kU + i] = s;
      }
      for (int c = 0; c < 3; ++c) {
        double s = r < N ? fv(ix(r), c) : (r < 2 * N ? fa(ix(r - N), c) : 0.0);
        if (r == 3 * N - 1) s = fv(0, c) + crec * fa(0, c);
        for (std::size_t j = 0; j < kU; ++j) s += c_entry(r, j) * k(ix(j), c);
        y_of_x_[r * 3 + static_cast<std::size_t>(c)] = s;
      }
    }
    for (std::size_t r = 0; r < kRows; ++r) {
      for (std::size_t q = 0; q <= r; ++q) {
        double s = 0.0;
        for (std::size_t j = 0; j < kU; ++j) s += c_entry(r, j) * gt_[q * kU + j];
        m_[r * kRows + q] = s;
        m_[q * kRows + r] = s;
      }
      if (!(m_[r * kRows + r] > 0.0)) return MpcAxisStatus::kBadInput;
      inv_sqrt_diag_[r] = 1.0 / std::sqrt(m_[r * kRows + r]);
    }
    limits_ = lim;
    nominal_ = lim;
    dt0_ = cfg.dt_first;
    max_iterations_ = cfg.max_iterations > 0 ? cfg.max_iterations : 1;
    tol_ = cfg.feasibility_tolerance > 0.0 ? cfg.feasibility_tolerance : 1e-9;
    reset_warm_start();
    configured_ = true;
    return MpcAxisStatus::kOk;
  }

  void reset_warm_start() { warm_count_ = 0; }

  /// Scales this channel's v_max, a_max and j_max for the following solves (s in (0, 1]; anything
  /// else means 1). MpcTracker uses it to bound the horizontal norm of v, a and j rather than
  /// each axis alone. Only the bound vector changes (O(3N)); the warm start stays valid because
  /// warm_enter() re-derives the multipliers against the current bounds and drops negative ones.
  void set_limit_scale(double s) {
    if (!(s > 0.0) || s > 1.0) s = 1.0;
    limits_ = MpcChannelLimits{nominal_.v_max * s, nominal_.a_max * s, nominal_.j_max * s};
    for (std::size_t r = 0; r < kRows; ++r) b_[r] = row_bound(limits_, r);
  }
  [[nodiscard]] const MpcChannelLimits& limits() const { return limits_; }

  /// Solves for x0 = (p0, v0, a0) and target p_target. u receives the jerks (always finite and
  /// |u_0| one-step feasible). iterations receives the number of active-set changes.
  [[nodiscard]] MpcAxisStatus solve(const MpcAxisState& x0, double p_target, Jerks& u, int& iterations) {
    iterations = 0;
    if (!configured_) {
      u.fill(0.0);
      return MpcAxisStatus::kNotConfigured;
    }
    if (!std::isfinite(x0.p) || !std::isfinite(x0.v) || !std::isfinite(x0.a) || !std::isfinite(p_target)) {
      u.fill(0.0);
      if (std::isfinite(x0.v) && std::isfinite(x0.a)) u[0] = mpc_one_step_feasible_jerk(limits_, x0, dt0_, -x0.a / dt0_);
      return MpcAxisStatus::kBadInput;
    }
    const double xs[3] = {x0.p - p_target, x0.v, x0.a};
    for (std::size_t r = 0; r < kRows; ++r)
      y_star_[r] = y_of_x_[r * 3] * xs[0] + y_of_x_[r * 3 + 1] * xs[1] + y_of_x_[r * 3 + 2] * xs[2];
    MpcAxisStatus status = run_active_set(true, iterations);
    if (status == MpcAxisStatus::kInfeasible) {
      // x0 lies outside the recoverable set (braking the acceleration at full jerk overshoots
      // v_max, or |a0| is beyond reach): relax the state bounds to what is unavoidable from x0,
      // solve that problem cold, and report kRecovered.
      const double v_peak = std::fabs(x0.v + x0.a * std::fabs(x0.a) / (2.0 * limits_.j_max));
      MpcChannelLimits relaxed = limits_;
      relaxed.v_max = std::max(limits_.v_max, v_peak + 0.02 * limits_.v_max);
      relaxed.a_max = std::max(limits_.a_max, std::fabs(x0.a) + 0.02 * limits_.a_max);
      for (std::size_t r = 0; r < kRows; ++r) b_[r] = row_bound(relaxed, r);
      b_[3 * N - 1] = 1e6;  // recoverability row dropped
      warm_count_ = 0;
      status = run_active_set(false, iterations);
      for (std::size_t r = 0; r < kRows; ++r) b_[r] = row_bound(limits_, r);
      if (status == MpcAxisStatus::kOk) status = MpcAxisStatus::kRecovered;
    }
    // Primal: D = D* - sum_A sigma_i mu_i G_i, expanded to per-step jerks.
    std::array<double, kU> d{};
    for (std::size_t i = 0; i < kU; ++i)
      d[i] = k_[i * 3] * xs[0] + k_[i * 3 + 1] * xs[1] + k_[i * 3 + 2] * xs[2];
    for (std::size_t a = 0; a < m_count_; ++a) {
      const double coef = sig_[a] * mu_[a];
      const double* g = &gt_[idx_[a] * kU];
      for (std::size_t i = 0; i < kU; ++i) d[i] -= coef * g[i];
    }
    for (std::size_t k = 0; k < N; ++k) u[k] = d[decision_of_step(k)];
    // Remember the active set for the next solve.
    warm_count_ = m_count_;
    for (std::size_t a = 0; a < m_count_; ++a) {
      warm_idx_[a] = idx_[a];
      warm_sig_[a] = sig_[a];
    }
    if (status == MpcAxisStatus::kRecovered) warm_count_ = 0;  // its active set is of another problem
    if (status != MpcAxisStatus::kOk && status != MpcAxisStatus::kRecovered) {
      if (status == MpcAxisStatus::kInfeasible) warm_count_ = 0;
      u[0] = mpc_one_step_feasible_jerk(limits_, x0, dt0_, u[0]);
      for (std::size_t i = 1; i < N; ++i) u[i] = std::clamp(u[i], -limits_.j_max, limits_.j_max);
    }
    return status;
  }

  /// Number of constraints active at the last solution.
  [[nodiscard]] std::size_t active_count() const { return m_count_; }

 private:
  /// Dual active-set loop from y_star_ (optionally warm-started). Leaves the set in idx_/sig_/mu_.
  MpcAxisStatus run_active_set(bool warm, int& iterations) {
    for (std::size_t r = 0; r < kRows; ++r) {
      y_[r] = y_star_[r];
      active_pos_[r] = -1;
    }
    m_count_ = 0;
    if (warm) warm_enter();
    while (iterations < max_iterations_) {
      // Most violated constraint, scored by its distance in the dual metric.
      std::size_t p = kRows;
      double best = 0.0;
      for (std::size_t r = 0; r < kRows; ++r) {
        if (active_pos_[r] >= 0) continue;
        const double viol = std::fabs(y_[r]) - b_[r];
        if (viol > tol_) {
          const double score = viol * inv_sqrt_diag_[r];
          if (score > best) {
            best = score;
            p = r;
          }
        }
      }
      if (p == kRows) return MpcAxisStatus::kOk;
      const StepResult sr = add_constraint(p, y_[p] > 0.0 ? 1.0 : -1.0, iterations);
      if (sr == StepResult::kInfeasible) return MpcAxisStatus::kInfeasible;
      if (sr == StepResult::kCap) break;
    }
    return MpcAxisStatus::kNotConverged;
  }

  enum class StepResult : std::uint8_t { kAdded, kInfeasible, kCap };

  static constexpr Eigen::Index ix(std::size_t i) { return static_cast<Eigen::Index>(i); }
  static double row_bound(const MpcChannelLimits& lim, std::size_t r) {
    return r < N ? lim.v_max : (r < 2 * N ? lim.a_max : (r < 3 * N - 1 ? lim.j_max : lim.v_max));
  }
  double mt(std::size_t r, std::size_t q) const { return m_[r * kRows + q]; }

  /// Goldfarb-Idnani step for constraint p oriented by sigma_p (sigma_p * y_p <= b_p violated):
  /// raise its multiplier, dropping blocking active constraints, until it holds with equality.
  StepResult add_constraint(std::size_t p, double sigma_p, int& iterations) {
    double mu_p = 0.0;
    const double mpp = mt(p, p);
    while (true) {
      if (iterations >= max_iterations_) return StepResult::kCap;
      ++iterations;
      const std::size_t m = m_count_;
      // w = L^-1 Mt_{A,p}, r = L^-T w, s = Mt_pp - w'w (Schur complement)
      for (std::size_t a = 0; a < m; ++a) {
        double s = sig_[a] * sigma_p * mt(idx_[a], p);
        const double* la = &l_[a * N];
        for (std::size_t b = 0; b < a; ++b) s -= la[b] * w_[b];
        w_[a] = s / la[a];
      }
      double s = mpp;
      for (std::size_t a = 0; a < m; ++a) s -= w_[a] * w_[a];
      for (std::size_t a = m; a-- > 0;) {
        double v = w_[a];
        for (std::size_t b = a + 1; b < m; ++b) v -= l_[b * N + a] * r_[b];
        r_[a] = v / l_[a * N + a];
      }
      constexpr double kInf = std::numeric_limits<double>::infinity();
      const bool independent = s > 1e-10 * mpp;
      const double t_full = independent ? (sigma_p * y_[p] - b_[p]) / s : kInf;
      double t_dual = kInf;
      std::size_t block = m;
      for (std::size_t a = 0; a < m; ++a) {
        if (r_[a] > 1e-12) {
          const double ratio = mu_[a] / r_[a];
          if (ratio < t_dual) {
            t_dual = ratio;
            block = a;
          }
        }
      }
      const double t = t_full < t_dual ? t_full : t_dual;
      if (!(t < kInf)) return StepResult::kInfeasible;
      // y -= t * (sigma_p M_p - sum_a sigma_a r_a M_a)
      {
        const double cp = t * sigma_p;
        const double* mp = &m_[p * kRows];
        for (std::size_t q = 0; q < kRows; ++q) y_[q] -= cp * mp[q];
        for (std::size_t a = 0; a < m; ++a) {
          const double ca = -t * sig_[a] * r_[a];
          const double* ma = &m_[idx_[a] * kRows];
          for (std::size_t q = 0; q < kRows; ++q) y_[q] -= ca * ma[q];
        }
      }
      for (std::size_t a = 0; a < m; ++a) mu_[a] -= t * r_[a];
      mu_p += t;
      if (t_full <= t_dual) {
        y_[p] = sigma_p * b_[p];
        if (m >= N) return StepResult::kInfeasible;  // cannot happen for independent rows
        double* lm = &l_[m * N];
        for (std::size_t b = 0; b < m; ++b) lm[b] = w_[b];
        lm[m] = std::sqrt(s);
        idx_[m] = p;
        sig_[m] = sigma_p;
        mu_[m] = mu_p;
        active_pos_[p] = static_cast<int>(m);
        m_count_ = m + 1;
        return StepResult::kAdded;
      }
      remove_active(block);
    }
  }

  /// Drops active entry `pos` and re-factorises the remaining set (O(|A|^3 / 6)).
  void remove_active(std::size_t pos) {
    active_pos_[idx_[pos]] = -1;
    for (std::size_t a = pos + 1; a < m_count_; ++a) {
      idx_[a - 1] = idx_[a];
      sig_[a - 1] = sig_[a];
      mu_[a - 1] = mu_[a];
      active_pos_[idx_[a - 1]] = static_cast<int>(a - 1);
    }
    --m_count_;
    refactor_from(pos);
  }

  /// Rows 0..from-1 of L are unchanged by a removal at `from`; recompute the rest.
  /// Returns false if a row turned out dependent (then the set is truncated there).
  bool refactor_from(std::size_t from) {
    for (std::size_t a = from; a < m_count_; ++a) {
      double* la = &l_[a * N];
      for (std::size_t b = 0; b <= a; ++b) {
        double s = sig_[a] * sig_[b] * mt(idx_[a], idx_[b]);
        const double* lb = &l_[b * N];
        for (std::size_t c = 0; c < b; ++c) s -= la[c] * lb[c];
        if (b < a) {
          la[b] = s / lb[b];
        } else {
          if (!(s > 1e-10 * mt(idx_[a], idx_[a]))) {
            for (std::size_t z = a; z < m_count_; ++z) active_pos_[idx_[z]] = -1;
            m_count_ = a;
            return false;
          }
          la[a] = std::sqrt(s);
        }
      }
    }
    return true;
  }

  /// Re-enters the previous active set: factorise it, solve its multipliers from
  /// Mt_AA mu = sigma_A y*_A - b_A, drop the most negative until all are >= 0, then set y.
  void warm_enter() {
    if (warm_count_ == 0) return;
    m_count_ = 0;
    for (std::size_t a = 0; a < warm_count_; ++a) {
      idx_[m_count_] = warm_idx_[a];
      sig_[m_count_] = warm_sig_[a];
      active_pos_[warm_idx_[a]] = static_cast<int>(m_count_);
      ++m_count_;
    }
    (void)refactor_from(0);  // a dependent member truncates the set to its independent prefix
    while (m_count_ > 0) {
      const std::size_t m = m_count_;
      for (std::size_t a = 0; a < m; ++a) {  // forward: L z = rhs
        double s = sig_[a] * y_star_[idx_[a]] - b_[idx_[a]];
        const double* la = &l_[a * N];
        for (std::size_t b = 0; b < a; ++b) s -= la[b] * w_[b];
        w_[a] = s / la[a];
      }
      for (std::size_t a = m; a-- > 0;) {  // backward: L' mu = z
        double v = w_[a];
        for (std::size_t b = a + 1; b < m; ++b) v -= l_[b * N + a] * mu_[b];
        mu_[a] = v / l_[a * N + a];
      }
      std::size_t worst = m;
      double worst_mu = 0.0;
      for (std::size_t a = 0; a < m; ++a) {
        if (mu_[a] < worst_mu) {
          worst_mu = mu_[a];
          worst = a;
        }
      }
      if (worst == m) break;
      remove_active(worst);
    }
    for (std::size_t q = 0; q < kRows; ++q) y_[q] = y_star_[q];
    for (std::size_t a = 0; a < m_count_; ++a) {
      const double ca = sig_[a] * mu_[a];
      const double* ma = &m_[idx_[a] * kRows];
      for (std::size_t q = 0; q < kRows; ++q) y_[q] -= ca * ma[q];
    }
    for (std::size_t a = 0; a < m_count_; ++a) y_[idx_[a]] = sig_[a] * b_[idx_[a]];
  }

  // configuration-only data
  std::array<double, kRows * kRows> m_{};
  std::array<double, kRows * kU> gt_{};
  std::array<double, kRows * 3> y_of_x_{};
  std::array<double, kU * 3> k_{};
  std::array<double, kRows> b_{};
  std::array<double, kRows> inv_sqrt_diag_{};
  MpcChannelLimits limits_{1.0, 1.0, 1.0};
  MpcChannelLimits nominal_{1.0, 1.0, 1.0};  ///< the configured limits (limits_ = nominal_ * scale)
  double dt0_ = 0.01;
  int max_iterations_ = 1;
  double tol_ = 1e-9;
  bool configured_ = false;
  // per-solve work
  std::array<double, kRows> y_{};
  std::array<double, kRows> y_star_{};
  std::array<int, kRows> active_pos_{};
  std::array<double, N * N> l_{};  ///< Cholesky factor of Mt_AA, row-major lower triangle
  std::array<std::size_t, N> idx_{};
  std::array<double, N> sig_{};
  std::array<double, N> mu_{};
  std::array<double, N> w_{};
  std::array<double, N> r_{};
  std::size_t m_count_ = 0;
  // warm start
  std::array<std::size_t, N> warm_idx_{};
  std::array<double, N> warm_sig_{};
  std::size_t warm_count_ = 0;
};

}  // namespace irbl::control
