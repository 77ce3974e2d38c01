#pragma once
// Every compile-time capacity of the system, in one place. All fixed-memory containers of the core
// are sized from these; changing one is a rebuild, never a run-time allocation.
#include <cstddef>

namespace irbl::cap {

// Safe-overflow rules. Every capacity on the safety path (what the cell must respect: obstacles and
// neighbours) says beside it what happens when more arrives than fits. None drops an obstacle or a
// neighbour silently: the rule keeps the nearest and either turns the rest into obstacles, shrinks
// the cell to the distance the kept items cover, or holds. Each firing is counted per capacity
// (pipeline/capacity_overflows.hpp) into the cell's diagnostics, the flight log and metrics.json.

// --- neighbours (paper sec. III-A, eqs. 1-3; relative localisation, sec. VI) ---------------------
/// Neighbour tracks, and the neighbours one cell takes into set A. Sized for a 50-robot crossing in
/// which every robot sees the other 49 at the centre.
/// Overflow (tracker): the farthest track (predicted distance) is evicted for a nearer new
/// detection; a detection farther than every track is refused and its range bounds the cell
/// (RobotPipeline: S shrinks to the CWVD offset of an unseen robot at that range).
/// Overflow (cell): faces that do not cut S are dropped first (exact); then the nearest are kept and
/// S shrinks to the smallest offset of the dropped faces (B never reaches a dropped neighbour's side).
inline constexpr std::size_t kMaxNeighbours = 64;
/// Retro-reflective (marker) returns one LiDAR frame may hand to the marker detector.
/// Overflow: the nearest returns (by range) are kept; the farther ones are not clustered, so their
/// robots are not excluded from the map and enter it as obstacles.
inline constexpr std::size_t kMaxMarkerPoints = 4096;
/// Marker clusters (neighbour detections) per frame, before tracking (robots + false positives).
/// Overflow: the nearest are kept; the returns of the dropped clusters enter the map as obstacles.
inline constexpr std::size_t kMaxMarkerDetections = 64;

// --- obstacles and the cell ------------------------------------------------------------------------
/// Occupied voxels the map query hands to the cell: every voxel centre in the ball r_s + delta +
/// margin + motion allowance around the robot (a 5.5 m ball in a dense forest holds ~10^4).
/// Overflow: the nearest are kept (exact nearest-M) and S shrinks to the range they cover minus
/// delta and the obstacle margin, so no obstacle left out can be within delta of B.
inline constexpr std::size_t kMaxObstacleQueryPoints = 32768;
/// Obstacle points CIRI inflates against (bounded-point CIRI): the nearest of the query's.
/// Overflow (not lossy, so not counted): the farther points are checked against C; those it leaves
/// in get their own separating faces from CIRI's final ellipsoid (Ciri::separate_far), and S
/// shrinks to the nearest one still left in (faces full, or too near the seed segment).
inline constexpr std::size_t kMaxObstaclePoints = 4096;
static_assert(kMaxObstaclePoints <= kMaxObstacleQueryPoints);
/// Faces of one H-polytope: CIRI half-spaces + CWVD half-spaces + bounding box of S.
/// Overflow (CIRI output cut to it): see kMaxCiriCandidateFaces.
inline constexpr std::size_t kMaxPolytopeFaces = 96;
/// Samples of the discretised cell B used for the density centroid (eq. 4 and sec. III step ii).
/// Overflow: the grid spacing is coarsened until B fits; every sample is still inside B (not a
/// safety capacity, so not counted as an overflow: CellDiagnostics::samples_coarsened).
inline constexpr std::size_t kMaxCellSamples = 16384;
/// CIRI outer iterations (separating half-spaces + MVIE) per cell step.
inline constexpr std::size_t kMaxCiriIterations = 8;

// --- geometry kernel (Seidel LP, MVIE, CIRI) ---------------------------------------------------
/// Half-spaces one Seidel LP / MVIE call can take (CIRI candidate faces before redundancy removal
/// + bounds). The LP keeps its per-level workspace on the caller's stack (~35 kB at 256).
inline constexpr std::size_t kMaxLpConstraints = 256;
/// Faces CIRI may generate in one iteration (bounds + separating half-spaces) before redundant
/// faces are removed and the result is cut to kMaxPolytopeFaces.
/// Overflow: the faces of the nearest points are kept; S shrinks to the nearest point whose sphere
/// no kept face excludes, minus delta and the margin; when that leaves no room, the cell holds.
inline constexpr std::size_t kMaxCiriCandidateFaces = 240;
/// Distinct voxels the obstacle-point selector can hold (>= kMaxScanPoints: one frame never
/// overflows). Its open-addressing table has twice as many slots.
inline constexpr std::size_t kMaxSelectionVoxels = 32768;

// --- maps and planning (voxel grid, global map, A*) -----------------------------------------------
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
/// Overflow: the map takes the frame in chunks of this size (nothing is lost); the marker detector
/// takes only the bright returns, and when even those overflow, the cell holds.
inline constexpr std::size_t kMaxScanPoints = 24000;
/// A* node pool and path length.
inline constexpr std::size_t kMaxPlannerNodes = 200000;
inline constexpr std::size_t kMaxPathPoints = 1024;
/// Edge (voxels) of the local map's occupied-count blocks, used to skip empty space in queries.
/// Every local map dimension must be a multiple of it.
inline constexpr std::size_t kLocalMapSummaryEdge = 4;
/// Edge (voxels) of one global-map block (8^3 voxels, 1.5 KiB: 8-bit state + 16-bit inflation count).
inline constexpr std::size_t kGlobalMapBlockEdge = 8;
/// Global-map block pool, allocated at init: by default every block of the mission area
/// (ceil(500/8) * ceil(500/8) * ceil(60/8) = 31,752 blocks, 48 MiB). A smaller pool bounds memory
/// below the full area; blocks are taken on first write and refused (kPoolExhausted) when empty.
inline constexpr std::size_t kGlobalMapMaxBlocks = 63 * 63 * 8;
/// Voxel offsets within the global map's inflation radius: 1791 lattice points lie within 7.5
/// voxels (1.5 m at 0.2 m), room for the planner's delta + margin + d_u at delta = 1 m (1.4 m).
/// The inflation count is 16-bit, so it cannot overflow with this many offsets.
inline constexpr std::size_t kMaxInflationOffsets = 1800;

// --- control (MPC, SE(3), mixer) -----------------------------------------------------------------
/// MPC prediction horizon N_t (eq. 9).
inline constexpr std::size_t kMpcHorizon = 40;
/// Motors of the mixer (quad X by default; up to an octo).
inline constexpr std::size_t kMaxMotors = 8;

// --- HAL hand-off ---------------------------------------------------------------------------------
/// Depth of the lock-free SPSC queues between I/O threads and rate groups.
inline constexpr std::size_t kHandoffQueueDepth = 64;
/// Frame buffers in the LiDAR frame pool: room for the worst burst the live receiver's kernel
/// buffer holds. Its 4 MiB SO_RCVBUF request becomes 8 MiB, at least 2,304 bytes a point
/// datagram: 3,641 datagrams, at 208 a 100 ms window 18 windows, +1 at the burst's start, +2 kept
/// free while reading, +1 the consumer holds = 22 (hal/linux LivoxReceiver::burst(); 480 KB each).
inline constexpr std::size_t kLidarFramePool = 22;

}  // namespace irbl::cap
