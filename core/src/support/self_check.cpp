#include "irbl/support/self_check.hpp"

#include <Eigen/Dense>
#include <array>
#include <cstddef>

#include "irbl/config/capacities.hpp"
#include "irbl/support/init_arena.hpp"
#include "irbl/support/ring_buffer.hpp"
#include "irbl/support/spsc_queue.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl {
namespace {

void expect(SelfCheckReport& r, bool ok, const char* name) {
  ++r.checks_run;
  if (!ok) {
    ++r.checks_failed;
    if (r.first_failure == nullptr) r.first_failure = name;
  }
}

}  // namespace

SelfCheckReport run_core_self_check() {
  SelfCheckReport r;

  StaticVector<int, 4> v;
  bool fill_ok = true;
  for (int i = 0; i < 4; ++i) fill_ok = fill_ok && v.push_back(i) == ContainerStatus::kOk;
  expect(r, fill_ok && v.size() == 4, "static_vector.fill");
  expect(r, v.push_back(9) == ContainerStatus::kFull && v.size() == 4, "static_vector.overflow_is_typed");

  RingBuffer<int, 3> ring;
  for (int i = 0; i < 5; ++i) ring.push_overwrite(i);
  int oldest = -1;
  expect(r, ring.pop(oldest) == ContainerStatus::kOk && oldest == 2 && ring.overwritten() == 2,
         "ring_buffer.overwrite_counts");

  SpscQueue<int, 4> q;
  int out = 0;
  expect(r, q.try_push(7) == ContainerStatus::kOk && q.try_pop(out) == ContainerStatus::kOk && out == 7,
         "spsc.roundtrip");
  expect(r, q.try_pop(out) == ContainerStatus::kEmpty, "spsc.empty_is_typed");

  alignas(64) std::array<std::byte, 256> block{};
  InitArena arena{block};
  double* d = arena.allocate<double>(8);
  arena.seal();
  expect(r, d != nullptr && arena.allocate<double>(1) == nullptr && arena.last_status() == ArenaStatus::kSealed,
         "arena.sealed_refuses");

  // Eigen fixed-size arithmetic: a 3x3 SPD solve against its known answer.
  Eigen::Matrix3d a;
  a << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  const Eigen::Vector3d x_true(1.0, -2.0, 0.5);
  const Eigen::Vector3d x = a.llt().solve(a * x_true);
  expect(r, (x - x_true).norm() < 1e-12, "eigen.llt_fixed");

  expect(r, cap::kMaxObstaclePoints >= 256 && cap::kMaxNeighbours >= 1, "capacities.sane");
  return r;
}

}  // namespace irbl
