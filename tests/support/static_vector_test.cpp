// StaticVector against std::vector as the oracle, on seeded random operation sequences.
#include "irbl/support/static_vector.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "alloc_guard.hpp"

namespace {

using irbl::ContainerStatus;
using irbl::StaticVector;

template <std::size_t N>
void expect_same(const StaticVector<int, N>& sv, const std::vector<int>& ref) {
  ASSERT_EQ(sv.size(), ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) ASSERT_EQ(sv[i], ref[i]) << "at " << i;
}

TEST(StaticVector, RandomOpsMatchStdVector) {
  constexpr std::size_t kCap = 37;
  for (std::uint32_t seed = 1; seed <= 50; ++seed) {
    std::mt19937 rng(seed);
    StaticVector<int, kCap> sv;
    std::vector<int> ref;
    for (int step = 0; step < 2000; ++step) {
      const int op = static_cast<int>(rng() % 6);
      const int value = static_cast<int>(rng() % 1000);
      if (op <= 1) {  // push_back: refused at capacity, accepted otherwise
        const ContainerStatus s = sv.push_back(value);
        if (ref.size() < kCap) {
          ASSERT_EQ(s, ContainerStatus::kOk);
          ref.push_back(value);
        } else {
          ASSERT_EQ(s, ContainerStatus::kFull);
        }
      } else if (op == 2) {
        const ContainerStatus s = sv.pop_back();
        if (ref.empty()) {
          ASSERT_EQ(s, ContainerStatus::kEmpty);
        } else {
          ASSERT_EQ(s, ContainerStatus::kOk);
          ref.pop_back();
        }
      } else if (op == 3) {
        const std::size_t i = ref.empty() ? 0 : rng() % (ref.size() + 1);  // sometimes one past the end
        const ContainerStatus s = sv.erase(i);
        if (i < ref.size()) {
          ASSERT_EQ(s, ContainerStatus::kOk);
          ref.erase(ref.begin() + static_cast<std::ptrdiff_t>(i));
        } else {
          ASSERT_EQ(s, ContainerStatus::kOutOfRange);
        }
      } else if (op == 4 && !ref.empty()) {
        const std::size_t i = rng() % ref.size();
        ASSERT_EQ(sv.swap_erase(i), ContainerStatus::kOk);
        ref[i] = ref.back();
        ref.pop_back();
      } else if (op == 5 && rng() % 50 == 0) {
        const std::size_t n = rng() % (kCap + 1);
        sv.truncate(n);
        if (n < ref.size()) ref.resize(n);
      }
      expect_same(sv, ref);
    }
  }
}

TEST(StaticVector, CheckedAccessIsTypedNeverUb) {
  StaticVector<int, 2> sv;
  EXPECT_EQ(sv.at(0), nullptr);
  ASSERT_EQ(sv.push_back(5), ContainerStatus::kOk);
  ASSERT_NE(sv.at(0), nullptr);
  EXPECT_EQ(*sv.at(0), 5);
  EXPECT_EQ(sv.at(1), nullptr);
  EXPECT_EQ(sv.swap_erase(3), ContainerStatus::kOutOfRange);
  ASSERT_EQ(sv.push_back(6), ContainerStatus::kOk);
  EXPECT_EQ(sv.push_back(7), ContainerStatus::kFull);
  EXPECT_EQ(sv.size(), 2u);
  EXPECT_EQ(sv.back(), 6);
}

TEST(StaticVector, CopyMoveKeepContents) {
  StaticVector<int, 8> a;
  for (int i = 0; i < 5; ++i) ASSERT_EQ(a.push_back(i * i), ContainerStatus::kOk);
  StaticVector<int, 8> b = a;
  EXPECT_EQ(b.size(), 5u);
  EXPECT_EQ(b[4], 16);
  StaticVector<int, 8> c = std::move(b);
  EXPECT_EQ(c.size(), 5u);
  EXPECT_EQ(b.size(), 0u);  // NOLINT(bugprone-use-after-move): moved-from is specified empty
  c = a;
  EXPECT_EQ(c[3], 9);
}

TEST(StaticVector, HoldsAlignedEigenTypesWithoutHeap) {
  irbl::test::AllocGuard guard;
  StaticVector<Eigen::Vector4d, 64> pts;
  for (int i = 0; i < 64; ++i) ASSERT_EQ(pts.push_back(Eigen::Vector4d::Constant(i)), ContainerStatus::kOk);
  for (const auto& p : pts) EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p.data()) % alignof(Eigen::Vector4d), 0u);
  EXPECT_DOUBLE_EQ(pts[63].sum(), 4.0 * 63);
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
