#pragma once
// Scenario worlds of the paper's section V, seedable and tuned to a target traversability tau
// (eq. 8). Density tuning: obstacles are drawn from one seeded candidate sequence and the first M
// accepted are kept, so tau falls (almost) monotonically with M; M is found by bisection on a
// Monte Carlo tau with a fixed seed (common random numbers), then tau is re-measured with more
// trials and recorded in the world.
//
//  single             N robots (normally 1) from x = -L/2 to x = +L/2 (L = 35 m) through a
//                     clutter field of poles, trees and wall boxes (|x| <= 14, |y| <= 12).
//  crossing           N robots on a circle of radius R = 17 m (paths ~34 m), each to the
//                     antipodal point; no obstacles (tau not defined: NaN).
//  crossing-obstacles the same with poles, trees and boxes in the disc |p| <= 9 m.
//  forest             N robots in a column at x = -L/2 crossing a forest (|x| <= L/2 - 2.5 m,
//                     |y| <= 15 m: trunks, branch spheres, canopy spheres) to x = +L/2.
// Scale scenarios (scale_layout.hpp: starts `scale_spacing` apart whatever N):
//  swarm              N robots on a circle of radius N spacing / (2 pi), each to the antipodal
//                     point; no obstacles.
//  swap               N robots on a square grid, each to the start of a random partner; no obstacles.
//  swarm-forest,      the same among the forest's trees (same elements and target tau) filling the
//  swap-forest        region the robots cross: the disc of the circle, or the grid's box of
//                     spacing x spacing cells; no tree within start_clearance + delta of a start
//                     or goal.
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include "irbl/models/scale_layout.hpp"
#include "irbl/models/traversability_mc.hpp"
#include "irbl/models/world.hpp"

namespace irbl::models {

enum class Scenario : std::uint8_t {
  kSingle,
  kCrossing,
  kCrossingObstacles,
  kForest,
  kSwarm,
  kSwarmForest,
  kSwap,
  kSwapForest
};

const char* to_string(Scenario s);
bool parse_scenario(std::string_view name, Scenario* out);

struct GeneratorParams {
  Scenario scenario = Scenario::kSingle;
  std::size_t robots = 1;
  std::uint64_t seed = 1;
  /// Target tau (m) for a robot of radius `delta`. NaN: the scenario's default (paper values:
  /// single 2.036, crossing-obstacles 6.56, forest and the scale forests 8.67).
  double target_tau = std::numeric_limits<double>::quiet_NaN();
  double delta = 0.2;
  /// Obstacles (trees/poles/boxes) per 100 m^2 of the field; set (not NaN) to skip tuning.
  double density = std::numeric_limits<double>::quiet_NaN();
  double flight_z = 2.0;                 ///< start/goal height (m)
  double path_length = 35.0;             ///< single/forest start-to-goal distance (m)
  double circle_radius = 17.0;           ///< crossing scenarios (m)
  double robot_spacing = 3.0;            ///< forest/single column spacing (m)
  double scale_spacing = kScaleSpacing;  ///< swarm arc / swap grid spacing of the starts (m)
  double start_clearance = 2.0;          ///< no obstacle closer than this (+delta) to any start or goal (m)
  double reflective_fraction = 0.0;      ///< share of obstacles given a retro-reflective value (false positives)
  double tau_tolerance = 0.05;           ///< relative tolerance of the bisection
  std::uint64_t final_trials = 2000;     ///< trials of the tuning and of the recorded tau
  double tau_cap = 20.0;
};

struct GeneratorInfo {
  bool ok = false;
  std::string message;
  double density = 0.0;      ///< per 100 m^2, as used
  std::size_t elements = 0;  ///< trees/poles/boxes placed (each may be several primitives)
  int iterations = 0;        ///< bisection steps
};

/// Builds, indexes and returns the world (tasks = starts/goals, tau recorded, params_json filled).
World generate_world(const GeneratorParams& p, GeneratorInfo* info = nullptr);

/// The tau measurement config a generated world uses (region, cap, trials, seed).
TauConfig tau_config_for(const GeneratorParams& p, std::uint64_t trials);

}  // namespace irbl::models
