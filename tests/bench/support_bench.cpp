// Hand-off cost of the SPSC queue (single thread: the cost the RT side pays per item).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "irbl/support/spsc_queue.hpp"
#include "irbl/support/static_vector.hpp"

static void BM_SpscPushPop(benchmark::State& state) {
  static irbl::SpscQueue<std::uint64_t, 64> q;
  std::uint64_t v = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.try_push(v++));
    std::uint64_t out = 0;
    benchmark::DoNotOptimize(q.try_pop(out));
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_SpscPushPop);

static void BM_StaticVectorFill(benchmark::State& state) {
  for (auto _ : state) {
    irbl::StaticVector<double, 4096> v;
    for (int i = 0; i < 4096; ++i) (void)v.push_back(i);
    benchmark::DoNotOptimize(v.data());
  }
}
BENCHMARK(BM_StaticVectorFill);
