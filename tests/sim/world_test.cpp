// World geometry: grid-accelerated queries against brute force over every primitive, ray
// intersections against independent closed forms, JSON round trip and refusals.
#include "irbl/models/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "irbl/models/sim_rng.hpp"
#include "irbl/models/world_generators.hpp"
#include "sim_test_worlds.hpp"

namespace {

using irbl::Vec3;
using namespace irbl::models;

// Independent closed form: entry distance of a unit ray into an infinite vertical cylinder, from
// the perpendicular distance of the axis to the ray's horizontal projection.
double entry_infinite_cylinder(const Vec3& o, const Vec3& d, double cx, double cy, double r) {
  const double hx = d.x(), hy = d.y();
  const double hn = std::hypot(hx, hy);
  if (hn == 0.0) return kNoHit;
  const double ux = hx / hn, uy = hy / hn;
  const double wx = cx - o.x(), wy = cy - o.y();
  const double along = wx * ux + wy * uy;             // horizontal distance to the closest approach
  const double perp = std::abs(wx * uy - wy * ux);    // axis-to-line distance
  if (perp > r) return kNoHit;
  const double s = along - std::sqrt(r * r - perp * perp);  // horizontal entry distance
  return s > 0.0 ? s / hn : kNoHit;
}

// Independent closed form: entry of a unit ray into a sphere via the closest-approach triangle.
double entry_sphere(const Vec3& o, const Vec3& d, const Vec3& c, double r) {
  const Vec3 w = c - o;
  const double along = w.dot(d);
  const double perp2 = (w - along * d).squaredNorm();
  if (perp2 > r * r) return kNoHit;
  const double t = along - std::sqrt(r * r - perp2);
  return t > 0.0 ? t : kNoHit;
}

using sim_test::random_unit;

TEST(WorldRay, CylinderSideMatchesClosedForm) {
  SimRng rng(3);
  const Obstacle cyl = Obstacle::cylinder(1.0, -2.0, 0.0, 100.0, 0.4);
  int hits = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 o(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(40, 60));
    if (std::hypot(o.x() - 1.0, o.y() + 2.0) < 0.5) continue;
    Vec3 d = random_unit(rng);
    d.z() *= 0.2;  // mostly horizontal so the side is what is hit
    d.normalize();
    const double want = entry_infinite_cylinder(o, d, 1.0, -2.0, 0.4);
    const double z_hit = o.z() + want * d.z();
    if (want != kNoHit && (z_hit < 0.0 || z_hit > 100.0)) continue;
    const double got = intersect_ray(cyl, o, d, 0.0, 1e9);
    if (want == kNoHit) {
      EXPECT_EQ(got, kNoHit);
    } else {
      ++hits;
      EXPECT_NEAR(got, want, 1e-9);
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(WorldRay, SphereAndCapsMatchClosedForm) {
  SimRng rng(4);
  const Vec3 c(2.0, 1.0, 3.0);
  const Obstacle sph = Obstacle::sphere(c, 0.7);
  int hits = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec3 o = c + random_unit(rng) * rng.uniform(1.0, 8.0);
    const Vec3 d = random_unit(rng);
    const double want = entry_sphere(o, d, c, 0.7);
    const double got = intersect_ray(sph, o, d, 0.0, 1e9);
    if (want == kNoHit) {
      EXPECT_EQ(got, kNoHit);
    } else {
      ++hits;
      EXPECT_NEAR(got, want, 1e-9);
    }
  }
  EXPECT_GT(hits, 40);
  // Vertical ray onto the top cap of a cylinder: plane intersection.
  const Obstacle cyl = Obstacle::cylinder(0.0, 0.0, 0.0, 5.0, 1.0);
  EXPECT_NEAR(intersect_ray(cyl, Vec3(0.3, -0.2, 9.0), Vec3(0, 0, -1), 0.0, 1e9), 4.0, 1e-12);
  EXPECT_EQ(intersect_ray(cyl, Vec3(1.3, -0.2, 9.0), Vec3(0, 0, -1), 0.0, 1e9), kNoHit);
}

TEST(WorldRay, BoxSlabMatchesPlaneIntersection) {
  const Obstacle box = Obstacle::box(Vec3(1, -1, 0), Vec3(2, 1, 3));
  // Along +x from the origin at z = 1: enters the x = 1 face.
  EXPECT_NEAR(intersect_ray(box, Vec3(0, 0, 1), Vec3(1, 0, 0), 0.0, 1e9), 1.0, 1e-12);
  // Diagonal: x = t/sqrt2, y = t/sqrt2 enters x = 1 at t = sqrt2 where y = 1 (edge, inclusive).
  const Vec3 d = Vec3(1, 0.5, 0).normalized();
  EXPECT_NEAR(intersect_ray(box, Vec3(0, 0, 1), d, 0.0, 1e9), 1.0 / d.x(), 1e-12);
  EXPECT_EQ(intersect_ray(box, Vec3(0, 0, 1), Vec3(-1, 0, 0), 0.0, 1e9), kNoHit);
  // From inside: exits through x = 2.
  EXPECT_NEAR(intersect_ray(box, Vec3(1.5, 0, 1), Vec3(1, 0, 0), 0.0, 1e9), 0.5, 1e-12);
}

World forest(std::uint64_t seed) { return sim_test::generated(Scenario::kForest, seed, 4.0); }

TEST(WorldQueries, GridRaycastEqualsBruteForce) {
  const World w = forest(11);
  ASSERT_GT(w.obstacles().size(), 100u);
  SimRng rng(5);
  int obstacle_hits = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec3 o(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(0.5, 12));
    const Vec3 d = random_unit(rng);
    const double tmax = 40.0;
    double want = kNoHit;
    for (const Obstacle& ob : w.obstacles()) want = std::min(want, intersect_ray(ob, o, d, 0.0, tmax));
    if (d.z() < 0.0) {
      const double tg = -o.z() / d.z();
      if (tg <= tmax) want = std::min(want, tg);
    }
    const RayHit h = w.raycast(o, d, tmax);
    if (want == kNoHit) {
      EXPECT_FALSE(h.hit());
    } else {
      EXPECT_NEAR(h.t, want, 1e-9) << "ray " << k;
      obstacle_hits += h.obstacle >= 0 ? 1 : 0;
    }
  }
  EXPECT_GT(obstacle_hits, 300);
}

TEST(WorldQueries, GridDistanceEqualsBruteForce) {
  const World w = forest(12);
  SimRng rng(6);
  for (int k = 0; k < 3000; ++k) {
    const Vec3 p(rng.uniform(-25, 25), rng.uniform(-25, 25), rng.uniform(0.0, 12));
    double want = kNoHit;
    for (const Obstacle& ob : w.obstacles()) want = std::min(want, signed_distance(ob, p));
    EXPECT_NEAR(w.distance(p), want, 1e-12) << "point " << k;
    // Bounded query: exact when the answer is within the bound, else a lower bound above it.
    const double bounded = w.distance(p, 1.0);
    if (want <= 1.0) {
      EXPECT_NEAR(bounded, want, 1e-12);
    } else {
      EXPECT_GT(bounded, 1.0);
      EXPECT_LE(bounded, want + 1e-12);
    }
  }
}

TEST(WorldQueries, SignedDistanceMatchesSurfaceSampling) {
  // Oracle: min distance to a dense sampling of each surface (accurate to the sampling step).
  SimRng rng(7);
  const Obstacle cyl = Obstacle::cylinder(0.5, 0.5, 1.0, 3.0, 0.6);
  const Obstacle box = Obstacle::box(Vec3(-1, -2, 0), Vec3(1, 0.5, 2));
  auto sampled = [](const Obstacle& ob, const Vec3& p) {
    double best = kNoHit;
    const int n = 120;
    if (ob.kind == ObstacleKind::kCylinder) {
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * i / n;
        for (int j = 0; j <= n; ++j) {
          const double z = ob.p0.z() + (ob.p1.z() - ob.p0.z()) * j / n;
          best = std::min(best, (p - Vec3(ob.p0.x() + ob.radius * std::cos(a), ob.p0.y() + ob.radius * std::sin(a), z)).norm());
          const double rr = ob.radius * j / n;  // caps
          for (const double zc : {ob.p0.z(), ob.p1.z()})
            best = std::min(best, (p - Vec3(ob.p0.x() + rr * std::cos(a), ob.p0.y() + rr * std::sin(a), zc)).norm());
        }
      }
    } else {
      for (int f = 0; f < 3; ++f)
        for (int side = 0; side < 2; ++side)
          for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
              Vec3 q;
              const int a = (f + 1) % 3, b = (f + 2) % 3;
              q[f] = side ? ob.p1[f] : ob.p0[f];
              q[a] = ob.p0[a] + (ob.p1[a] - ob.p0[a]) * i / n;
              q[b] = ob.p0[b] + (ob.p1[b] - ob.p0[b]) * j / n;
              best = std::min(best, (p - q).norm());
            }
    }
    return best;
  };
  for (int k = 0; k < 40; ++k) {
    const Vec3 p(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1, 4));
    for (const Obstacle* ob : {&cyl, &box}) {
      const double sd = signed_distance(*ob, p);
      EXPECT_NEAR(std::abs(sd), sampled(*ob, p), 0.04) << "kind " << static_cast<int>(ob->kind);
    }
  }
}

TEST(WorldFile, JsonRoundTripIsExact) {
  World w = forest(21);
  w.tasks().push_back({Vec3(0.1, 0.2, 0.3), Vec3(1.0 / 3.0, -2.5e-7, 7.0)});
  w.add(Obstacle::box(Vec3(1.0 / 7.0, 2, 0), Vec3(3, 4.0 / 3.0, 5), 200.0));
  w.build_index();
  const std::string text = w.to_json();
  World r;
  std::string err;
  ASSERT_TRUE(r.from_json(text, &err)) << err;
  ASSERT_EQ(r.obstacles().size(), w.obstacles().size());
  for (std::size_t i = 0; i < w.obstacles().size(); ++i) {
    const Obstacle& a = w.obstacles()[i];
    const Obstacle& b = r.obstacles()[i];
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.p0, b.p0);
    EXPECT_EQ(a.radius, b.radius);
    EXPECT_EQ(a.reflectivity, b.reflectivity);
    if (a.kind != ObstacleKind::kSphere) {
      EXPECT_EQ(a.p1, b.p1);
    }
  }
  ASSERT_EQ(r.tasks().size(), w.tasks().size());
  for (std::size_t i = 0; i < w.tasks().size(); ++i) {
    EXPECT_EQ(r.tasks()[i].start, w.tasks()[i].start);
    EXPECT_EQ(r.tasks()[i].goal, w.tasks()[i].goal);
  }
  EXPECT_EQ(r.tau.value, w.tau.value);
  EXPECT_EQ(r.tau.trials, w.tau.trials);
  EXPECT_EQ(r.tau.seed, w.tau.seed);
  EXPECT_EQ(r.tau.region_lo, w.tau.region_lo);
  EXPECT_EQ(r.generator, "forest");
  EXPECT_EQ(r.seed, 21u);
  EXPECT_EQ(r.to_json(), text);  // a second trip changes nothing
  EXPECT_TRUE(r.indexed());
  EXPECT_FALSE(r.from_json("{\"format\":\"other\"}", &err));
  EXPECT_FALSE(r.from_json("not json", &err));
}

TEST(WorldFile, WrongTypesAreTypedErrorsNotExceptions) {
  // nlohmann's get<T>() throws on a type mismatch (and converts out-of-range numbers with undefined
  // behaviour): every field is checked first and a bad one named.
  const struct {
    const char* json;
    const char* error;
  } cases[] = {
      {R"({"format": "irbl-world", "version": "1"})", "unsupported version"},
      {R"({"format": "irbl-world", "version": 1, "seed": -3})", "seed: must be an integer >= 0"},
      {R"({"format": "irbl-world", "version": 1, "seed": 1e300})", "seed: must be an integer >= 0"},
      {R"({"format": "irbl-world", "version": 1, "ground": {"z": "low"}})", "ground.z: must be a number"},
      {R"({"format": "irbl-world", "version": 1, "tau": {"trials": 2.5}})", "tau.trials: must be an integer >= 0"},
      {R"({"format": "irbl-world", "version": 1, "robots": [{"start": [0, 0, 0], "goal": [1, 2]}]})",
       "robots[0].goal: must be [x, y, z]"},
      {R"({"format": "irbl-world", "version": 1, "obstacles": 3})", "obstacles: must be an array"},
      {R"({"format": "irbl-world", "version": 1, "obstacles": [{"type": "cylinder", "center": ["a", 0], "z": [0, 1]}]})",
       "obstacles[0].center: must hold finite numbers"},
      {R"({"format": "irbl-world", "version": 1, "obstacles": [{"type": "sphere", "center": [null, 0, 0]}]})",
       "obstacles[0].center: must hold finite numbers"},
      {R"({"format": "irbl-world", "version": 1, "seed": 1e400})", "not a JSON object"},  // nlohmann: beyond double
      {R"({"format": "irbl-world", "version": 1, "obstacles": [{"type": "sphere", "center": [0, 0, 0], "radius": -1}]})",
       "obstacles[0].radius: out of range"},
      {R"({"format": "irbl-world", "version": 1, "obstacles": [{"type": "box", "min": [0, 0, 0], "max": [1, 1, 1], "reflectivity": 300}]})",
       "obstacles[0].reflectivity: out of range"},
  };
  for (const auto& cs : cases) {
    World w;
    const std::string before = w.to_json();
    std::string err;
    EXPECT_FALSE(w.from_json(cs.json, &err)) << cs.json;
    EXPECT_EQ(err, cs.error) << cs.json;
    EXPECT_EQ(w.to_json(), before) << "a refused file leaves the world as it was";
  }
}

TEST(WorldFile, IndexTooLargeIsRefused) {
  // Two spheres 200 km apart: the grids would need ~10^10 cells. Refused before allocating.
  World w;
  std::string err;
  const char* far_apart = R"({"format": "irbl-world", "version": 1, "obstacles": [
      {"type": "sphere", "center": [-100000, 0, 0], "radius": 1},
      {"type": "sphere", "center": [100000, 100000, 100000], "radius": 1}]})";
  EXPECT_FALSE(w.from_json(far_apart, &err));
  EXPECT_NE(err.find("too large or too far apart"), std::string::npos) << err;
  // 17 boxes over a 2 km square: 10^6 grid cells, but each box is listed in all of them (more
  // than 16 million entries). build_index() on a world made in code refuses it the same way.
  World big;
  for (int i = 0; i < 17; ++i) big.add(Obstacle::box(Vec3(-1000, -1000, 0), Vec3(1000, 1000, 1)));
  EXPECT_FALSE(big.build_index(2.0));
  EXPECT_FALSE(big.indexed());
  EXPECT_TRUE(big.build_index(200.0));  // a coarse grid holds them
  EXPECT_TRUE(big.indexed());
}

TEST(WorldFile, DeeplyNestedParamsAreRefused) {
  // params are dumped again on save, recursively: their nesting is bounded.
  std::string deep(40, '[');
  deep += std::string(40, ']');
  World w;
  std::string err;
  EXPECT_FALSE(w.from_json(R"({"format": "irbl-world", "version": 1, "params": )" + deep + "}", &err));
  EXPECT_EQ(err, "params: nested deeper than 32 levels");
  EXPECT_TRUE(w.from_json(R"({"format": "irbl-world", "version": 1, "params": [[[1]]]})", &err)) << err;
}

}  // namespace
