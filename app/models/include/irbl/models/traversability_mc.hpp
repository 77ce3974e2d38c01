#pragma once
// World-side Monte Carlo traversability, eq. (8) of the paper: tau = (1/n) sum_l d_l, where d_l is
// the straight-line distance a robot sphere of radius delta travels from a random collision-free
// start in a random direction until it touches an obstacle. Written to the definition so it can be
// compared with the map module's tau when that lands.
//
// Choices (configurable, stored with every tau in the world file):
//  - starts are uniform in a box (or disc) region (the obstacle field), redrawn until the sphere is free
//    (distance to every obstacle >= delta and, with the ground on, height >= delta);
//  - directions are horizontal (planar = true, the robots fly at roughly constant height) or
//    uniform on the sphere (planar = false, then the ground also stops a trial);
//  - a trial stops at `cap` metres (open space would otherwise count without bound);
//  - censor_at_region_edge (the generators' choice): the region is the obstacle field, a trial also
//    stops where the robot centre leaves it, and tau = sum d_l / (trials that ended in contact), the
//    censored maximum-likelihood mean free path (see irbl/map/traversability.hpp, kCensoredAtRegion).
//    Without it, rays leaving a finite field count `cap` metres each and a dense field reads as open:
//    a forest tuned that way to tau = 4.17 m for delta = 1 m has a censored tau of 1.78 m, its
//    inflated trunks past the percolation threshold, so no 2 m robot could cross it;
//  - travel is sphere-traced on the exact distance field, stopping within `contact_tol` of contact.
#include <cstdint>

#include "irbl/models/world.hpp"

namespace irbl::models {

struct TauConfig {
  double delta = 0.2;           ///< robot radius (m)
  std::uint64_t trials = 2000;  ///< n of eq. (8)
  std::uint64_t seed = 1;
  double cap = 20.0;  ///< longest distance one trial counts (m)
  Vec3 region_lo = Vec3(-10.0, -10.0, 1.0);
  Vec3 region_hi = Vec3(10.0, 10.0, 3.0);
  /// > 0: starts are drawn in the x-y disc of this radius around the region's centre (the
  /// crossing-obstacles field is a disc); 0: in the whole box.
  double region_disc_radius = 0.0;
  bool planar = true;
  double contact_tol = 1e-3;
  bool censor_at_region_edge = false;
};

struct TauResult {
  double tau = 0.0;          ///< mean distance (m)
  double std_error = 0.0;    ///< standard error of the mean (m)
  std::uint64_t trials = 0;  ///< trials counted
  std::uint64_t rejected_starts = 0;
  std::uint64_t contacts =
      0;            ///< trials that ended touching an obstacle (censored: the others left the field or hit cap)
  bool ok = false;  ///< false: no free start could be drawn
  // Censored with no contact: tau and std_error are +inf (ok stays true).
};

/// Measures eq. (8) on an indexed world. Deterministic for a given config.
TauResult estimate_traversability(const World& world, const TauConfig& cfg);

/// Distance the sphere of radius delta travels from p along unit direction u before touching an
/// obstacle (or the ground when include_ground), capped at cap. Exported for tests.
double free_travel_distance(const World& world, const Vec3& p, const Vec3& u, double delta, double cap,
                            bool include_ground, double contact_tol = 1e-3);

/// Copies cfg and the result into world->tau (method "hal-sim-montecarlo").
void record_tau(World* world, const TauConfig& cfg, const TauResult& r);

}  // namespace irbl::models
