#pragma once
// Shared by the simulator's world tests: random unit directions and generated worlds at a fixed
// density (no tau tuning, so the tests stay fast).
#include <cmath>
#include <cstdint>
#include <numbers>

#include "irbl/models/sim_rng.hpp"
#include "irbl/models/world.hpp"
#include "irbl/models/world_generators.hpp"

namespace sim_test {

inline irbl::Vec3 random_unit(irbl::models::SimRng& rng) {
  const double z = rng.uniform(-1.0, 1.0);
  const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
  const double s = std::sqrt(1.0 - z * z);
  return irbl::Vec3(s * std::cos(a), s * std::sin(a), z);
}

inline irbl::models::World generated(irbl::models::Scenario scenario, std::uint64_t seed, double density) {
  irbl::models::GeneratorParams p;
  p.scenario = scenario;
  p.robots = scenario == irbl::models::Scenario::kSingle ? 1 : 5;
  p.seed = seed;
  p.density = density;
  p.final_trials = 200;
  return irbl::models::generate_world(p);
}

}  // namespace sim_test
