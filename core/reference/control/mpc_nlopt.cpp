// NLopt SLSQP reference of the MPC channel QP (N - 1 decisions: the jerk of steps 0 and 1 is one
// decision, the move blocking of mpc_types.hpp). The dynamics are written here again in matrix form
// (x_{k+1} = A(h) x_k + B(h) u_k) rather than reusing the RT code, so the cost and constraint
// checks are an independent oracle for the RT backend.
#include "irbl/reference/mpc_nlopt.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace irbl::reference {
namespace {

struct Traj {
  std::vector<double> p, v, a;
};

void step(double h, double& p, double& v, double& a, double u) {
  // A(h) = [1 h h^2/2; 0 1 h; 0 0 1], B(h) = [h^3/6; h^2/2; h]
  const double pn = p + h * v + h * h / 2.0 * a + h * h * h / 6.0 * u;
  const double vn = v + h * a + h * h / 2.0 * u;
  const double an = a + h * u;
  p = pn;
  v = vn;
  a = an;
}

Traj simulate(const control::MpcConfig& cfg, std::size_t n, const control::MpcAxisState& x0, const double* u) {
  Traj t{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  double p = x0.p, v = x0.v, a = x0.a;
  for (std::size_t k = 0; k < n; ++k) {
    step(k == 0 ? cfg.dt_first : cfg.dt_rest, p, v, a, u[k]);
    t.p[k] = p;
    t.v[k] = v;
    t.a[k] = a;
  }
  return t;
}

struct Problem;
struct Problem {
  const control::MpcConfig* cfg;
  std::size_t channel;
  std::size_t n;
  control::MpcAxisState x0;
  double target;
  // impulse responses: g*[k * n + j] = d(state at node k+1)/d(u_j)
  std::vector<double> gp, gv, ga;
  int evaluations = 0;
  double u_scale = 1.0;  ///< u = u_scale * z (SLSQP works on z in [-1, 1])
  double j_scale = 1.0;  ///< objective divided by this
  std::vector<double> u_buf;
};

double objective(unsigned n_u, const double* u, double* grad, void* data);
void constraints(unsigned m, double* result, unsigned n_u, const double* u, double* grad, void* data);

// Scaled wrappers seen by NLopt.
double scaled_objective(unsigned n_u, const double* z, double* grad, void* data) {
  auto& pr = *static_cast<Problem*>(data);
  for (unsigned k = 0; k < n_u; ++k) pr.u_buf[k] = pr.u_scale * z[k];
  const double f = objective(n_u, pr.u_buf.data(), grad, data);
  if (grad != nullptr)
    for (unsigned k = 0; k < n_u; ++k) grad[k] *= pr.u_scale / pr.j_scale;
  return f / pr.j_scale;
}

void scaled_constraints(unsigned m, double* result, unsigned n_u, const double* z, double* grad, void* data) {
  auto& pr = *static_cast<Problem*>(data);
  for (unsigned k = 0; k < n_u; ++k) pr.u_buf[k] = pr.u_scale * z[k];
  constraints(m, result, n_u, pr.u_buf.data(), grad, data);
  const control::MpcChannelLimits& lim = pr.cfg->channel[pr.channel].limits;
  for (unsigned i = 0; i < m; ++i) {
    const double b = (i < 2 * n_u || i >= 4 * n_u) ? lim.v_max : lim.a_max;
    result[i] /= b;
    if (grad != nullptr)
      for (unsigned k = 0; k < n_u; ++k) grad[i * n_u + k] *= pr.u_scale / b;
  }
}

void build_impulses(Problem& pr) {
  const std::size_t n = pr.n;
  pr.gp.assign(n * n, 0.0);
  pr.gv.assign(n * n, 0.0);
  pr.ga.assign(n * n, 0.0);
  std::vector<double> u(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    std::fill(u.begin(), u.end(), 0.0);
    u[j] = 1.0;
    const Traj t = simulate(*pr.cfg, n, control::MpcAxisState{}, u.data());
    for (std::size_t k = 0; k < n; ++k) {
      pr.gp[k * n + j] = t.p[k];
      pr.gv[k * n + j] = t.v[k];
      pr.ga[k * n + j] = t.a[k];
    }
  }
}

double objective(unsigned n_u, const double* u, double* grad, void* data) {
  auto& pr = *static_cast<Problem*>(data);
  ++pr.evaluations;
  const std::size_t n = n_u;
  const control::MpcChannelWeights& w = pr.cfg->channel[pr.channel].weights;
  const Traj t = simulate(*pr.cfg, n, pr.x0, u);
  double j = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = t.p[k] - pr.target;
    j += w.q_p * e * e + w.q_v * t.v[k] * t.v[k] + w.q_a * t.a[k] * t.a[k] + w.r_j * u[k] * u[k];
  }
  if (grad != nullptr) {
    for (std::size_t jj = 0; jj < n; ++jj) grad[jj] = 2.0 * w.r_j * u[jj];
    for (std::size_t k = 0; k < n; ++k) {
      const double cp = 2.0 * w.q_p * (t.p[k] - pr.target), cv = 2.0 * w.q_v * t.v[k], ca = 2.0 * w.q_a * t.a[k];
      for (std::size_t jj = 0; jj <= k; ++jj)
        grad[jj] += cp * pr.gp[k * n + jj] + cv * pr.gv[k * n + jj] + ca * pr.ga[k * n + jj];
    }
  }
  return j;
}

// 4n + 2 constraints c <= 0: v - vmax, -v - vmax, a - amax, -a - amax, then the recoverability of
// node 1: (v_1 + c a_1) - vmax, -(v_1 + c a_1) - vmax.
void constraints(unsigned m, double* result, unsigned n_u, const double* u, double* grad, void* data) {
  auto& pr = *static_cast<Problem*>(data);
  const std::size_t n = n_u;
  const control::MpcChannelLimits& lim = pr.cfg->channel[pr.channel].limits;
  const Traj t = simulate(*pr.cfg, n, pr.x0, u);
  for (std::size_t k = 0; k < n; ++k) {
    result[k] = t.v[k] - lim.v_max;
    result[n + k] = -t.v[k] - lim.v_max;
    result[2 * n + k] = t.a[k] - lim.a_max;
    result[3 * n + k] = -t.a[k] - lim.a_max;
  }
  const double crec = lim.a_max / lim.j_max;
  result[4 * n] = t.v[0] + crec * t.a[0] - lim.v_max;
  result[4 * n + 1] = -(t.v[0] + crec * t.a[0]) - lim.v_max;
  if (grad != nullptr) {
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t j = 0; j < n; ++j) {
        grad[k * n + j] = pr.gv[k * n + j];
        grad[(n + k) * n + j] = -pr.gv[k * n + j];
        grad[(2 * n + k) * n + j] = pr.ga[k * n + j];
        grad[(3 * n + k) * n + j] = -pr.ga[k * n + j];
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      grad[4 * n * n + j] = pr.gv[j] + crec * pr.ga[j];
      grad[(4 * n + 1) * n + j] = -(pr.gv[j] + crec * pr.ga[j]);
    }
  }
  (void)m;
}

// Move blocking of mpc_types.hpp: u_0 - u_1 = 0 (on the scaled variables z).
double blocking(unsigned n_u, const double* z, double* grad, void*) {
  if (grad != nullptr) {
    for (unsigned k = 0; k < n_u; ++k) grad[k] = 0.0;
    grad[0] = 1.0;
    grad[1] = -1.0;
  }
  return z[0] - z[1];
}

}  // namespace

double mpc_reference_cost(const control::MpcConfig& cfg, std::size_t channel, std::size_t n,
                          const control::MpcAxisState& x0, double target, const double* u) {
  Problem pr{&cfg, channel, n, x0, target, {}, {}, {}, 0, 1.0, 1.0, {}};
  return objective(static_cast<unsigned>(n), u, nullptr, &pr);
}

double mpc_reference_violation(const control::MpcConfig& cfg, std::size_t channel, std::size_t n,
                               const control::MpcAxisState& x0, const double* u) {
  const control::MpcChannelLimits& lim = cfg.channel[channel].limits;
  const Traj t = simulate(cfg, n, x0, u);
  double worst = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    worst = std::max({worst, std::fabs(t.v[k]) - lim.v_max, std::fabs(t.a[k]) - lim.a_max,
                      std::fabs(u[k]) - lim.j_max});
  }
  if (n > 0) worst = std::max(worst, std::fabs(t.v[0] + lim.a_max / lim.j_max * t.a[0]) - lim.v_max);
  return worst;
}

control::MpcStatus nlopt_mpc_solve_channel(const control::MpcConfig& cfg, std::size_t channel, std::size_t n,
                                           const control::MpcAxisState& x0, double target, double* u,
                                           NloptMpcInfo& info) {
  Problem pr{&cfg, channel, n, x0, target, {}, {}, {}, 0, 1.0, 1.0, std::vector<double>(n, 0.0)};
  build_impulses(pr);
  const unsigned nu = static_cast<unsigned>(n);
  const double jm = cfg.channel[channel].limits.j_max;
  pr.u_scale = jm;
  std::vector<double> z(n, 0.0);
  pr.j_scale = std::max(1.0, mpc_reference_cost(cfg, channel, n, x0, target, pr.u_buf.data()));
  // SLSQP can stop early on roundoff with these badly scaled QPs: restart it from its own
  // iterate (with the objective re-scaled there) until the cost stops moving.
  nlopt_result r = NLOPT_FAILURE;
  double f_prev = HUGE_VAL;
  for (int restart = 0; restart < 5; ++restart) {
    nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, nu);
    std::vector<double> lb(n, -1.0), ub(n, 1.0), tol(4 * n + 2, 1e-12);
    nlopt_set_lower_bounds(opt, lb.data());
    nlopt_set_upper_bounds(opt, ub.data());
    nlopt_set_min_objective(opt, scaled_objective, &pr);
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(4 * n + 2), scaled_constraints, &pr, tol.data());
    nlopt_add_equality_constraint(opt, blocking, nullptr, 1e-13);
    nlopt_set_ftol_rel(opt, 1e-15);
    nlopt_set_xtol_rel(opt, 1e-13);
    nlopt_set_maxeval(opt, 3000);
    double f = 0.0;
    r = nlopt_optimize(opt, z.data(), &f);
    nlopt_destroy(opt);
    const double f_abs = f * pr.j_scale;
    if (std::fabs(f_prev - f_abs) <= 1e-10 * std::max(1.0, std::fabs(f_abs))) break;
    f_prev = f_abs;
    pr.j_scale = std::max(1e-6, std::fabs(f_abs));
  }
  info.nlopt_result = static_cast<int>(r);
  info.evaluations = pr.evaluations;
  for (std::size_t k = 0; k < n; ++k) u[k] = std::clamp(jm * z[k], -jm, jm);
  const double viol = mpc_reference_violation(cfg, channel, n, x0, u);
  if (viol > 1e-6 || std::fabs(u[0] - u[1]) > 1e-6) return control::MpcStatus::kInfeasible;
  if (r == NLOPT_MAXEVAL_REACHED) return control::MpcStatus::kNotConverged;
  if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED) return control::MpcStatus::kNotConverged;
  return control::MpcStatus::kOk;
}

}  // namespace irbl::reference
