// Geometry kernel benchmarks: CIRI on forest-like clouds, our MVIE vs the NLopt MVIE on the same
// polytopes (CIRI outputs), Seidel LP / Chebyshev centre, obstacle-point selection.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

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

// The polytopes MVIE is benchmarked on: CIRI outputs in 16 random forests (4096 points).
const std::vector<Polytope>& ciri_polytopes() {
  static const std::vector<Polytope> polys = [] {
    std::vector<Polytope> v;
    auto ciri = std::make_unique<Ciri>();
    auto out = std::make_unique<CiriResult>();
    for (int i = 0; i < 16; ++i) {
      std::mt19937 rng(static_cast<std::uint32_t>(100 + i));
      const std::vector<Vec3> pts = test::forest_cloud(rng, 4096, 5.2);
      if (ciri->inflate(Vec3::Zero(), Vec3::Zero(), pts, cube(Vec3::Zero(), 5.0), CiriParams{}, *out) !=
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
