// The world-side tau (hal/sim traversability_mc) against the map module's traversability() on
// the same analytic worlds: two independent implementations of eq. (8). With different seeds they
// must agree within 4 combined standard errors. With the same seed they agree to round-off: both
// use xoshiro256** seeded through splitmix64 and draw start (x, y, z) then heading in the same
// order, so they run the very same trials (checked, as it pins the sampling choices together).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "irbl/models/world_generators.hpp"
#include "irbl/models/world_travel.hpp"

namespace {

using namespace irbl::models;

TEST(TauCompare, WorldSideMonteCarloAgreesWithMapModule) {
  for (const auto& [s, tau] : {std::pair{Scenario::kForest, 8.67}, std::pair{Scenario::kSingle, 2.036}}) {
    GeneratorParams p;
    p.scenario = s;
    p.robots = 5;
    p.seed = 2;
    p.target_tau = tau;
    p.final_trials = 800;
    const World w = generate_world(p);
    TauConfig cfg = tau_config_for(p, 3000);
    const TauResult mine = estimate_traversability(w, cfg);
    const WorldTravel travel(w);
    const irbl::map::TraversabilityResult theirs = irbl::map::traversability(travel, to_map_config(cfg));
    ASSERT_EQ(theirs.status, irbl::map::TraversabilityStatus::kOk);
    ASSERT_TRUE(mine.ok);
    EXPECT_NEAR(mine.tau, theirs.tau, 1e-6 * mine.tau) << to_string(s) << ": same seed, same trials";
    irbl::map::TraversabilityConfig other = to_map_config(cfg);
    other.seed = 777;
    const irbl::map::TraversabilityResult indep = irbl::map::traversability(travel, other);
    ASSERT_EQ(indep.status, irbl::map::TraversabilityStatus::kOk);
    const double tol = 4.0 * std::hypot(mine.std_error, indep.std_error);
    std::printf("%s: hal-sim tau %.3f +- %.3f, map tau (same seed) %.3f, map tau (seed 777) %.3f +- %.3f\n", to_string(s),
                mine.tau, mine.std_error, theirs.tau, indep.tau, indep.std_error);
    EXPECT_NEAR(mine.tau, indep.tau, tol) << to_string(s);
  }
}

}  // namespace
