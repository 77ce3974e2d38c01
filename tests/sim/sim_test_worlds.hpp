#pragma once
// Shared by the simulator's world tests: random unit directions and generated worlds at a fixed
// density (no tau tuning, so the tests stay fast).
#include <cmath>
#include <cstdint>
#include <numbers>

#include "irbl/hal/sim/sim_rng.hpp"
#include "irbl/hal/sim/world.hpp"
#include "irbl/hal/sim/world_generators.hpp"

namespace sim_test {

inline irbl::Vec3 random_unit(irbl::hal::sim::SimRng& rng) {
  const double z = rng.uniform(-1.0, 1.0);
  const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
  const double s = std::sqrt(1.0 - z * z);
  return irbl::Vec3(s * std::cos(a), s * std::sin(a), z);
}

inline irbl::hal::sim::World generated(irbl::hal::sim::Scenario scenario, std::uint64_t seed, double density) {
  irbl::hal::sim::GeneratorParams p;
  p.scenario = scenario;
  p.robots = scenario == irbl::hal::sim::Scenario::kSingle ? 1 : 5;
  p.seed = seed;
  p.density = density;
  p.final_trials = 200;
  return irbl::hal::sim::generate_world(p);
}

}  // namespace sim_test
