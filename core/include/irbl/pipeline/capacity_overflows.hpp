#pragma once
// Counters of the safety path's fixed capacities (config/capacities.hpp): how many steps each one
// overflowed in. cap::kMaxCellSamples is not among them: a coarser grid changes the centroid's
// resolution, never B (CellDiagnostics::samples_coarsened says when; with r_s = 5 m at h = 0.2 m it
// is the usual case). An overflow never drops an obstacle or a neighbour silently: each capacity has a
// safe-overflow rule (written beside its constant) that keeps the nearest, shrinks the cell or
// holds, and every time it fires it is counted here, so the flight log and metrics.json say so.
//
// Each counter has one writer (the rate group that owns the capacity); readers in other threads
// (the log, the simulator's recorder) take a snapshot. Relaxed atomics: a count, not a hand-off.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace irbl::pipeline {

enum class Capacity : std::uint8_t {
  kScanPoints = 0,     ///< map group: points of one frame (cap::kMaxScanPoints)
  kMarkerPoints,       ///< map group: bright returns of one frame (cap::kMaxMarkerPoints)
  kMarkerDetections,   ///< map group: marker clusters of one frame (cap::kMaxMarkerDetections)
  kNeighbourTracks,    ///< map group: tracker tracks (cap::kMaxNeighbours)
  kObstaclePoints,     ///< map group: occupied voxels of the ball r_s + delta (cap::kMaxObstaclePoints)
  kCellNeighbours,     ///< cell group: CWVD faces of one cell (cap::kMaxCellNeighbours)
  kCiriFaces,          ///< cell group: CIRI candidate / LP faces (cap::kMaxCiriCandidateFaces)
  kPolytopeFaces,      ///< cell group: faces of B (cap::kMaxPolytopeFaces)
  kCount
};
inline constexpr std::size_t kCapacityCount = static_cast<std::size_t>(Capacity::kCount);

constexpr const char* to_string(Capacity c) {
  switch (c) {
    case Capacity::kScanPoints: return "scan_points";
    case Capacity::kMarkerPoints: return "marker_points";
    case Capacity::kMarkerDetections: return "marker_detections";
    case Capacity::kNeighbourTracks: return "neighbour_tracks";
    case Capacity::kObstaclePoints: return "obstacle_points";
    case Capacity::kCellNeighbours: return "cell_neighbours";
    case Capacity::kCiriFaces: return "ciri_faces";
    case Capacity::kPolytopeFaces: return "polytope_faces";
    case Capacity::kCount: break;
  }
  return "unknown";
}

/// A copy of the counters (steps with an overflow, per capacity).
struct OverflowSnapshot {
  std::array<std::uint32_t, kCapacityCount> steps{};
  [[nodiscard]] std::uint32_t operator[](Capacity c) const { return steps[static_cast<std::size_t>(c)]; }
  [[nodiscard]] std::uint64_t total() const {
    std::uint64_t s = 0;
    for (const std::uint32_t v : steps) s += v;
    return s;
  }
};

class OverflowCounters {
 public:
  void note(Capacity c) { steps_[static_cast<std::size_t>(c)].fetch_add(1, std::memory_order_relaxed); }
  [[nodiscard]] OverflowSnapshot snapshot() const {
    OverflowSnapshot s;
    for (std::size_t i = 0; i < kCapacityCount; ++i) s.steps[i] = steps_[i].load(std::memory_order_relaxed);
    return s;
  }

 private:
  std::array<std::atomic<std::uint32_t>, kCapacityCount> steps_{};
};

}  // namespace irbl::pipeline
