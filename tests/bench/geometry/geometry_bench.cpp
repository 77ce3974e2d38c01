// Geometry kernel benchmarks: CIRI on forest-like clouds and on the shared scenes (against
// SUPER's figures), our MVIE vs the NLopt MVIE on the same polytopes (CIRI outputs), Seidel LP /
// Chebyshev centre, obstacle-point selection.
#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <random>
#include <vector>

#include "../../geometry/ciri_scenes.hpp"
#include "../../geometry/geometry_test_util.hpp"
#include "irbl/geometry/ciri_polytope.hpp"
#include "irbl/geometry/mvie.hpp"
#include "irbl/geometry/obstacle_point_selection.hpp"
#include "irbl/geometry/seidel_lp.hpp"
#ifdef IRBL_BENCH_NLOPT
#include "irbl/reference/mvie_nlopt.hpp"
#endif

namespace {

using irbl::Vec3;
using namespace irbl::geom;

Polytope cube(const Vec3& c, double h) {
  Polytope p;
  (void)p.add_box(c - Vec3::Constant(h), c + Vec3::Constant(h));
  return p;
}

// CIRI in a forest: robot at the origin, trunks within 5.2 m, bounds = cube around S (r_s = 5).
void BM_Ciri(benchmark::State& state) {
  std::mt19937 rng(2026);
  const auto n = static_cast<std::size_t>(state.range(0));
  const std::vector<Vec3> pts = test::forest_cloud(rng, n, 5.2);
  auto ciri = std::make_unique<Ciri>();
  auto out = std::make_unique<CiriResult>();
  const Polytope bounds = cube(Vec3::Zero(), 5.0);
  CiriParams params;
  params.robot_radius = 0.2;
  std::size_t k = 0;
  double faces = 0.0;
  double iters = 0.0;
  for (auto _ : state) {
    // Alternate seeds {p, p} and {p, p + small step} as the cell does.
    const Vec3 sb = (k++ % 2 == 0) ? Vec3::Zero() : Vec3(0.4, 0.2, 0.1);
    const CiriStatus s = ciri->inflate(Vec3::Zero(), sb, pts, bounds, params, *out);
    benchmark::DoNotOptimize(s);
    faces += static_cast<double>(out->polytope.size());
    iters += static_cast<double>(out->iterations);
  }
  state.counters["faces"] = benchmark::Counter(faces, benchmark::Counter::kAvgIterations);
  state.counters["iterations"] = benchmark::Counter(iters, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Ciri)->ArgName("points")->Arg(256)->Arg(1024)->Arg(4096)->Unit(benchmark::kMicrosecond);

// CIRI on the 200 shared scenes (tests/geometry/data/ciri_scenes), problem as SUPER's: delta 0.2,
// bounds p +- 5 m, seeds {p, b}; line-seed start (BM_CiriSharedScenesNeedle: the needle start).
// One scene per benchmark iteration, cycling, so the reported
// time is the mean per scene; median_us is the median over scenes of each scene's fastest call
// (SUPER's csv figure is a median over scenes). Volume (exact, from the faces), faces and the
// fraction of scenes >= SUPER's volume are computed once, outside the timed loop.
void shared_scenes(benchmark::State& state, CiriStart start) {
  const int n = static_cast<int>(state.range(0));
  const int iters = static_cast<int>(state.range(1));
  const std::vector<test::CiriScene> scenes = test::load_ciri_scenes(n);
  const auto ref = test::load_super_reference();
  const auto row = ref.find({n, iters});
  if (scenes.empty() || row == ref.end() || row->second.size() != scenes.size()) {
    state.SkipWithError("shared CIRI scenes or reference_super.csv missing");
    return;
  }
  const std::vector<test::SuperFigures>& super = row->second;
  auto ciri = std::make_unique<Ciri>();
  auto out = std::make_unique<CiriResult>();
  CiriParams params;
  params.robot_radius = test::kSceneRobotRadius;
  params.max_iterations = static_cast<std::size_t>(iters);
  params.start = start;
  std::vector<Polytope> bounds;
  std::vector<double> vol_ratio, vols, faces, super_vols, super_us;
  std::size_t at_least_super = 0;
  for (std::size_t s = 0; s < scenes.size(); ++s) {
    bounds.push_back(test::scene_bounds(scenes[s]));
    (void)ciri->inflate(scenes[s].p, scenes[s].b, scenes[s].points, bounds[s], params, *out);
    const double v = test::polytope_volume(out->polytope, scenes[s].p);
    vols.push_back(v);
    faces.push_back(static_cast<double>(out->polytope.size()));
    super_vols.push_back(super[s].volume);
    super_us.push_back(super[s].us);
    vol_ratio.push_back(v / super[s].volume);
    at_least_super += v >= super[s].volume ? 1u : 0u;
  }
  std::vector<double> best_us(scenes.size(), 1e300);
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t s = k++ % scenes.size();
    const auto t0 = std::chrono::steady_clock::now();
    const CiriStatus st = ciri->inflate(scenes[s].p, scenes[s].b, scenes[s].points, bounds[s], params, *out);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(st);
    best_us[s] = std::min(best_us[s], std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  if (k >= scenes.size()) state.counters["median_us"] = test::median(best_us);
  state.counters["super_median_us"] = test::median(super_us);
  state.counters["volume"] = test::median(vols);
  state.counters["super_volume"] = test::median(super_vols);
  state.counters["volume_ratio"] = test::median(vol_ratio);
  state.counters["faces"] = test::median(faces);
  state.counters["frac_ge_super"] = static_cast<double>(at_least_super) / static_cast<double>(scenes.size());
}
void BM_CiriSharedScenes(benchmark::State& state) { shared_scenes(state, CiriStart::kLineSeed); }
void BM_CiriSharedScenesNeedle(benchmark::State& state) { shared_scenes(state, CiriStart::kNeedle); }
BENCHMARK(BM_CiriSharedScenes)
    ->ArgNames({"points", "iters"})
    ->ArgsProduct({{256, 1024, 4096}, {2, 4}})
    ->MinTime(1.0)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_CiriSharedScenesNeedle)
    ->ArgNames({"points", "iters"})
    ->ArgsProduct({{256, 1024, 4096}, {2, 4}})
    ->MinTime(1.0)
    ->Unit(benchmark::kMicrosecond);

// The polytopes MVIE is benchmarked on: CIRI outputs in 16 random forests (4096 points), from
// the needle start (the same polytopes whatever CIRI's default start).
const std::vector<Polytope>& ciri_polytopes() {
  static const std::vector<Polytope> polys = [] {
    std::vector<Polytope> v;
    auto ciri = std::make_unique<Ciri>();
    auto out = std::make_unique<CiriResult>();
    CiriParams params;
    params.start = CiriStart::kNeedle;
    for (int i = 0; i < 16; ++i) {
      std::mt19937 rng(static_cast<std::uint32_t>(100 + i));
      const std::vector<Vec3> pts = test::forest_cloud(rng, 4096, 5.2);
      if (ciri->inflate(Vec3::Zero(), Vec3::Zero(), pts, cube(Vec3::Zero(), 5.0), params, *out) !=
          CiriStatus::kFaceCapacity) {
        v.push_back(out->polytope);
      }
    }
    return v;
  }();
  return polys;
}

void BM_Mvie(benchmark::State& state) {
  const std::vector<Polytope>& polys = ciri_polytopes();
  std::size_t k = 0;
  double faces = 0.0;
  for (auto _ : state) {
    const Polytope& p = polys[k++ % polys.size()];
    Ellipsoid e;
    benchmark::DoNotOptimize(mvie(p, e));
    benchmark::DoNotOptimize(e);
    faces += static_cast<double>(p.size());
  }
  state.counters["faces"] = benchmark::Counter(faces, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Mvie)->Unit(benchmark::kMicrosecond);

#ifdef IRBL_BENCH_NLOPT
void BM_MvieNlopt(benchmark::State& state) {
  const std::vector<Polytope>& polys = ciri_polytopes();
  std::size_t k = 0;
  for (auto _ : state) {
    const Polytope& p = polys[k++ % polys.size()];
    const irbl::reference::MvieNloptResult r = irbl::reference::mvie_nlopt(p.faces().span());
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_MvieNlopt)->Unit(benchmark::kMicrosecond);
#endif

void BM_ChebyshevCenter(benchmark::State& state) {
  const std::vector<Polytope>& polys = ciri_polytopes();
  std::size_t k = 0;
  for (auto _ : state) {
    Vec3 c;
    double r = 0.0;
    benchmark::DoNotOptimize(chebyshev_center(polys[k++ % polys.size()], c, r));
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_ChebyshevCenter)->Unit(benchmark::kMicrosecond);

void BM_RemoveRedundantFaces(benchmark::State& state) {
  const std::vector<Polytope>& polys = ciri_polytopes();
  std::size_t k = 0;
  for (auto _ : state) {
    Polytope p = polys[k++ % polys.size()];
    (void)p.add_box(Vec3::Constant(-5.5), Vec3::Constant(5.5));  // six redundant faces
    benchmark::DoNotOptimize(remove_redundant_faces(p));
  }
}
BENCHMARK(BM_RemoveRedundantFaces)->Unit(benchmark::kMicrosecond);

void BM_ObstaclePointSelection(benchmark::State& state) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<Vec3> cloud;
  for (std::size_t i = 0; i < irbl::cap::kMaxScanPoints; ++i) cloud.push_back(Vec3(u(rng), u(rng), 0.3 * u(rng)));
  auto sel = std::make_unique<ObstaclePointSelector>();
  auto out = std::make_unique<ObstaclePoints>();
  PointSelectionResult res;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sel->select(cloud, Vec3::Zero(), 5.2, 0.1, *out, res));
  }
  state.counters["kept"] = static_cast<double>(res.kept);
}
BENCHMARK(BM_ObstaclePointSelection)->Unit(benchmark::kMicrosecond);

}  // namespace
