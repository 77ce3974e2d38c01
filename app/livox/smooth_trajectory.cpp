#include "smooth_trajectory.hpp"

#include <algorithm>

namespace irbl::app {

namespace {

// Second derivatives M of the not-a-knot cubic spline through (t, y): the interior equations
// h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (slope[i] - slope[i-1]), with M[0] and
// M[n-1] eliminated by the third derivative's continuity at rows 1 and n-2; tridiagonal, solved
// by the Thomas algorithm.
std::vector<double> not_a_knot(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> h(n - 1), s(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = t[i + 1] - t[i];
    s[i] = (y[i + 1] - y[i]) / h[i];
  }
  const std::size_t m = n - 2;  // unknowns M[1] .. M[n-2]
  std::vector<double> lo(m, 0.0), di(m, 0.0), up(m, 0.0), r(m, 0.0);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = k + 1;
    lo[k] = h[i - 1];
    di[k] = 2.0 * (h[i - 1] + h[i]);
    up[k] = h[i];
    r[k] = 6.0 * (s[i] - s[i - 1]);
  }
  // M[0] = (1 + h0/h1) M[1] - (h0/h1) M[2], folded into the first row; the same at the end.
  const double a0 = h[0] / h[1];
  di[0] += h[0] * (1.0 + a0);
  if (m > 1) up[0] -= h[0] * a0;
  const double an = h[n - 2] / h[n - 3];
  di[m - 1] += h[n - 2] * (1.0 + an);
  if (m > 1) lo[m - 1] -= h[n - 2] * an;
  for (std::size_t k = 1; k < m; ++k) {  // forward elimination
    const double w = lo[k] / di[k - 1];
    di[k] -= w * up[k - 1];
    r[k] -= w * r[k - 1];
  }
  std::vector<double> M(n, 0.0);
  M[m] = r[m - 1] / di[m - 1];
  for (std::size_t k = m - 1; k-- > 0;) M[k + 1] = (r[k] - up[k] * M[k + 2]) / di[k];
  M[0] = (1.0 + a0) * M[1] - a0 * M[2];
  M[n - 1] = (1.0 + an) * M[n - 2] - an * M[n - 3];
  return M;
}

}  // namespace

bool SmoothTrajectory::build(const Trajectory& traj, std::string* error) {
  const auto& rows = traj.samples();
  if (rows.size() < 4) {
    if (error) *error = "a smooth trajectory needs at least 4 rows";
    return false;
  }
  t_.clear();
  for (auto& c : y_) c.clear();
  Eigen::Quaterniond prev = rows.front().q;
  for (const TrajectorySample& s : rows) {
    Eigen::Quaterniond q = s.q;
    if (q.dot(prev) < 0) q.coeffs() = -q.coeffs();  // the same attitude, on the side of the last row
    prev = q;
    t_.push_back(s.t);
    const double v[kChannels] = {s.p.x(), s.p.y(), s.p.z(), q.w(), q.x(), q.y(), q.z()};
    for (int c = 0; c < kChannels; ++c) y_[static_cast<std::size_t>(c)].push_back(v[c]);
  }
  for (int c = 0; c < kChannels; ++c) m_[static_cast<std::size_t>(c)] = not_a_knot(t_, y_[static_cast<std::size_t>(c)]);
  return true;
}

SmoothTrajectory::Eval SmoothTrajectory::eval(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i =
      std::min<std::size_t>(static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - t_.begin() - 1, 0)), t_.size() - 2);
  const double h = t_[i + 1] - t_[i], b = t - t_[i], a = t_[i + 1] - t;
  Eval e;
  for (std::size_t c = 0; c < kChannels; ++c) {
    const double m0 = m_[c][i], m1 = m_[c][i + 1], y0 = y_[c][i], y1 = y_[c][i + 1];
    const double c0 = y0 / h - m0 * h / 6.0, c1 = y1 / h - m1 * h / 6.0;
    e.y[c] = m0 * a * a * a / (6.0 * h) + m1 * b * b * b / (6.0 * h) + c0 * a + c1 * b;
    e.d1[c] = -m0 * a * a / (2.0 * h) + m1 * b * b / (2.0 * h) - c0 + c1;
    e.d2[c] = m0 * a / h + m1 * b / h;
  }
  return e;
}

SmoothState SmoothTrajectory::at(double t) const {
  const Eval e = eval(t);
  SmoothState s;
  s.p = {e.y[0], e.y[1], e.y[2]};
  s.v = {e.d1[0], e.d1[1], e.d1[2]};
  s.a = {e.d2[0], e.d2[1], e.d2[2]};
  // q = u / |u| with u the spline of the components; dq/dt = (du - q (q . du)) / |u|, and the body
  // rate is the vector part of 2 conj(q) dq/dt.
  const Eigen::Vector4d u(e.y[3], e.y[4], e.y[5], e.y[6]), du(e.d1[3], e.d1[4], e.d1[5], e.d1[6]);
  const double n = u.norm();
  const Eigen::Vector4d q = u / n, dq = (du - q * q.dot(du)) / n;
  s.q = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  const Eigen::Quaterniond dqq(dq[0], dq[1], dq[2], dq[3]);
  const Eigen::Quaterniond w = s.q.conjugate() * dqq;
  s.w_body = 2.0 * w.vec();
  return s;
}

}  // namespace irbl::app
