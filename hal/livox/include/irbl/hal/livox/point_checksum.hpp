#pragma once
// Ground-truth checksum of a point stream: count, per-axis sums of the millimetre values, and an
// order-sensitive FNV-1a over the (x, y, z) mm triples. The synthesiser computes it on what it
// encodes; replay and live tests recompute it on what arrives (floats rounded back to mm, exact
// for |coordinate| < 8 km in float), so "every point arrived unchanged" is a comparison.
#include <cmath>
#include <cstdint>

namespace irbl::hal::livox {

struct PointChecksum {
  std::uint64_t count = 0;
  std::int64_t sum_x_mm = 0, sum_y_mm = 0, sum_z_mm = 0;
  std::uint64_t fnv1a = 14695981039346656037ull;

  void add_mm(std::int32_t x, std::int32_t y, std::int32_t z) {
    ++count;
    sum_x_mm += x;
    sum_y_mm += y;
    sum_z_mm += z;
    for (const std::int32_t v : {x, y, z}) {
      const auto u = static_cast<std::uint32_t>(v);
      for (int i = 0; i < 4; ++i) {
        fnv1a ^= (u >> (8 * i)) & 0xFFu;
        fnv1a *= 1099511628211ull;
      }
    }
  }
  void add_metres(float x, float y, float z) {
    add_mm(static_cast<std::int32_t>(std::lround(static_cast<double>(x) * 1000.0)),
           static_cast<std::int32_t>(std::lround(static_cast<double>(y) * 1000.0)),
           static_cast<std::int32_t>(std::lround(static_cast<double>(z) * 1000.0)));
  }
  /// Order-independent part (count and sums): what a receiver that may reorder must match.
  [[nodiscard]] bool same_points(const PointChecksum& o) const {
    return count == o.count && sum_x_mm == o.sum_x_mm && sum_y_mm == o.sum_y_mm && sum_z_mm == o.sum_z_mm;
  }
  bool operator==(const PointChecksum&) const = default;
};

}  // namespace irbl::hal::livox
