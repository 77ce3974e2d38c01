#pragma once
// The nearest-M occupied-voxel query of a RingVoxelGrid: the occupied voxels of a box (optionally
// cut to a ball), the M nearest to a reference point when more than M are inside.
//
// Selection of the nearest M without a heap over all of them: pass 1 visits every occupied voxel
// of the region (empty blocks skipped through the row summary, blocks beyond the ball culled),
// fills `out` while it has room and bins every distance^2 into a histogram. When all fit, that is
// the answer. Otherwise the histogram gives the boundary bin: pass 2 keeps every voxel of the
// nearer bins and, in the slots left, the nearest of the boundary bin by a small max-heap over
// those slots only. Exact nearest-M; no voxel of a nearer bin is ever dropped. No heap memory.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "irbl/map/map_types.hpp"
#include "irbl/map/ring_voxel_grid.hpp"
#include "irbl/map/voxel_key.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::map {

/// Result of an occupied-voxel query.
struct QueryResult {
  MapStatus status = MapStatus::kOk;  ///< kTruncated: more than capacity (may be), nearest kept
  /// Occupied voxels of the region (all of them, also when truncated).
  std::size_t found = 0;
};

namespace detail {
/// Max-heap (on distance to ref) of n points: replaces the top by c (distance^2 d2) and sifts it
/// down; one pass instead of std::pop_heap + std::push_heap.
inline void replace_top(Vec3* h, std::size_t n, const Vec3& ref, const Vec3& c, double d2) {
  std::size_t pos = 0;
  for (;;) {
    std::size_t child = 2 * pos + 1;
    if (child >= n) break;
    double dc = (h[child] - ref).squaredNorm();
    if (child + 1 < n) {
      const double dr = (h[child + 1] - ref).squaredNorm();
      if (dr > dc) {
        ++child;
        dc = dr;
      }
    }
    if (dc <= d2) break;
    h[pos] = h[child];
    pos = child;
  }
  h[pos] = c;
}
}  // namespace detail

/// Occupied voxel centres of `grid` (voxel edge `res`) inside the box [lo, hi] and, when r2 >= 0,
/// with centre distance^2 <= r2 from `ref` (r2 < 0: the whole box). When more than M are inside,
/// the M nearest to `ref` are kept (status kTruncated); output order is unspecified. The caller
/// checks the inputs are finite.
template <std::size_t M, std::size_t NX, std::size_t NY, std::size_t NZ>
[[nodiscard]] QueryResult nearest_occupied(const RingVoxelGrid<NX, NY, NZ>& grid, double res, const Vec3& lo,
                                           const Vec3& hi, const Vec3& ref, double r2, StaticVector<Vec3, M>& out) {
  using Grid = RingVoxelGrid<NX, NY, NZ>;
  constexpr std::size_t kEdge = Grid::kEdge;
  constexpr std::size_t kBX = Grid::kBlocksX;
  constexpr std::size_t kBY = Grid::kBlocksY;
  constexpr std::size_t kBZ = Grid::kBlocksZ;
  const double inv_res = 1.0 / res;
  const std::array<std::int32_t, 3>& wmin = grid.window_min();
  VoxelKey klo{};
  VoxelKey khi{};
  if (!key_of(lo, inv_res, &klo) || !key_of(hi, inv_res, &khi)) return {MapStatus::kBadInput, 0};
  // Voxel whose centre is in [lo, hi]: floor(x/res - 0.5) + 1 .. floor(x/res - 0.5).
  const std::array<std::int32_t, 3> a0{
      std::max(static_cast<std::int32_t>(std::floor(lo.x() * inv_res - 0.5)) + 1, wmin[0]),
      std::max(static_cast<std::int32_t>(std::floor(lo.y() * inv_res - 0.5)) + 1, wmin[1]),
      std::max(static_cast<std::int32_t>(std::floor(lo.z() * inv_res - 0.5)) + 1, wmin[2])};
  const std::array<std::int32_t, 3> a1{std::min(static_cast<std::int32_t>(std::floor(hi.x() * inv_res - 0.5)),
                                                wmin[0] + static_cast<std::int32_t>(NX) - 1),
                                       std::min(static_cast<std::int32_t>(std::floor(hi.y() * inv_res - 0.5)),
                                                wmin[1] + static_cast<std::int32_t>(NY) - 1),
                                       std::min(static_cast<std::int32_t>(std::floor(hi.z() * inv_res - 0.5)),
                                                wmin[2] + static_cast<std::int32_t>(NZ) - 1)};
  QueryResult qr;
  if (a0[0] > a1[0] || a0[1] > a1[1] || a0[2] > a1[2]) return qr;
  constexpr auto E = static_cast<std::int32_t>(kEdge);
  const double block_len = res * static_cast<double>(kEdge);
  std::array<std::int32_t, 3> b0{};
  std::array<std::int32_t, 3> b1{};
  for (std::size_t ax = 0; ax < 3; ++ax) {
    b0[ax] = detail::floor_div(a0[ax], E);
    b1[ax] = detail::floor_div(a1[ax], E);
  }
  // Storage block of each world block of the range (no modulo in the block loop). The range lies
  // in the window, so it spans at most kB + 1 blocks per axis.
  std::array<std::size_t, kBX + 1> tx{};
  std::array<std::size_t, kBY + 1> ty{};
  std::array<std::size_t, kBZ + 1> tz{};
  for (std::int32_t b = b0[0]; b <= b1[0]; ++b) tx[static_cast<std::size_t>(b - b0[0])] = Grid::slot(b * E, NX) / kEdge;
  for (std::int32_t b = b0[1]; b <= b1[1]; ++b) ty[static_cast<std::size_t>(b - b0[1])] = Grid::slot(b * E, NY) / kEdge;
  for (std::int32_t b = b0[2]; b <= b1[2]; ++b) tz[static_cast<std::size_t>(b - b0[2])] = Grid::slot(b * E, NZ) / kEdge;

  // Per-axis tables over the range's world blocks, shared by every block of the query: squared
  // distance to ref of the block's kEdge voxel centres on that axis, which of them are in
  // [a0, a1], and the block's nearest squared gap to ref (a block or row beyond limit2 is culled).
  struct AxisBlock {
    std::array<double, kEdge> d2{};
    double gap2 = 0.0;
    unsigned in_range = 0;
  };
  std::array<AxisBlock, kBX + 1> axis_x{};
  std::array<AxisBlock, kBY + 1> axis_y{};
  std::array<AxisBlock, kBZ + 1> axis_z{};
  const auto fill_axis = [&](std::size_t ax, auto& table) {
    const double rc = ref[static_cast<Eigen::Index>(ax)];
    for (std::int32_t b = b0[ax]; b <= b1[ax]; ++b) {
      AxisBlock& t = table[static_cast<std::size_t>(b - b0[ax])];
      const double lo_edge = static_cast<double>(b) * block_len;
      const double g = std::max({0.0, lo_edge - rc, rc - (lo_edge + block_len)});
      t.gap2 = g * g;
      for (std::int32_t i = 0; i < E; ++i) {
        const std::int32_t k = b * E + i;
        const double d = (static_cast<double>(k) + 0.5) * res - rc;
        t.d2[static_cast<std::size_t>(i)] = d * d;
        if (k >= a0[ax] && k <= a1[ax]) t.in_range |= 1U << i;
      }
    }
  };
  fill_axis(0, axis_x);
  fill_axis(1, axis_y);
  fill_axis(2, axis_z);

  // Calls f(key, d2) for every occupied voxel of the region with d2 <= limit2 (r2 for
  // the ball, +inf for the box). Blocks are found from the set bits of each row's summary (ring
  // order: storage block sx is world block b0 + (sx - tx[0]) mod kBX), and culled when their
  // nearest point is beyond limit2.
  const std::int32_t span_x = b1[0] - b0[0];  // <= kBX: the first and last may share storage
  const auto for_each_occupied = [&](double limit2, auto&& f) {
    const auto visit = [&](std::int32_t bx, std::int32_t by, std::int32_t bz, std::uint64_t mask) {
      const AxisBlock& X = axis_x[static_cast<std::size_t>(bx - b0[0])];
      const AxisBlock& Y = axis_y[static_cast<std::size_t>(by - b0[1])];
      const AxisBlock& Z = axis_z[static_cast<std::size_t>(bz - b0[2])];
      if (X.gap2 + Y.gap2 + Z.gap2 > limit2) return;
      // Bit i + 4 j + 16 k is the voxel (bx*4 + i, by*4 + j, bz*4 + k) (the slot of a key within
      // an aligned block is its offset in the block). Keys outside [a0, a1] (outside the region
      // or the window) are masked off; distance^2 is a sum of three per-axis table entries.
      if ((X.in_range & Y.in_range & Z.in_range) != 0xFU) {  // a block on the region's edge
        std::uint64_t keep = 0;
        for (unsigned bit = 0; bit < 64; ++bit) {
          if (((X.in_range >> (bit & 3U)) & (Y.in_range >> ((bit >> 2) & 3U)) & (Z.in_range >> (bit >> 4))) & 1U) {
            keep |= std::uint64_t{1} << bit;
          }
        }
        mask &= keep;
      }
      while (mask != 0) {
        const auto bit = static_cast<unsigned>(std::countr_zero(mask));
        mask &= mask - 1;
        const double d2 = X.d2[bit & 3U] + Y.d2[(bit >> 2) & 3U] + Z.d2[bit >> 4];
        if (d2 > limit2) continue;
        f(VoxelKey{bx * E + static_cast<std::int32_t>(bit & 3U), by * E + static_cast<std::int32_t>((bit >> 2) & 3U),
                   bz * E + static_cast<std::int32_t>(bit >> 4)},
          d2);
      }
    };
    for (std::int32_t bz = b0[2]; bz <= b1[2]; ++bz) {
      for (std::int32_t by = b0[1]; by <= b1[1]; ++by) {
        if (axis_y[static_cast<std::size_t>(by - b0[1])].gap2 + axis_z[static_cast<std::size_t>(bz - b0[2])].gap2 >
            limit2) {
          continue;  // the whole row is beyond the limit
        }
        const std::size_t row =
            ty[static_cast<std::size_t>(by - b0[1])] + kBY * tz[static_cast<std::size_t>(bz - b0[2])];
        for (std::size_t w = 0; w < Grid::kRowWords; ++w) {
          std::uint64_t bits = grid.row_mask_word(row, w);
          while (bits != 0) {
            const std::size_t sx = 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
            bits &= bits - 1;
            const auto off = static_cast<std::int32_t>((sx + kBX - tx[0]) % kBX);
            if (off > span_x) continue;
            const std::uint64_t mask = grid.block_mask(sx + kBX * row);
            visit(b0[0] + off, by, bz, mask);
            if (off == 0 && span_x == static_cast<std::int32_t>(kBX)) visit(b0[0] + span_x, by, bz, mask);
          }
        }
      }
    }
  };

  // Histogram of distance^2 over [0, max_d2]: the box's corners bound it for box queries.
  constexpr std::size_t kBins = 1024;
  const double max_d2 = r2 >= 0.0 ? r2 : 0.25 * (hi - lo).squaredNorm();
  const double bin_scale = max_d2 > 0.0 ? static_cast<double>(kBins) / max_d2 : 0.0;
  const auto bin_of = [&](double d2) { return std::min(kBins - 1, static_cast<std::size_t>(d2 * bin_scale)); };
  std::array<std::uint32_t, kBins> hist{};
  const double limit2 = r2 >= 0.0 ? r2 : std::numeric_limits<double>::infinity();
  for_each_occupied(limit2, [&](const VoxelKey& k, double d2) {
    ++qr.found;
    ++hist[bin_of(d2)];
    if (!out.full()) (void)out.push_back(center_of(k, res));
  });
  if (qr.found <= M) return qr;

  qr.status = MapStatus::kTruncated;
  std::size_t boundary = 0;
  std::size_t below = 0;  // voxels of the bins nearer than the boundary bin (< M)
  while (below + hist[boundary] <= M) below += hist[boundary++];
  // `out` is full (pass 1 filled it): its M slots are overwritten in place. Slots [below, M) hold the boundary bin's
  // nearest, as a max-heap once they are full.
  const std::size_t room = M - below;
  Vec3* heap = out.data() + below;
  std::size_t in_heap = 0;
  std::size_t near = 0;
  const auto farther = [&ref](const Vec3& p, const Vec3& q) {
    return (p - ref).squaredNorm() < (q - ref).squaredNorm();
  };
  // Only bins up to the boundary matter: blocks beyond its outer edge are culled.
  const double boundary_d2 = std::min(limit2, (static_cast<double>(boundary + 1) / bin_scale) * (1.0 + 1e-9));
  for_each_occupied(boundary_d2, [&](const VoxelKey& k, double d2) {
    const std::size_t b = bin_of(d2);
    const Vec3 c = center_of(k, res);
    if (b < boundary) {
      out[near++] = c;
    } else if (b == boundary && room > 0) {
      if (in_heap < room) {
        heap[in_heap++] = c;
        if (in_heap == room) std::make_heap(heap, heap + room, farther);
      } else if (d2 < (heap[0] - ref).squaredNorm()) {
        detail::replace_top(heap, room, ref, c, d2);
      }
    }
  });
  return qr;
}

}  // namespace irbl::map
