#pragma once
// RingVoxelGrid: a window of NX x NY x NZ voxels of the world-anchored lattice (voxel_key.hpp),
// stored ring-indexed, with the occupancy summaries that let queries skip empty space.
//
// World key k lives in slot k mod N on each axis, so moving the window moves no data: only the
// slabs that leave it are forgotten (they become the slabs that enter it). Each voxel holds an
// int8 log-odds value (kUnknownLogOdds: never observed); a voxel is occupied above the threshold
// given at construction. Each 4^3 storage block keeps a 64-bit mask of its occupied voxels, each
// row of blocks a bit per non-empty block, and each block a "class changed" bit for the global
// map's incremental fold. No heap: the arrays are part of the object (1 byte per voxel).
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>

#include "irbl/config/capacities.hpp"
#include "irbl/map/log_odds.hpp"
#include "irbl/map/voxel_key.hpp"

namespace irbl::map {

namespace detail {
[[nodiscard]] inline std::int32_t floor_div(std::int32_t a, std::int32_t b) {
  const std::int32_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
[[nodiscard]] inline std::int32_t pos_mod(std::int32_t a, std::int32_t n) {
  const std::int32_t r = a % n;
  return r < 0 ? r + n : r;
}
}  // namespace detail

template <std::size_t NX, std::size_t NY, std::size_t NZ>
class RingVoxelGrid {
 public:
  static constexpr std::size_t kEdge = cap::kLocalMapSummaryEdge;  ///< storage block edge [voxels]
  static_assert(NX % kEdge == 0 && NY % kEdge == 0 && NZ % kEdge == 0,
                "local map dimensions must be multiples of kLocalMapSummaryEdge");
  static_assert(NX < (1u << 20) && NY < (1u << 20) && NZ < (1u << 20), "local map too large");
  static_assert(cap::kLocalMapSummaryEdge == 4, "the occupancy mask is one 64-bit word per 4^3 block");

  static constexpr std::size_t kVoxels = NX * NY * NZ;
  static constexpr std::size_t kBlocksX = NX / kEdge;
  static constexpr std::size_t kBlocksY = NY / kEdge;
  static constexpr std::size_t kBlocksZ = NZ / kEdge;
  static constexpr std::size_t kBlocks = kBlocksX * kBlocksY * kBlocksZ;
  static constexpr std::size_t kRowWords = (kBlocksX + 63) / 64;  ///< words of one row's block bits

  /// All voxels unknown; the window is not placed until the first move_window().
  explicit RingVoxelGrid(std::int8_t occupied_threshold) : threshold_(occupied_threshold) { forget_all(); }
  RingVoxelGrid(const RingVoxelGrid&) = delete;
  RingVoxelGrid& operator=(const RingVoxelGrid&) = delete;

  [[nodiscard]] static constexpr std::size_t dim(int axis) { return axis == 0 ? NX : (axis == 1 ? NY : NZ); }
  /// Ring slot of key k on an axis of n slots.
  [[nodiscard]] static std::size_t slot(std::int32_t k, std::size_t n) {
    return static_cast<std::size_t>(detail::pos_mod(k, static_cast<std::int32_t>(n)));
  }
  /// Storage index of a key of the window.
  [[nodiscard]] static std::size_t index_of(const VoxelKey& k) {
    return slot(k.x, NX) + NX * (slot(k.y, NY) + NY * slot(k.z, NZ));
  }

  // ---- the window ----------------------------------------------------------------------------
  [[nodiscard]] bool placed() const { return placed_; }
  /// Smallest key of the window per axis (the window is [min, min + N)).
  [[nodiscard]] const std::array<std::int32_t, 3>& window_min() const { return min_; }
  [[nodiscard]] bool in_window(const VoxelKey& k) const {
    return static_cast<std::uint32_t>(k.x - min_[0]) < NX && static_cast<std::uint32_t>(k.y - min_[1]) < NY &&
           static_cast<std::uint32_t>(k.z - min_[2]) < NZ;
  }
  /// Moves the window's smallest key to `target`. Voxels that leave the window are forgotten; those
  /// that stay keep their values and slots. The first call only places the window.
  void move_window(const std::array<std::int32_t, 3>& target) {
    if (!placed_) {
      min_ = target;
      placed_ = true;
      return;
    }
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const std::int32_t shift = target[ua] - min_[ua];
      if (shift == 0) continue;
      const auto n = static_cast<std::int32_t>(dim(a));
      if (shift >= n || shift <= -n) {
        forget_all();
      } else if (shift > 0) {
        forget_slab(a, min_[ua], shift);  // keys [min, min + shift) leave
      } else {
        forget_slab(a, min_[ua] + n + shift, -shift);  // keys [max + 1 + shift, max] leave
      }
      min_[ua] = target[ua];
    }
  }
  /// The window key stored in slot s of `axis` (inverse of the ring index).
  [[nodiscard]] std::int32_t key_of_slot(int axis, std::size_t s) const {
    const std::size_t n = dim(axis);
    const std::int32_t m = min_[static_cast<std::size_t>(axis)];
    return m + static_cast<std::int32_t>((s + n - slot(m, n)) % n);
  }

  // ---- values --------------------------------------------------------------------------------
  [[nodiscard]] std::int8_t value(std::size_t idx) const { return values_[idx]; }
  /// Writes v to slot idx, keeping the occupancy masks, the count and the change set in step.
  void store(std::size_t idx, std::int8_t v) {
    const std::int8_t old = values_[idx];
    values_[idx] = v;
    const int thr = threshold_;
    if (old == kUnknownLogOdds || (old > thr) != (v > thr)) class_changed(idx, old, v);
  }
  /// Asks for slot idx's cache line ahead of a store (the value array is larger than the caches).
  void prefetch_for_store(std::size_t idx) const { __builtin_prefetch(&values_[idx], 1); }
  /// Forgets one voxel (unknown again).
  void forget(std::size_t idx) {
    const std::int8_t old = values_[idx];
    if (old != kUnknownLogOdds) mark_changed(idx);
    if (old != kUnknownLogOdds && old > threshold_) {
      toggle_occupied(idx);
      --occupied_total_;
    }
    values_[idx] = kUnknownLogOdds;
  }
  /// Forgets every voxel; the window does not move.
  void forget_all() {
    std::fill(values_.begin(), values_.end(), kUnknownLogOdds);
    std::fill(block_mask_.begin(), block_mask_.end(), std::uint64_t{0});
    std::fill(row_mask_.begin(), row_mask_.end(), std::uint64_t{0});
    std::fill(changed_.begin(), changed_.end(), ~std::uint64_t{0});  // every block may have changed
    occupied_total_ = 0;
  }
  [[nodiscard]] std::size_t occupied_count() const { return occupied_total_; }

  // ---- occupancy summaries, for the occupied-voxel queries -----------------------------------
  /// Occupied voxels of storage block b (bx + kBlocksX (by + kBlocksY bz)): bit i + 4 j + 16 k is
  /// the block's voxel (i, j, k).
  [[nodiscard]] std::uint64_t block_mask(std::size_t b) const { return block_mask_[b]; }
  /// Word w of the non-empty-block bits of block row `row` (by + kBlocksY bz): bit bx % 64 of word
  /// bx / 64 says block bx of the row holds an occupied voxel.
  [[nodiscard]] std::uint64_t row_mask_word(std::size_t row, std::size_t w) const {
    return row_mask_[row * kRowWords + w];
  }

  /// Calls f(bx, by, bz) for every storage block holding a voxel whose class (unknown, free,
  /// occupied) changed since the last call, and resets the set.
  template <typename F>
  void take_changed_blocks(F&& f) {
    for (std::size_t w = 0; w < changed_.size(); ++w) {
      std::uint64_t bits = changed_[w];
      changed_[w] = 0;
      while (bits != 0) {
        const std::size_t b = 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
        bits &= bits - 1;
        if (b >= kBlocks) break;
        f(b % kBlocksX, (b / kBlocksX) % kBlocksY, b / (kBlocksX * kBlocksY));
      }
    }
  }

 private:
  static std::size_t block_of_index(std::size_t idx) {
    const std::size_t sx = idx % NX;
    const std::size_t sy = (idx / NX) % NY;
    const std::size_t sz = idx / (NX * NY);
    return sx / kEdge + kBlocksX * (sy / kEdge + kBlocksY * (sz / kEdge));
  }
  void mark_changed(std::size_t idx) {
    const std::size_t b = block_of_index(idx);
    changed_[b / 64] |= std::uint64_t{1} << (b % 64);
  }
  /// Flips the occupancy bit of slot idx in its block mask.
  void toggle_occupied(std::size_t idx) {
    const std::size_t sx = idx % NX;
    const std::size_t sy = (idx / NX) % NY;
    const std::size_t sz = idx / (NX * NY);
    const std::size_t block = sx / kEdge + kBlocksX * (sy / kEdge + kBlocksY * (sz / kEdge));
    const std::size_t bit = sx % kEdge + kEdge * (sy % kEdge + kEdge * (sz % kEdge));
    block_mask_[block] ^= std::uint64_t{1} << bit;
    // Row summary: the query skips empty blocks without touching the 300 KB block-mask array.
    const std::size_t bx = sx / kEdge;
    std::uint64_t& word = row_mask_[(block / kBlocksX) * kRowWords + bx / 64];
    const std::uint64_t row_bit = std::uint64_t{1} << (bx % 64);
    word = block_mask_[block] != 0 ? (word | row_bit) : (word & ~row_bit);
  }
  /// The bookkeeping for a voxel whose value went from `old` to `nv` and whose class changed.
  void class_changed(std::size_t idx, std::int8_t old, int nv) {
    mark_changed(idx);
    const bool was = old != kUnknownLogOdds && old > threshold_;
    const bool now = nv > static_cast<int>(threshold_);
    if (was != now) {
      toggle_occupied(idx);
      if (now) {
        ++occupied_total_;
      } else {
        --occupied_total_;
      }
    }
  }
  /// Forgets the `count` consecutive keys starting at `first` on `axis` (all of the other axes).
  void forget_slab(int axis, std::int32_t first, std::int32_t count) {
    for (std::int32_t i = 0; i < count; ++i) {
      const std::size_t sa = slot(first + i, dim(axis));
      if (axis == 0) {
        for (std::size_t z = 0; z < NZ; ++z)
          for (std::size_t y = 0; y < NY; ++y) forget(sa + NX * (y + NY * z));
      } else if (axis == 1) {
        for (std::size_t z = 0; z < NZ; ++z)
          for (std::size_t x = 0; x < NX; ++x) forget(x + NX * (sa + NY * z));
      } else {
        for (std::size_t y = 0; y < NY; ++y)
          for (std::size_t x = 0; x < NX; ++x) forget(x + NX * (y + NY * sa));
      }
    }
  }

  std::int8_t threshold_;
  bool placed_ = false;
  std::array<std::int32_t, 3> min_{};
  std::size_t occupied_total_ = 0;
  std::array<std::int8_t, kVoxels> values_;
  std::array<std::uint64_t, kBlocks> block_mask_;
  std::array<std::uint64_t, kRowWords * kBlocksY * kBlocksZ> row_mask_;
  std::array<std::uint64_t, (kBlocks + 63) / 64> changed_;  ///< see take_changed_blocks()
};

}  // namespace irbl::map
