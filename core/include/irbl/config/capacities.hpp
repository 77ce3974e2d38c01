#pragma once
// Every compile-time capacity of the system, in one place. All fixed-memory containers of the core
// are sized from these; changing one is a rebuild, never a run-time allocation.
#include <cstddef>

namespace irbl::cap {

// --- cell (paper sec. III-A) ---------------------------------------------------------------------
/// Neighbours (other robots seen by the LiDAR) that one cell can take into set A (eqs. 1-3).
inline constexpr std::size_t kMaxNeighbours = 16;
/// Obstacle points given to CIRI after cropping to the ball r_s + delta and voxel down-sampling.
/// When more arrive, the nearest are kept (the closest obstacle is never dropped).
inline constexpr std::size_t kMaxObstaclePoints = 4096;
/// Faces of one H-polytope: CIRI half-spaces + CWVD half-spaces + bounding box of S.
inline constexpr std::size_t kMaxPolytopeFaces = 96;
/// Samples of the discretised cell B used for the density centroid (eq. 4 and sec. III step ii).
inline constexpr std::size_t kMaxCellSamples = 16384;
/// CIRI outer iterations (separating half-spaces + MVIE) per cell step.
inline constexpr std::size_t kMaxCiriIterations = 8;

// --- maps and planning (issue: voxel grid, global map, A*) ---------------------------------------
/// Local robot-centric rolling grid: 0.1 m voxels, 20 x 20 x 6 m.
inline constexpr double kLocalMapResolution = 0.1;
inline constexpr std::size_t kLocalMapCellsX = 200;
inline constexpr std::size_t kLocalMapCellsY = 200;
inline constexpr std::size_t kLocalMapCellsZ = 60;
/// Global mission-area map: 0.2 m voxels, 100 x 100 x 12 m.
inline constexpr double kGlobalMapResolution = 0.2;
inline constexpr std::size_t kGlobalMapCellsX = 500;
inline constexpr std::size_t kGlobalMapCellsY = 500;
inline constexpr std::size_t kGlobalMapCellsZ = 60;
/// Points in one LiDAR frame handed to the core (MID-360: 200,000 pts/s at 10 Hz -> 20,000).
inline constexpr std::size_t kMaxScanPoints = 24000;
/// A* node pool and path length.
inline constexpr std::size_t kMaxPlannerNodes = 200000;
inline constexpr std::size_t kMaxPathPoints = 1024;

// --- control (issue: MPC, SE(3), mixer) ---------------------------------------------------------
/// MPC prediction horizon N_t (eq. 9).
inline constexpr std::size_t kMpcHorizon = 40;
/// Motors of the mixer (quad X by default; up to an octo).
inline constexpr std::size_t kMaxMotors = 8;

// --- HAL hand-off ---------------------------------------------------------------------------------
/// Depth of the lock-free SPSC queues between I/O threads and rate groups.
inline constexpr std::size_t kHandoffQueueDepth = 64;
/// Frame buffers in the LiDAR frame pool.
inline constexpr std::size_t kLidarFramePool = 4;

}  // namespace irbl::cap
