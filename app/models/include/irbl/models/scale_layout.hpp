#pragma once
// Start/goal layouts of the scale scenarios (world_generators.hpp: swarm, swap and their forest
// variants). Neighbouring starts are `spacing` apart for every N, by default the arc spacing of the
// crossing scenario at N = 10: 10 robots on its 17 m circle are 2 pi 17 m / 10 = 10.68 m apart
// along the arc. So the robots start as far apart as in the paper's crossing and only their
// number grows.
//
//  swarm  start i on the circle of radius N spacing / (2 pi) at angle 2 pi i / N, goal antipodal.
//  swap   starts on a square grid of ceil(sqrt N) columns (row-major from the min corner, centred
//         on the centre of the columns x rows box, `spacing` apart); the robots are paired by a
//         uniformly random perfect matching drawn from the seed, and each one's goal is its
//         partner's start. With odd N one robot is left unpaired, drawn from the robots whose
//         mirror cell across the grid centre holds no robot; its goal is that mirror (an empty
//         cell of the last row). In a full grid (N = 1, 9, 25, 49) the only such robot is the one
//         at the centre, its own mirror: it stays (goal = start).
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "irbl/geometry/types.hpp"
#include "irbl/models/world.hpp"

namespace irbl::models {

/// Arc spacing of the crossing scenario's N = 10 starts on its R = 17 m circle (m).
inline constexpr double kScaleSpacing = 2.0 * std::numbers::pi * 17.0 / 10.0;

/// swarm: radius whose N starts are `spacing` apart along the circle.
[[nodiscard]] double swarm_radius(std::size_t n, double spacing = kScaleSpacing);
[[nodiscard]] std::vector<RobotTask> swarm_tasks(std::size_t n, double z, double spacing = kScaleSpacing);

struct SwapGrid {
  std::size_t columns = 1, rows = 1;
  double spacing = kScaleSpacing;
  /// Centre of cell k (row-major) at height z; the grid centre is the origin.
  [[nodiscard]] Vec3 cell(std::size_t k, double z) const;
  /// Index of the cell mirrored through the grid centre (columns * rows - 1 - k).
  [[nodiscard]] std::size_t mirror(std::size_t k) const { return columns * rows - 1 - k; }
};
[[nodiscard]] SwapGrid swap_grid(std::size_t n, double spacing = kScaleSpacing);

/// partner[i]: the robot whose start is robot i's goal. partner[partner[i]] == i; the only fixed
/// point (odd N) is the unpaired robot. Same seed, same pairing.
[[nodiscard]] std::vector<std::size_t> swap_partners(std::size_t n, std::uint64_t seed);
[[nodiscard]] std::vector<RobotTask> swap_tasks(std::size_t n, double z, std::uint64_t seed,
                                                double spacing = kScaleSpacing);

}  // namespace irbl::models
