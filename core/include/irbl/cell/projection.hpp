#pragma once
// proj_W(c_B) = argmin_{y in W} ||c_B - y||, W = B ∩ FoV (sec. III step iv).
//
// 1. If c_B itself is visible it is the answer (c_B is a convex combination of B's samples, so it is
//    in B).
// 2. Otherwise the nearest visible sample y0 is the exact projection over the samples (W's samples
//    are a subset of B's).
// 3. Refinement: on the segment y0 -> c_B (inside B, B being convex) the visible part that contains
//    y0 is followed by bisection to the FoV boundary, so the result is in W and never farther from
//    c_B than y0. (Continuous improvement; W need not be convex, so this is not a global optimum.)
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/cell/field_of_view.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::cell {

struct ProjectionResult {
  Vec3 point = Vec3::Zero();
  bool found = false;  ///< false: no sample of B is visible (W is empty)
  bool centroid_visible = false;
  std::size_t nearest_sample = 0;
};

[[nodiscard]] ProjectionResult project_to_visible(std::span<const Vec3> samples, const Vec3& c_b, const FovFrame& fov,
                                                  std::uint32_t refine_iterations = 20);

}  // namespace irbl::cell
