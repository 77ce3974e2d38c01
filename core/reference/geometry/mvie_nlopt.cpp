// NLopt SLSQP reference for the MVIE (see mvie_nlopt.hpp).
#include "irbl/reference/mvie_nlopt.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <vector>

namespace irbl::reference {
namespace {

struct Faces {
  std::span<const geom::HalfSpace> faces;
};

// x = [c0 c1 c2 L00 L10 L20 L11 L21 L22]
constexpr int kRow[6] = {0, 1, 2, 1, 2, 2};
constexpr int kCol[6] = {0, 0, 0, 1, 1, 2};

double neg_log_det(unsigned n, const double* x, double* grad, void*) {
  if (grad != nullptr) {
    for (unsigned i = 0; i < n; ++i) grad[i] = 0.0;
    grad[3] = -1.0 / x[3];
    grad[6] = -1.0 / x[6];
    grad[8] = -1.0 / x[8];
  }
  return -(std::log(x[3]) + std::log(x[6]) + std::log(x[8]));
}

void face_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto* f = static_cast<const Faces*>(data);
  for (unsigned i = 0; i < m; ++i) {
    const geom::HalfSpace& h = f->faces[i];
    double v[3] = {0.0, 0.0, 0.0};
    for (int a = 0; a < 6; ++a) v[kCol[a]] += x[3 + a] * h.n[kRow[a]];
    const double vn = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    result[i] = vn + h.n[0] * x[0] + h.n[1] * x[1] + h.n[2] * x[2] - h.d;
    if (grad != nullptr) {
      double* g = grad + static_cast<std::size_t>(i) * n;
      for (int k = 0; k < 3; ++k) g[k] = h.n[k];
      for (int a = 0; a < 6; ++a) g[3 + a] = vn > 0.0 ? v[kCol[a]] / vn * h.n[kRow[a]] : 0.0;
    }
  }
}

double neg_r(unsigned, const double* x, double* grad, void*) {
  if (grad != nullptr) {
    grad[0] = grad[1] = grad[2] = 0.0;
    grad[3] = -1.0;
  }
  return -x[3];
}

void cheb_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto* f = static_cast<const Faces*>(data);
  for (unsigned i = 0; i < m; ++i) {
    const geom::HalfSpace& h = f->faces[i];
    const double nn = h.n.norm();
    result[i] = h.n[0] * x[0] + h.n[1] * x[1] + h.n[2] * x[2] + nn * x[3] - h.d;
    if (grad != nullptr) {
      double* g = grad + static_cast<std::size_t>(i) * n;
      g[0] = h.n[0];
      g[1] = h.n[1];
      g[2] = h.n[2];
      g[3] = nn;
    }
  }
}

}  // namespace

MvieNloptResult mvie_nlopt(std::span<const geom::HalfSpace> faces, double xtol_rel, int max_eval) {
  MvieNloptResult out;
  Faces data{faces};
  const auto m = static_cast<unsigned>(faces.size());
  // 1) Chebyshev ball by SLSQP (linear programme), from the origin.
  std::vector<double> y = {0.0, 0.0, 0.0, 0.0};
  {
    nlopt::opt opt(nlopt::LD_SLSQP, 4);
    opt.set_min_objective(neg_r, nullptr);
    opt.add_inequality_mconstraint(cheb_constraints, &data, std::vector<double>(m, 1e-12));
    opt.set_xtol_rel(1e-12);
    opt.set_maxeval(2000);
    double f = 0.0;
    try {
      opt.optimize(y, f);
    } catch (const nlopt::roundoff_limited&) {
      // y is NLopt's last iterate: usable when it is a strictly inscribed ball (checked below).
    } catch (const std::exception&) {
      out.nlopt_code = -100;
      return out;
    }
    std::vector<double> cv(m);
    cheb_constraints(m, cv.data(), 4, y.data(), nullptr, &data);
    double worst = -HUGE_VAL;
    for (double v : cv) worst = std::max(worst, v);
    if (!(y[3] > 0.0) || worst > 1e-9) {
      out.nlopt_code = -101;
      return out;
    }
  }
  // 2) MVIE by SLSQP from the ball shrunk by 10 %.
  std::vector<double> x = {y[0], y[1], y[2], 0.9 * y[3], 0.0, 0.0, 0.9 * y[3], 0.0, 0.9 * y[3]};
  nlopt::opt opt(nlopt::LD_SLSQP, 9);
  std::vector<double> lb(9, -HUGE_VAL);
  lb[3] = lb[6] = lb[8] = 1e-9;
  opt.set_lower_bounds(lb);
  opt.set_min_objective(neg_log_det, nullptr);
  opt.add_inequality_mconstraint(face_constraints, &data, std::vector<double>(m, 1e-12));
  opt.set_xtol_rel(xtol_rel);
  opt.set_ftol_abs(1e-14);
  opt.set_maxeval(max_eval);
  double f = 0.0;
  nlopt::result r = nlopt::FAILURE;
  try {
    r = opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    r = nlopt::ROUNDOFF_LIMITED;  // accepted when the last iterate is inscribed (checked below)
  } catch (const std::exception&) {
    out.nlopt_code = -100;
    return out;
  }
  out.nlopt_code = static_cast<int>(r);
  out.evaluations = opt.get_numevals();
  out.ellipsoid.c = Vec3(x[0], x[1], x[2]);
  out.ellipsoid.L.setZero();
  for (int a = 0; a < 6; ++a) out.ellipsoid.L(kRow[a], kCol[a]) = x[static_cast<std::size_t>(3 + a)];
  std::vector<double> viol(m);
  face_constraints(m, viol.data(), 9, x.data(), nullptr, &data);
  double worst = -HUGE_VAL;
  for (double v : viol) worst = std::max(worst, v);
  out.ok = (r > 0 || r == nlopt::ROUNDOFF_LIMITED) && worst <= 1e-7;
  return out;
}

}  // namespace irbl::reference
