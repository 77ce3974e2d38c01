#pragma once
// Discretisation of B (sec. III step ii): the points of the grid p + h (i, j, k) that lie in B.
//
// B is convex, so every grid row (fixed j, k) meets it in one interval of i, computed exactly from
// the ball and each face: the cost is O(rows x faces) plus O(samples), never O(box x faces).
// At most cap::kMaxCellSamples samples: when B holds more, h is coarsened (and reported); when it
// holds fewer than `min_samples`, h is halved (at most 3 times, never beyond the capacity).
// The grid is anchored at p, so p itself is a sample whenever p is in B.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/cell/cell_region.hpp"
#include "irbl/config/capacities.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::cell {

enum class SampleStatus : std::uint8_t {
  kOk,
  kInvalidInput,  ///< non-finite region or spacing <= 0
  kEmpty,         ///< no grid point inside B at the final spacing
};

class CellSamples {
 public:
  static constexpr std::size_t kCapacity = cap::kMaxCellSamples;

  /// Replaces the samples with those of `region` at spacing `h_requested` (adjusted, see above).
  [[nodiscard]] SampleStatus build(const CellRegion& region, double h_requested, std::size_t min_samples);

  [[nodiscard]] std::span<const Vec3> points() const { return points_.span(); }
  [[nodiscard]] std::size_t size() const { return points_.size(); }
  /// Spacing actually used by the last build().
  [[nodiscard]] double spacing() const { return spacing_; }

 private:
  // Counts (emit = false) or stores (emit = true) the grid points of `region` at spacing h.
  std::size_t scan(const CellRegion& region, double h, bool emit);

  StaticVector<Vec3, kCapacity> points_;
  double spacing_ = 0.0;
};

}  // namespace irbl::cell
