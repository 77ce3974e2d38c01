#pragma once
// Parameters of one iRBL cell (paper sec. III; defaults = the paper's simulation values, sec. IV-B:
// d_u = 0.3 m, beta^D = 0.5, epsilon = 0.5, d1 = d2 = d3 = d4 = 1 m, r_s = 5 m, k_wp = k_beta = 1,
// delta = 0.2 m). Loading from a config file is done by the app; validate() names the bad field.
#include <cstddef>
#include <cstdint>

#include "irbl/cell/field_of_view.hpp"
#include "irbl/config/rate_groups.hpp"

namespace irbl::cell {

/// Which computation the step runs.
enum class CellMode : std::uint8_t {
  kIrbl3D,  ///< iRBL: 3D cell, FoV from params, p-bar by the rule of eq. (7)
  kRbl2D,   ///< RBL-2D baseline: planar cell at the robot's height, FoV {360,0,0}, p-bar = waypoint
};

/// How the obstacle set C is built from the obstacle points.
enum class ObstacleSetMethod : std::uint8_t {
  kCiri,                  ///< CIRI (irbl::geom::Ciri), seeds {p, previous proj_W(c_B)} (sec. III-A)
  kSeparatingHalfSpaces,  ///< greedy nearest-first tangent planes of the delta-spheres (fallback)
};

enum class ParamField : std::uint8_t {
  kNone,
  kDu,
  kBetaD,
  kCwvdEpsilon,
  kRotationOffset,
  kD1,
  kD2,
  kD3,
  kD4,
  kRs,
  kKBeta,
  kKWp,
  kDelta,
  kSampleSpacing,
  kMinSamples,
  kCellRateHz,
  kBetaSearchMin,
  kBetaSearchMax,
  kBetaSearchIterations,
  kFovFx,
  kFovFz,
  kFovFa,
  kMode,
  kObstacleSet,
  kCiriMaxIterations,
  kCiriMinVolumeGain,
  kObstacleMargin,
  kCiriBackExtent,
  kPBarResetTolerance,
  kEscapeClearance,
  kEscapeMaxStep,
  kHoldBrakeLead,
  kUnmetStepCap,
  kNeighbourEscapeReach,
  kSensorBand,
};

enum class ParamError : std::uint8_t {
  kOk,
  kNotFinite,    ///< NaN or infinity
  kNegative,     ///< must be >= 0
  kNotPositive,  ///< must be > 0
  kOutOfRange,   ///< outside its documented interval (or inconsistent with another field)
};

struct ParamCheck {
  ParamField field = ParamField::kNone;
  ParamError error = ParamError::kOk;
  [[nodiscard]] bool ok() const { return error == ParamError::kOk; }
};

struct CellParams {
  double d_u = 0.3;                      ///< eq. (6): uncertainty margin between c_B and the boundary of B (m)
  double beta_d = 0.5;                   ///< eq. (5): beta^D, the nominal spreading factor
  double cwvd_epsilon = 0.5;             ///< eqs. (1)-(3): epsilon; must be <= 0.5 for disjoint cells (see cwvd.hpp)
  double rotation_offset = 0.1;          ///< eq. (7): varepsilon (rad), keeps R(pi/2 - varepsilon) short of pi/2.
                                         ///< The paper gives no value; 0.1 rad (~5.7 deg) is our choice.
  bool rotate_counter_clockwise = true;  ///< eq. (7): right-hand rule shared by all robots (about +z)
  double d1 = 1.0;                       ///< eq. (5) (m)
  double d2 = 1.0;                       ///< eq. (5) (m)
  double d3 = 1.0;                       ///< eq. (7) (m)
  double d4 = 1.0;                       ///< eq. (7) (m)
  double r_s = 5.0;                      ///< radius of the ball S (m)
  double k_beta = 1.0;                   ///< eq. (5) gain (1/s)
  double k_wp = 1.0;                     ///< eq. (7) gain (1/s)
  double delta = 0.2;                    ///< robot radius delta_i (m): CWVD Delta_ij and obstacle inflation
  double obstacle_margin = 0.0;          ///< extra clearance to obstacle points beyond delta (m): the map
                                         ///< gives voxel centres, up to half a voxel diagonal off the surface
  double sample_spacing = 0.2;           ///< requested grid spacing h of B's samples (m); coarsened if needed
  std::size_t min_samples = 512;         ///< refine h (halving, up to 3 times) while B has fewer samples
  /// Step rate (the cell task's, config/rate_groups.hpp): the rules are integrated exactly over 1/rate.
  double cell_rate_hz = 1e9 / static_cast<double>(rates::task_period_ns("cell"));
  double beta_search_min = 0.02;         ///< eq. (6): bracket of the bounded beta_min search
  double beta_search_max = 25.0;
  std::size_t beta_search_iterations = 14;  ///< golden-section iterations on log(beta): bracket x 0.618^14
                                            ///< (~2 % in beta over the default bracket); 18 centroid passes
  FieldOfView fov = FieldOfView::half();    ///< used in kIrbl3D; kRbl2D forces FieldOfView::planar_2d()
  /// Elevations the robot's own sensor sees (sensor_band.hpp): W also stays inside this band.
  /// Default: unlimited (the FoV preset alone). The simulator and the flight binary set it from the
  /// LiDAR's window and mount.
  SensorBand sensor_band{};
  CellMode mode = CellMode::kIrbl3D;
  ObstacleSetMethod obstacle_set = ObstacleSetMethod::kCiri;
  std::size_t ciri_max_iterations = 4;  ///< CIRI outer iterations (<= cap::kMaxCiriIterations)
  double ciri_min_volume_gain = 0.01;   ///< CIRI stops when the MVIE volume grows less than this
  double ciri_initial_radius = 0.05;    ///< minor half-axis of CIRI's first ellipsoid around the seeds (m)
  /// CIRI's first ellipsoid: true = line-seed inflation (geom::CiriStart::kLineSeed, grown about the
  /// seeds until it touches the inflated points, as the original CIRI does: about twice the
  /// needle's polytope volume), false = the needle of ciri_initial_radius. Larger C changes the
  /// cells, so the cell keeps the needle until a paired evaluation adopts it (docs/design-choices.md,
  /// "CIRI's first ellipsoid"; key cell.ciri_line_seed).
  bool ciri_line_seed = false;
  /// How far behind p, against the direction to p_bar, CIRI may inflate (m; >= r_s: no limit, the
  /// plain box of half-size r_s). Measured in the Table 1 clutter: with the box alone the MVIE grows
  /// into the open space the robot came from (its centre 2.3 m behind p), and FIRI's faces through
  /// points beside the way ahead are then tangent to a large ellipsoid behind the robot, so their
  /// normals point along the direction of travel and C ends 0.3 m ahead although the nearest point
  /// is 0.9 m away: c_B stays at p and the next seed {p, proj_W(c_B)} is degenerate again. The
  /// paper's seeds are there to give C its direction (sec. III-A); this bound keeps it.
  double ciri_back_extent = 1.0;
  /// Eq. (7)'s reset needs p_bar = R(pi/2 - varepsilon) wp; p_bar approaches it exponentially, so
  /// "reached" is within this fraction of ||wp - p||. Without the wait the reset fired on the step
  /// after every rotation (p_bar had moved k_wp dt = 5 % of the way), and rotate/reset alternated.
  double p_bar_reset_tolerance = 0.1;
  /// p within delta + margin of an obstacle point (no safe cell, kSeedInObstacle): p^D moves away
  /// until every point is this much beyond delta + margin (obstacle_escape.hpp), instead of
  /// holding inside the margin. The escape is at most escape_max_step long; 0 turns it off (hold).
  double escape_clearance = 0.1;
  double escape_max_step = 0.5;
  /// Eq. (10)'s hold (turn in place) that begins while moving is latched this long (s) back along
  /// the velocity, if B holds that point, else at p. The MPC brakes softly toward a hold at p: in
  /// the Table 4 forest (half, delta 1) a robot turning at 1.6 m/s overran it into 7.4 cm inside
  /// delta of a trunk, and in the Table 2 crossing (full, delta 1) a robot at 1 m/s ran 0.45 m on
  /// to 2.2 cm inside 2 delta of another; with 0.3 s both stay clear. 0: hold at p.
  double hold_brake_lead = 0.3;
  /// B empty with a neighbour that cannot see us (CellInput::neighbour_blind; A's half-spaces leave
  /// nothing of S ∩ C inside the geofence, e.g. a neighbour above a robot at its floor, in whose
  /// blind cone the robot is): instead of holding, p^D is the point of S ∩ C within this reach of
  /// p that is farthest outside every neighbour's Delta_ij (ties: the nearest to p). 0 turns it
  /// off (hold).
  double neighbour_escape_reach = 1.5;
  /// When eq. (6) cannot keep c_B d_u inside B (even the plain centroid, beta at
  /// beta_search_max, is closer than d_u to the boundary: B thinner than 2 d_u), p^D is kept within
  /// this distance of p (m) on the way to proj_W(c_B). There c_B is the centroid of a thin B, which
  /// moves by metres from one step to the next; tracked at full pace (1.3-1.96 m/s) the robot swung
  /// outside B (Table 1, delta 0.2, full FoV: the two smallest d_obs_min of the 40 runs, 0.237 and
  /// 0.246 m, and all five obstacle contacts of the planner variants tried, 0.08-0.19 m, came
  /// within 1.5 s of beta >= 17 at the top of the search). 0 turns it off; RBL-2D never caps.
  double unmet_step_cap = 1.0;

  [[nodiscard]] double dt() const { return 1.0 / cell_rate_hz; }
  [[nodiscard]] bool planar() const { return mode == CellMode::kRbl2D || fov.planar(); }
  [[nodiscard]] FieldOfView effective_fov() const { return mode == CellMode::kRbl2D ? FieldOfView::planar_2d() : fov; }

  /// First bad field, or {kNone, kOk}. Never throws.
  [[nodiscard]] ParamCheck validate() const;
};

[[nodiscard]] const char* to_string(ParamField f);
[[nodiscard]] const char* to_string(ParamError e);

}  // namespace irbl::cell
