#pragma once
// Polyline helpers for the moving waypoint: projection of a point on a path and points at a given
// arc length.
#include <cstddef>
#include <span>

#include "irbl/geometry/types.hpp"

namespace irbl::map {

struct PathProjection {
  std::size_t segment = 0;  ///< index i of the segment path[i] -> path[i+1] (0 for one vertex)
  Vec3 point = Vec3::Zero();  ///< nearest point of the path
  double arc = 0.0;           ///< arc length from path[0] to `point`
  double distance = 0.0;      ///< from the query point to `point`
};

/// Nearest point of the polyline (the first in path order on ties). Empty path: returns {} with
/// point = p. Non-finite input is the caller's to check.
[[nodiscard]] PathProjection project_on_path(std::span<const Vec3> path, const Vec3& p);

/// Total arc length.
[[nodiscard]] double path_length(std::span<const Vec3> path);

/// Length of a -> b with its vertical part priced as A* prices it (PlannerConfig::
/// descent_cost_factor, ascent_cost_factor): |b - a| + (descent - 1) * drop + (ascent - 1) * rise.
/// With both factors 1 it is the plain length.
[[nodiscard]] double priced_length(const Vec3& a, const Vec3& b, double descent_factor, double ascent_factor);

/// Sum of priced_length over the polyline's segments.
[[nodiscard]] double priced_path_length(std::span<const Vec3> path, double descent_factor, double ascent_factor);

/// Point at arc length s (clamped to [0, length]); *segment receives its segment index.
[[nodiscard]] Vec3 point_at_arc(std::span<const Vec3> path, double s, std::size_t* segment = nullptr);

}  // namespace irbl::map
