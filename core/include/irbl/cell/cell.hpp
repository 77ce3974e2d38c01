#pragma once
// irbl::cell::Cell: one robot's iRBL cell step (paper sec. III), fixed memory, allocation-free.
//
// One step():
//   0. S's radius: r_s, shrunk when a capacity upstream overflowed (CellInput::obstacle_coverage,
//      neighbour_coverage) so that nothing left out can reach B (status kCellShrunk).
//   1. A: CWVD half-spaces against the neighbours (eqs. 1-3), at most cap::kMaxNeighbours (more:
//      faces that miss S are dropped, then the nearest kept and S shrunk inside every dropped face,
//      status kNeighboursTruncated).
//   2. C: CIRI on the obstacle points with seeds {p, p} on the first step and then {p, previous
//      proj_W(c_B)} (sec. III-A), bounds = the box around S; or the separating-plane fallback
//      (CellParams::obstacle_set).
//   3. B = S ∩ A ∩ C sampled on a grid (cell_samples.hpp); psi (eq. 4), beta clamped from below by
//      beta_min (eq. 6) when c_B is closer than d_u to the boundary; c_B, c_S (ball_centroid.hpp).
//   4. proj_W(c_B) (projection.hpp), h^D and p^D (eqs. 9-10, heading_rule.hpp).
//   5. beta (eq. 5) and p_bar (eq. 7, with the reset) advanced exactly over 1 / cell_rate_hz.
// Every failure returns a typed status and the safe hold output: desired_position = p (the last
// finite p when p itself is not finite), desired_heading = h, c_B = c_S = proj_W = p; the internal
// beta / p_bar are left as they were and the next CIRI seed falls back to {p, p}.
//
// Large (~1 MB: samples, distances, CIRI workspace): create once at init (std::make_unique).
#include <cstdint>
#include <limits>
#include <optional>
#include <span>

#include "irbl/cell/cell_params.hpp"
#include "irbl/cell/cell_region.hpp"
#include "irbl/cell/cell_samples.hpp"
#include "irbl/cell/density_centroid.hpp"
#include "irbl/cell/separating_halfspaces.hpp"
#include "irbl/cell/waypoint_rule.hpp"
#include "irbl/geometry/ciri_polytope.hpp"
#include "irbl/geometry/types.hpp"

namespace irbl::cell {

/// Another robot as estimated by this one (from the LiDAR): centre and radius delta_j.
struct NeighbourEstimate {
  Vec3 position = Vec3::Zero();
  double radius = 0.2;
};

/// Faces of a geofence a cell can take (floor, ceiling, walls of the mission area).
inline constexpr std::size_t kMaxGeofenceFaces = 6;

/// A hold (p^D = p: a failure, or eq. (10)'s turn in place) is latched at the p of its first step
/// and kept while it lasts: re-reading p every step makes the MPC target move with the robot, so
/// it never brakes to a stop (measured: a robot at 1.45 m/s ran 0.45 m on, into a trunk's margin)
/// and odometry drift walks it away. A latch farther than this from p (an estimate jump) is reset.
inline constexpr double kHoldRelatchDistance = 1.0;

struct CellInput {
  Vec3 position = Vec3::Zero();  ///< p_i
  Vec3 heading = Vec3::UnitX();  ///< h: heading (normalised here; must be non-zero)
  std::optional<Vec3> velocity;  ///< optional; only checked for finiteness (the rules do not use it)
  std::span<const NeighbourEstimate> neighbours;
  /// Parallel to `neighbours` (or empty: every neighbour sees us): non-zero = that neighbour cannot
  /// see us (we are outside its sensor band), so it does not keep its half of the separation. Only
  /// then does a hold back out of its Delta_ij, or an empty cell escape (CellParams::
  /// neighbour_escape_reach); between robots that see each other both yield, as eqs. (1-3) assume.
  std::span<const std::uint8_t> neighbour_blind;
  /// Every robot not in `neighbours` is at least this far from p (m; +inf: all are in). Set when the
  /// tracker was full: S shrinks inside the CWVD face a robot at that range would give.
  double neighbour_coverage = std::numeric_limits<double>::infinity();
  std::span<const Vec3> obstacle_points;  ///< robots removed, at most cap::kMaxObstaclePoints
  /// More obstacle points (any number; in the pipeline the query's points beyond the nearest
  /// kMaxObstaclePoints). C is built from `obstacle_points`; these are then checked against it,
  /// separated by extra faces where C leaves them in, and S shrinks to the nearest one still left.
  std::span<const Vec3> obstacle_points_far;
  /// Every obstacle point nearer p than this is in `obstacle_points` (m; +inf: all of S's reach).
  /// Set when the map query was truncated: S shrinks to it minus delta and the obstacle margin.
  double obstacle_coverage = std::numeric_limits<double>::infinity();
  std::span<const geom::HalfSpace> geofence;  ///< extra faces B must respect (floor, ceiling); a face the
                                             ///< robot is already outside is moved to pass through p
  Vec3 waypoint = Vec3::Zero();           ///< wp_i (from the replanner; the goal for RBL-2D)
};

enum class CellStatus : std::uint8_t {
  // Output valid (act on it):
  kOk = 0,
  kNeighboursTruncated,  ///< more than kMaxNeighbours neighbours: the nearest were used
  kNeighbourTooClose,    ///< a neighbour is closer than Delta_ij: A excludes p, the cell moves away
  kCiriNotConverged,     ///< CIRI's MVIE stopped early; C is still collision-free
  kCellShrunk,           ///< a capacity overflowed upstream or in CIRI: S shrunk to stay safe
  // Failure (hold-position output):
  kInvalidParams,          ///< CellParams::validate() failed (see CellOutput::param_check)
  kInvalidInput,           ///< NaN/inf position, heading, waypoint, velocity, neighbour or point; zero heading
  kNeighbourCoincident,    ///< a neighbour at (numerically) our own position
  kTooManyObstaclePoints,  ///< more than cap::kMaxObstaclePoints points (select them first)
  kSeedInObstacle,         ///< p is within delta of an obstacle point
  kObstacleFaceCapacity,   ///< C needs more faces than fit and no shrunk S is left: hold
  kObstacleSetFailed,      ///< CIRI refused its input for another reason
  kEmptyCell,              ///< B has no sample
};

[[nodiscard]] constexpr bool is_failure(CellStatus s) { return s >= CellStatus::kInvalidParams; }
[[nodiscard]] const char* to_string(CellStatus s);

struct CellDiagnostics {
  CellStatus status = CellStatus::kOk;
  std::uint32_t face_count = 0;  ///< faces of B (CWVD + C, C's bounds included)
  std::uint32_t cwvd_faces = 0;
  std::uint32_t obstacle_faces = 0;  ///< faces of C (bounds included)
  std::uint32_t sample_count = 0;
  double effective_spacing = 0.0;  ///< h actually used (coarsened/refined from the request)
  std::uint32_t ciri_iterations = 0;
  std::uint32_t neighbours_used = 0;
  /// Radius of S actually used (r_s, or less when a capacity overflowed; see kCellShrunk).
  double sensing_radius = 0.0;
  std::uint32_t neighbours_dropped = 0;  ///< neighbours over capacity whose faces cut S (S shrunk)
  bool shrunk_for_obstacles = false;     ///< S cut to CellInput::obstacle_coverage, or to a far point left in
  std::uint32_t far_points = 0;          ///< CellInput::obstacle_points_far checked against C
  std::uint32_t far_separated = 0;       ///< of them, C left in and an extra face separated
  std::uint32_t far_left = 0;            ///< of them, still not excluded by C (S shrank to the nearest)
  bool shrunk_for_neighbours = false;    ///< S cut to CellInput::neighbour_coverage
  bool ciri_face_capacity = false;       ///< CIRI (or the separator) ran out of faces
  bool polytope_face_capacity = false;   ///< B's faces did not fit (hold)
  bool samples_coarsened = false;        ///< B held more than cap::kMaxCellSamples at the requested h
  bool beta_min_active = false;  ///< eq. (6) raised beta this step
  bool step_capped = false;      ///< p^D shortened to unmet_step_cap (eq. 6 could not keep c_B d_u inside B)
  double beta_min = 0.0;         ///< result of the search (0 when not run)
  std::uint32_t centroid_evaluations = 0;
  bool centroid_visible = false;  ///< c_B in FoV: proj_W(c_B) = c_B
  bool advancing = false;         ///< heading test of eq. (10) passed
  bool p_bar_rotated = false;     ///< p_bar's target is the rotated waypoint (eq. 7)
  bool p_bar_reset = false;       ///< eq. (7)'s reset fired this step
  bool seed_b_clipped = false;    ///< CIRI pulled the second seed back
  bool escaping = false;          ///< kSeedInObstacle: p^D is the escape target (obstacle_escape.hpp)
  /// kEmptyCell with a neighbour that cannot see us: p^D is CellParams::neighbour_escape_reach's
  /// escape point.
  bool neighbour_escape = false;
  bool holding = false;           ///< p^D is the latched hold point (failure or eq. 10's "otherwise")
  /// eq. (10) said hold, but a neighbour that cannot see us is closer than Delta_ij (p outside A):
  /// p^D is the sample of B nearest p instead, so the robot backs out whatever its heading.
  bool retreating = false;
};

struct CellOutput {
  Vec3 c_b = Vec3::Zero();               ///< centroid of B (step iii)
  Vec3 c_s = Vec3::Zero();               ///< centroid of S (eq. 5, 7)
  Vec3 proj_w = Vec3::Zero();            ///< proj_W(c_B) (step iv)
  Vec3 desired_heading = Vec3::UnitX();  ///< h^D (eq. 9)
  Vec3 desired_position = Vec3::Zero();  ///< p^D (eq. 10)
  double beta = 0.0;                     ///< beta used for this step's psi (after the beta_min clamp)
  Vec3 p_bar = Vec3::Zero();             ///< p_bar used for this step's psi
  double beta_next = 0.0;                ///< state after the rule of eq. (5) (used next step)
  Vec3 p_bar_next = Vec3::Zero();        ///< state after the rule of eq. (7)
  ParamCheck param_check;                ///< set on kInvalidParams
  CellDiagnostics diag;
};

class Cell {
 public:
  Cell() = default;
  Cell(const Cell&) = delete;
  Cell& operator=(const Cell&) = delete;

  /// One cell period. Returns out.diag.status.
  [[nodiscard]] CellStatus step(const CellInput& in, const CellParams& params, CellOutput& out);

  /// Forget beta, p_bar and the CIRI seed (next step starts as the first).
  void reset();

  // Inspection (tests, logging): the region and samples of the last successful sampling.
  [[nodiscard]] const CellRegion& region() const { return region_; }
  [[nodiscard]] std::span<const Vec3> samples() const { return samples_.points(); }
  [[nodiscard]] double beta_state() const { return beta_; }
  [[nodiscard]] const WaypointRuleState& p_bar_state() const { return wp_state_; }

 private:
  CellStatus fail(CellStatus s, const CellInput& in, CellOutput& out);
  CellStatus fail_in_obstacle(const CellInput& in, const CellParams& params, CellOutput& out);
  CellStatus fail_empty(const CellInput& in, const CellParams& params, CellOutput& out);
  Vec3 hold_at(const Vec3& p);
  CellStatus build_region(const CellInput& in, const CellParams& params, CellOutput& out);
  CellStatus build_obstacle_set(const CellInput& in, const CellParams& params, CellOutput& out);
  // S cut to the nearest point whose sphere no face excludes; false when too little is left (hold).
  bool shrink_to_unexcluded(const Vec3& p, std::span<const Vec3> points, std::span<const geom::HalfSpace> faces,
                            double radius, const CellParams& params, CellOutput& out);

  bool initialised_ = false;
  double beta_ = 0.0;
  WaypointRuleState wp_state_;
  Vec3 seed_b_ = Vec3::Zero();
  bool seed_b_valid_ = false;
  Vec3 last_position_ = Vec3::Zero();
  Vec3 last_heading_ = Vec3::UnitX();
  Vec3 hold_point_ = Vec3::Zero();
  bool hold_valid_ = false;
  bool blind_inside_delta_ = false;  // build_region: a neighbour that cannot see us is within Delta_ij
  bool blind_present_ = false;       // build_region: one of the neighbours used cannot see us

  CellRegion region_;
  CellRegion escape_region_;  // B without A, for fail_empty()
  CellSamples samples_;
  SampleDistances dist_;     // to p_bar
  SampleDistances dist_wp_;  // to wp (c_bar_B of eq. 7's reset)
  geom::Polytope bounds_;
  StaticVector<geom::HalfSpace, kMaxGeofenceFaces> geofence_;
  geom::Polytope obstacle_faces_;
  geom::CiriResult ciri_result_;
  geom::Ciri ciri_;
  SeparatingHalfSpaces separator_;
};

}  // namespace irbl::cell
