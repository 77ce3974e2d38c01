// CIRI on the 200 shared scenes (data/ciri_scenes, README there). Safety against brute force:
// every point's delta-sphere outside some face, both seeds inside, at every N and for both starts.
// Volume against SUPER's (the csv's oracle column; volumes exact from the faces): at N 4096 and
// the pipeline's iteration count the median volume is >= 1.1 x SUPER's and >= SUPER's in at least
// 80 % of the scenes. No heap allocation in any of the 4096-point inflations.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "ciri_scenes.hpp"
#include "eigen_no_malloc.hpp"
#include "irbl/cell/cell_params.hpp"
#include "irbl/geometry/ciri_polytope.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::geom;

CiriParams scene_params(std::size_t iterations, CiriStart start) {
  CiriParams p;
  p.robot_radius = test::kSceneRobotRadius;
  p.max_iterations = iterations;
  p.start = start;
  return p;
}

const std::size_t kPipelineIterations = irbl::cell::CellParams{}.ciri_max_iterations;

class CiriScenes : public ::testing::TestWithParam<int> {};

TEST_P(CiriScenes, EveryPointOutsideDeltaAndSeedsInside) {
  const int n = GetParam();
  const std::vector<test::CiriScene> scenes = test::load_ciri_scenes(n);
  ASSERT_EQ(scenes.size(), 200u) << "missing " << test::ciri_scenes_dir();
  auto ciri = std::make_unique<Ciri>();
  auto out = std::make_unique<CiriResult>();
  for (const CiriStart start : {CiriStart::kLineSeed, CiriStart::kNeedle}) {
    for (const std::size_t iterations : {std::size_t{2}, kPipelineIterations}) {
      const CiriParams params = scene_params(iterations, start);
      std::string what = "N ";  // appended (GCC 12's -Wrestrict misfires on "literal" + string)
      what += std::to_string(n);
      what += " iters ";
      what += std::to_string(iterations);
      what += start == CiriStart::kLineSeed ? " line seed" : " needle";
      for (std::size_t s = 0; s < scenes.size(); ++s) {
        const test::CiriScene& sc = scenes[s];
        const CiriStatus st = ciri->inflate(sc.p, sc.b, sc.points, test::scene_bounds(sc), params, *out);
        ASSERT_TRUE(st == CiriStatus::kOk || st == CiriStatus::kMvieNotConverged)
            << what << " scene " << s << ": " << to_string(st);
        // The tangency tolerance of HalfSpace::excludes_ball (2e-10 m at delta 0.2).
        const test::SceneSafety safety = test::check_scene_safety(
            out->polytope, sc.points, params.robot_radius * (1.0 - HalfSpace::kTangentTolerance), sc.p, sc.b);
        EXPECT_EQ(safety.points_inside, 0u) << what << " scene " << s << ": worst " << safety.worst_intrusion << " m";
        EXPECT_LE(safety.seed_violation, 0.0) << what << " scene " << s;
        EXPECT_FALSE(out->seed_b_clipped) << what << " scene " << s << ": b is 0.35 m clear, it must stay";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedScenes, CiriScenes, ::testing::Values(256, 1024, 4096),
                         [](const ::testing::TestParamInfo<int>& i) {
                           std::string name = "N";  // appended (GCC 12's -Wrestrict misfires on "N" + string)
                           name += std::to_string(i.param);
                           return name;
                         });

TEST(CiriScenesVolume, LineSeedBeatsSuperAtThePipelinesIterations) {
  const std::vector<test::CiriScene> scenes = test::load_ciri_scenes(4096);
  ASSERT_EQ(scenes.size(), 200u) << "missing " << test::ciri_scenes_dir();
  const auto ref = test::load_super_reference();
  const auto row = ref.find({4096, static_cast<int>(kPipelineIterations)});
  ASSERT_NE(row, ref.end()) << "reference_super.csv has no N 4096, iters " << kPipelineIterations;
  ASSERT_EQ(row->second.size(), scenes.size());
  auto ciri = std::make_unique<Ciri>();
  auto out = std::make_unique<CiriResult>();
  const CiriParams params = scene_params(kPipelineIterations, CiriStart::kLineSeed);
  std::vector<double> ours;
  std::vector<double> super;
  std::size_t at_least_super = 0;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    const test::CiriScene& sc = scenes[s];
    (void)ciri->inflate(sc.p, sc.b, sc.points, test::scene_bounds(sc), params, *out);
    const double v = test::polytope_volume(out->polytope, sc.p);
    ours.push_back(v);
    super.push_back(row->second[s].volume);
    at_least_super += v >= row->second[s].volume ? 1u : 0u;
  }
  const double fraction = static_cast<double>(at_least_super) / static_cast<double>(scenes.size());
  EXPECT_GE(test::median(ours), 1.1 * test::median(super))
      << "median " << test::median(ours) << " m^3 against SUPER's " << test::median(super);
  EXPECT_GE(fraction, 0.8);
  RecordProperty("median_volume", std::to_string(test::median(ours)));
  RecordProperty("fraction_ge_super", std::to_string(fraction));
}

TEST(CiriScenesAlloc, EveryScene4096WithoutHeap) {
  const std::vector<test::CiriScene> scenes = test::load_ciri_scenes(4096);
  ASSERT_EQ(scenes.size(), 200u) << "missing " << test::ciri_scenes_dir();
  std::vector<Polytope> bounds;
  for (const test::CiriScene& sc : scenes) bounds.push_back(test::scene_bounds(sc));
  auto ciri = std::make_unique<Ciri>();
  auto out = std::make_unique<CiriResult>();
  const CiriParams line = scene_params(kPipelineIterations, CiriStart::kLineSeed);
  const CiriParams needle = scene_params(kPipelineIterations, CiriStart::kNeedle);
  std::size_t usable = 0;
  irbl::test::AllocGuard guard;
  irbl::test::EigenNoMallocScope no_malloc;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    for (const CiriParams* p : {&line, &needle}) {
      const CiriStatus st = ciri->inflate(scenes[s].p, scenes[s].b, scenes[s].points, bounds[s], *p, *out);
      usable += (st == CiriStatus::kOk || st == CiriStatus::kMvieNotConverged) ? 1u : 0u;
    }
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(usable, 2 * scenes.size());
}

TEST(CiriScenesVolume, VolumeOracleIsExactOnABoxCutByAPlane) {
  // The unit cube, then cut by x + y + z <= 1.5 (a plane through its centre: half, by symmetry).
  Polytope p;
  ASSERT_EQ(p.add_box(Vec3::Zero(), Vec3::Ones()), irbl::ContainerStatus::kOk);
  EXPECT_NEAR(test::polytope_volume(p, Vec3::Constant(0.5)), 1.0, 1e-12);
  HalfSpace h;
  h.n = Vec3::Ones().normalized();
  h.d = 1.5 / std::sqrt(3.0);
  ASSERT_EQ(p.add(h), irbl::ContainerStatus::kOk);
  EXPECT_NEAR(test::polytope_volume(p, Vec3::Constant(0.2)), 0.5, 1e-12);
  h.d = 0.5 / std::sqrt(3.0);  // the corner simplex x + y + z <= 0.5: (0.5)^3 / 6
  ASSERT_EQ(p.add(h), irbl::ContainerStatus::kOk);
  EXPECT_NEAR(test::polytope_volume(p, Vec3::Constant(0.1)), 0.125 / 6.0, 1e-12);
}

}  // namespace
