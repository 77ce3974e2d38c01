#include "irbl/cell/ball_centroid.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace irbl::cell {

namespace {

// 8-point Gauss-Legendre nodes/weights on [-1, 1].
constexpr std::array<double, 8> kNodes = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                          -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                          0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kWeights = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                            0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                            0.2223810344533745, 0.1012285362903763};
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxPanels = 48;

struct Moments {
  double mass = 0.0;    // int psi A ds
  double moment = 0.0;  // int psi M ds (along w)
};

// Integrates over [s0, s1] with panels about `panel` wide; psi is taken relative to s_ref (avoids
// underflow when s/beta is large: the common factor cancels in the ratio).
void integrate(double s0, double s1, double s_ref, double beta, double r, double dist, bool planar, Moments& m) {
  if (!(s1 > s0)) return;
  const int panels = std::clamp(static_cast<int>(std::ceil((s1 - s0) / beta)), 4, kMaxPanels);
  const double width = (s1 - s0) / static_cast<double>(panels);
  for (int k = 0; k < panels; ++k) {
    const double mid = s0 + (static_cast<double>(k) + 0.5) * width;
    for (std::size_t g = 0; g < kNodes.size(); ++g) {
      const double s = mid + 0.5 * width * kNodes[g];
      const double a = std::clamp((s * s + dist * dist - r * r) / (2.0 * s * dist), -1.0, 1.0);
      const double w = kWeights[g] * 0.5 * width * std::exp(-(s - s_ref) / beta);
      if (planar) {
        m.mass += w * 2.0 * s * std::acos(a);
        m.moment += w * 2.0 * s * s * std::sqrt(std::max(0.0, 1.0 - a * a));
      } else {
        m.mass += w * 2.0 * kPi * s * s * (1.0 - a);
        m.moment += w * kPi * s * s * s * (1.0 - a * a);
      }
    }
  }
}

}  // namespace

Vec3 ball_centroid(const Vec3& p, double r_s, const Vec3& p_bar_in, double beta, bool planar) {
  Vec3 p_bar = p_bar_in;
  if (planar) p_bar.z() = p.z();
  const Vec3 axis = p - p_bar;
  const double dist = axis.norm();
  if (!(dist > 1e-9 * std::max(1.0, r_s)) || !(beta > 0.0) || !(r_s > 0.0)) return p;
  const Vec3 w = axis / dist;
  const double s_lo = std::max(0.0, dist - r_s);
  const double s_hi = dist + r_s;
  const double s_end = std::min(s_hi, s_lo + 60.0 * beta);  // psi(s_end)/psi(s_lo) <= e^-60
  const double kink = std::fabs(r_s - dist);                // where the cap starts/stops being a full shell
  Moments m;
  if (kink > s_lo && kink < s_end) {
    integrate(s_lo, kink, s_lo, beta, r_s, dist, planar, m);
    integrate(kink, s_end, s_lo, beta, r_s, dist, planar, m);
  } else {
    integrate(s_lo, s_end, s_lo, beta, r_s, dist, planar, m);
  }
  if (!(m.mass > 0.0)) return p;
  return p_bar + w * (m.moment / m.mass);
}

}  // namespace irbl::cell
