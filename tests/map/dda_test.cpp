// 3D DDA against the exact segment-voxel intersection (slab clipping) and dense sampling.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <vector>

#include "brute_force.hpp"
#include "irbl/map/dda.hpp"

namespace {

using irbl::Vec3;
using irbl::map::VoxelKey;
namespace bf = irbl::map::test;

std::vector<VoxelKey> walk(const Vec3& a, const Vec3& b, double res) {
  std::vector<VoxelKey> keys;
  EXPECT_TRUE(irbl::map::cast_ray(a, b, res, [&](const VoxelKey& k) {
    keys.push_back(k);
    return true;
  }));
  return keys;
}

TEST(Dda, MatchesExactIntersectionOnRandomSegments) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const double res = 0.1;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 a(u(rng), u(rng), u(rng));
    const Vec3 b = trial % 3 == 0 ? a + 0.05 * Vec3(u(rng), u(rng), u(rng)) : Vec3(u(rng), u(rng), u(rng));
    const std::vector<VoxelKey> keys = walk(a, b, res);
    ASSERT_FALSE(keys.empty());
    EXPECT_EQ(bf::tup(keys.front()), bf::floor_key(a, res));
    EXPECT_EQ(bf::tup(keys.back()), bf::floor_key(b, res));
    // Order: consecutive voxels share a face.
    for (std::size_t i = 1; i < keys.size(); ++i) {
      const int d = std::abs(keys[i].x - keys[i - 1].x) + std::abs(keys[i].y - keys[i - 1].y) +
                    std::abs(keys[i].z - keys[i - 1].z);
      ASSERT_EQ(d, 1) << "trial " << trial;
    }
    std::set<bf::KeyTuple> got;
    for (const VoxelKey& k : keys) got.insert(bf::tup(k));
    EXPECT_EQ(got.size(), keys.size()) << "a voxel visited twice";
    EXPECT_EQ(got, bf::segment_voxels(a, b, res)) << "trial " << trial;
    // Every densely sampled point of the segment lies in a visited voxel.
    for (int s = 0; s <= 997; ++s) {
      const Vec3 p = a + (b - a) * (static_cast<double>(s) / 997.0);
      ASSERT_TRUE(got.count(bf::floor_key(p, res))) << "trial " << trial << " sample " << s;
    }
  }
}

TEST(Dda, AxisAlignedAndDegenerateSegments) {
  const double res = 0.25;
  EXPECT_EQ(walk(Vec3(0.1, 0.1, 0.1), Vec3(0.1, 0.1, 0.1), res).size(), 1u);
  EXPECT_EQ(walk(Vec3(0.1, 0.1, 0.1), Vec3(2.1, 0.1, 0.1), res).size(), 9u);  // keys 0..8
  EXPECT_EQ(walk(Vec3(0.1, 0.1, 0.1), Vec3(0.1, -2.1, 0.1), res).size(), 10u);  // keys 0..-9
  // Exactly on a voxel boundary: floor semantics at both ends.
  const auto k = walk(Vec3(0.0, 0.0, 0.0), Vec3(0.0, 0.0, 1.0), res);
  EXPECT_EQ(k.size(), 5u);
}

TEST(Dda, NonFiniteIsRefused) {
  int visits = 0;
  const Vec3 nan(std::nan(""), 0.0, 0.0);
  EXPECT_FALSE(irbl::map::cast_ray(nan, Vec3::Zero(), 0.1, [&](const VoxelKey&) { return ++visits > 0; }));
  EXPECT_FALSE(irbl::map::cast_ray(Vec3::Zero(), Vec3(1e300, 0, 0), 0.1, [&](const VoxelKey&) { return ++visits > 0; }));
  EXPECT_EQ(visits, 0);
}

}  // namespace
