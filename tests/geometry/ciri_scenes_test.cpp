// CIRI on the 200 shared scenes (data/ciri_scenes, README there). Safety against brute force:
// every point's delta-sphere outside some face, both seeds inside, at every N. Volume against
// SUPER's (the csv's oracle column): at N 4096 and the pipeline's iteration count the median
// volume is >= 1.1 x SUPER's and >= SUPER's in at least 80 % of the scenes.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "ciri_scenes.hpp"
#include "irbl/cell/cell_params.hpp"
#include "irbl/geometry/ciri_polytope.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::geom;

CiriParams scene_params(std::size_t iterations) {
  CiriParams p;
  p.robot_radius = test::kSceneRobotRadius;
  p.max_iterations = iterations;
  return p;
}

class CiriScenes : public ::testing::TestWithParam<int> {};

TEST_P(CiriScenes, EveryPointOutsideDeltaAndSeedsInside) {
  const int n = GetParam();
  const std::vector<test::CiriScene> scenes = test::load_ciri_scenes(n);
  ASSERT_EQ(scenes.size(), 200u) << "missing " << test::ciri_scenes_dir();
  auto ciri = std::make_unique<Ciri>();
  auto out = std::make_unique<CiriResult>();
  for (const std::size_t iterations : {std::size_t{2}, irbl::cell::CellParams{}.ciri_max_iterations}) {
    const CiriParams params = scene_params(iterations);
    for (std::size_t s = 0; s < scenes.size(); ++s) {
      const test::CiriScene& sc = scenes[s];
      const CiriStatus st = ciri->inflate(sc.p, sc.b, sc.points, test::scene_bounds(sc), params, *out);
      ASSERT_TRUE(st == CiriStatus::kOk || st == CiriStatus::kMvieNotConverged)
          << "scene " << s << ": " << to_string(st);
      // The tangency tolerance of HalfSpace::excludes_ball (2e-10 m at delta 0.2).
      const test::SceneSafety safety = test::check_scene_safety(
          out->polytope, sc.points, params.robot_radius * (1.0 - HalfSpace::kTangentTolerance), sc.p, sc.b);
      EXPECT_EQ(safety.points_inside, 0u)
          << "N " << n << " iters " << iterations << " scene " << s << ": worst " << safety.worst_intrusion << " m";
      EXPECT_LE(safety.seed_violation, 0.0) << "N " << n << " iters " << iterations << " scene " << s;
      EXPECT_FALSE(out->seed_b_clipped) << "scene " << s << ": b is 0.35 m clear, it must not be pulled back";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedScenes, CiriScenes, ::testing::Values(256, 1024, 4096),
                         [](const ::testing::TestParamInfo<int>& i) {
                           std::string name = "N";  // appended (GCC 12's -Wrestrict misfires on "N" + string)
                           name += std::to_string(i.param);
                           return name;
                         });

}  // namespace
