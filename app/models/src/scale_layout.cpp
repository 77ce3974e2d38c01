#include "irbl/models/scale_layout.hpp"

#include <algorithm>
#include <cmath>

#include "irbl/models/sim_rng.hpp"

namespace irbl::models {

namespace {

// Uniform index in [0, n) (n >= 1).
std::size_t draw_index(SimRng& rng, std::size_t n) {
  return std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
}

}  // namespace

double swarm_radius(std::size_t n, double spacing) {
  return static_cast<double>(std::max<std::size_t>(n, 1)) * spacing / (2.0 * std::numbers::pi);
}

std::vector<RobotTask> swarm_tasks(std::size_t n, double z, double spacing) {
  n = std::max<std::size_t>(n, 1);
  const double r = swarm_radius(n, spacing);
  std::vector<RobotTask> t;
  t.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    const Vec3 s(r * std::cos(a), r * std::sin(a), z);
    t.push_back({s, Vec3(-s.x(), -s.y(), z)});
  }
  return t;
}

Vec3 SwapGrid::cell(std::size_t k, double z) const {
  const double col = static_cast<double>(k % columns);
  const double row = static_cast<double>(k / columns);
  return Vec3((col - 0.5 * static_cast<double>(columns - 1)) * spacing,
              (row - 0.5 * static_cast<double>(rows - 1)) * spacing, z);
}

SwapGrid swap_grid(std::size_t n, double spacing) {
  n = std::max<std::size_t>(n, 1);
  SwapGrid g;
  g.columns = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  while (g.columns * g.columns < n) ++g.columns;  // exact ceil(sqrt n) whatever the rounding
  while (g.columns > 1 && (g.columns - 1) * (g.columns - 1) >= n) --g.columns;
  g.rows = (n + g.columns - 1) / g.columns;
  g.spacing = spacing;
  return g;
}

std::vector<std::size_t> swap_partners(std::size_t n, std::uint64_t seed) {
  std::vector<std::size_t> partner(n);
  if (n == 0) return partner;
  SimRng rng(seed * 0xD1B54A32D192ED03ULL + 0x5A9);  // its own stream: not the trees' candidates
  std::vector<std::size_t> rest;
  rest.reserve(n);
  if (n % 2 == 1) {
    const SwapGrid g = swap_grid(n);
    std::vector<std::size_t> eligible;
    for (std::size_t k = 0; k < n; ++k)
      if (g.mirror(k) >= n) eligible.push_back(k);
    if (eligible.empty()) eligible.push_back(g.mirror(0) / 2);  // full odd grid: the centre cell
    const std::size_t u = eligible[draw_index(rng, eligible.size())];
    partner[u] = u;
    for (std::size_t k = 0; k < n; ++k)
      if (k != u) rest.push_back(k);
  } else {
    for (std::size_t k = 0; k < n; ++k) rest.push_back(k);
  }
  // Fisher-Yates, then consecutive pairs: every perfect matching of `rest` equally likely.
  for (std::size_t i = rest.size(); i > 1; --i) std::swap(rest[i - 1], rest[draw_index(rng, i)]);
  for (std::size_t i = 0; i + 1 < rest.size(); i += 2) {
    partner[rest[i]] = rest[i + 1];
    partner[rest[i + 1]] = rest[i];
  }
  return partner;
}

std::vector<RobotTask> swap_tasks(std::size_t n, double z, std::uint64_t seed, double spacing) {
  n = std::max<std::size_t>(n, 1);
  const SwapGrid g = swap_grid(n, spacing);
  const std::vector<std::size_t> partner = swap_partners(n, seed);
  std::vector<RobotTask> t(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i].start = g.cell(i, z);
    const std::size_t goal_cell = partner[i] != i ? partner[i] : g.mirror(i);
    t[i].goal = g.cell(goal_cell, z);
  }
  return t;
}

}  // namespace irbl::models
