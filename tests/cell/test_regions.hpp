#pragma once
// Random cells for the cell-module tests: ball S + CWVD faces of random neighbours + separating
// planes of random obstacle points (the fallback C), built with the module's own pieces; the tests
// then check the sampled B against the raw inputs by brute force.
#include <random>
#include <vector>

#include "irbl/cell/cell_region.hpp"
#include "irbl/cell/cwvd.hpp"
#include "irbl/cell/separating_halfspaces.hpp"

namespace irbl::cell::test {

struct RandomCell {
  CellRegion region;
  std::vector<Vec3> neighbours;
  std::vector<Vec3> obstacles;
  double delta = 0.2;
};

inline bool make_random_cell(std::mt19937& rng, double r_s, int n_neighbours, int n_obstacles, bool planar,
                             SeparatingHalfSpaces& sep, RandomCell& out) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  out = RandomCell{};
  out.region.center = Vec3(u(rng), u(rng), u(rng));
  out.region.radius = r_s;
  out.region.planar = planar;
  const Vec3 p = out.region.center;
  for (int i = 0; i < n_neighbours; ++i) {
    const Vec3 nb = p + Vec3(u(rng), u(rng), planar ? 0.0 : u(rng)).normalized() * (0.8 + 0.5 * r_s * (1 + u(rng)));
    geom::HalfSpace h;
    if (cwvd_halfspace(p, out.delta, nb, 0.2, 0.5, &h) != CwvdStatus::kOk) return false;
    out.neighbours.push_back(nb);
    (void)out.region.faces.push_back(h);
  }
  for (int i = 0; i < n_obstacles; ++i) {
    const Vec3 o = p + Vec3(u(rng), u(rng), u(rng)) * (r_s + 0.5);
    if ((o - p).norm() > 0.6) out.obstacles.push_back(o);
  }
  geom::Polytope c;
  std::uint32_t added = 0;
  if (sep.build(p, out.obstacles, out.delta, r_s, c, added) != SeparationStatus::kOk) return false;
  for (const auto& h : c.faces())
    if (out.region.faces.push_back(h) != ContainerStatus::kOk) return false;
  return true;
}

}  // namespace irbl::cell::test
