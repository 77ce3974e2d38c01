#include "irbl/pipeline/robot_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "irbl/map/altitude_band_map.hpp"
#include "irbl/pipeline/mpc_cell_check.hpp"

namespace irbl::pipeline {
namespace {

constexpr double kNsToS = 1e-9;
constexpr double kMaxPlannerInflationVoxels = 7.5;  // cap::kMaxInflationOffsets (1800) holds a ball of 7.5 voxels

double seconds(std::int64_t ns) { return static_cast<double>(ns) * kNsToS; }

double yaw_of(const Eigen::Quaterniond& q) {
  const Vec3 x = q * Vec3::UnitX();
  return std::atan2(x.y(), x.x());
}

// Obstacle points are voxel centres: the cell keeps delta from the surface they stand for, which
// lies up to half a local voxel diagonal from the centre.
double cell_obstacle_margin(const PipelineConfig& cfg) {
  return std::max(cfg.cell.obstacle_margin, 0.5 * std::sqrt(3.0) * cfg.local_map.resolution);
}

map::GlobalMapConfig planner_map_config(const PipelineConfig& cfg) {
  map::GlobalMapConfig g = cfg.global_map;
  // The planner keeps its path where the cell has room to follow: B's boundary is delta plus half a
  // local voxel diagonal from every occupied voxel centre, and eq. (6) keeps c_B d_u inside it, so
  // the path stays delta + margin + d_u from occupied voxel centres (0.587 m at delta 0.2), rounded
  // up to whole voxels (0.6 m), up to the largest inflation the global map supports
  // (cap::kMaxInflationOffsets); beyond that the planner is less conservative than the robot and
  // the cell (CIRI with delta) still keeps it clear. Measured on Table 1 (12 runs, full FoV): 0.5 m
  // reached the goal in 6, 0.587 in 9, 0.6 in 12; narrower passages the cell cannot pass made the
  // robot hover in front of them until the time-out. The cap was 0.76 m while the inflation count
  // was 8-bit: at delta = 1 m (room 1.4 m) the Table 4 forest (seed 1) then had 0-1 of 5 robots at
  // the goal per FoV, with 1.4 m 2-4 of 5 (and at delta = 0.5 m, room 1.0 m, 5 of 5 in every FoV).
  const double margin = cell_obstacle_margin(cfg);
  const double clearance = cfg.planner_clearance >= 0.0 ? cfg.planner_clearance : cfg.cell.d_u;
  const double room = cfg.cell.delta + margin + clearance;
  const double wanted = std::max(g.inflation_radius, std::ceil(room / g.resolution - 1e-9) * g.resolution);
  g.inflation_radius = std::min(wanted, kMaxPlannerInflationVoxels * g.resolution);
  return g;
}

// Price of a vertical move (PlannerConfig::descent_cost_factor / ascent_cost_factor) when W reaches
// at most `edge_deg` above (below) the horizontal: the cell moves dz vertically only over
// dz / tan(edge) of horizontal flight. At or past the horizontal it cannot move that way at all; the
// planner may still need to (a goal above the floor of a half-FoV robot), so the price is capped
// rather than infinite (kMaxVerticalCostFactor ~ a 2.9 deg slope) and A* keeps such moves for last.
constexpr double kMaxVerticalCostFactor = 20.0;
double vertical_cost_factor(double edge_deg) {
  if (!(edge_deg < 90.0)) return 1.0;
  if (!(edge_deg > 0.0)) return kMaxVerticalCostFactor;
  return std::clamp(1.0 / std::tan(edge_deg * std::numbers::pi / 180.0), 1.0, kMaxVerticalCostFactor);
}

// A* prices vertical moves at the horizontal run the cell needs for them. W lies inside the FoV
// preset's elevation window and, with cell_within_sensor_window, inside the band the sensor sees all
// round, so the cell descends (climbs) no steeper than that window's lower (upper) edge: upright
// MID-360 -7..52 deg, so 7 deg down in every preset; up 52 deg in full, 9.5 in lim, not at all in
// half (-90..0). Without it the planner sent the robot under branches at the floor of its altitude
// band (1.1 m) from 2 m flight, which the -7 deg edge cannot follow (Table 1 runs hovered above
// the path or turned to the clutter's edge), and a half-FoV robot at 1.2 m hovered for 110 s below
// a path over a mapped obstacle at the crossing's centre (Table 2, delta 1, seed 3).
map::ReplanConfig planner_replan_config(const PipelineConfig& cfg, const SensorMount& mount) {
  map::ReplanConfig r = cfg.replan;
  const cell::FieldOfView fov = cfg.cell.effective_fov();
  if (!cfg.use_replanner || fov.planar()) return r;
  cell::SensorBand band{};
  if (cfg.cell_within_sensor_window) {
    band = cell::SensorBand::from_mount(mount.q, cfg.sensor_elevation_min_deg, cfg.sensor_elevation_max_deg);
    if (!band.valid()) return r;  // a config error (see the constructor)
  }
  const cell::SensorBand w = cell::elevation_window(fov, band);
  r.planner.descent_cost_factor = std::max(r.planner.descent_cost_factor, vertical_cost_factor(-w.elevation_min_deg));
  r.planner.ascent_cost_factor = std::max(r.planner.ascent_cost_factor, vertical_cost_factor(w.elevation_max_deg));
  return r;
}

// The tracker keeps a blind track while we are near enough to meet it (blind_keep_radius).
estimation::TrackerConfig tracker_config(const PipelineConfig& cfg) {
  estimation::TrackerConfig t = cfg.tracker;
  t.blind_keep_radius = std::max(t.blind_keep_radius, cfg.blind_keep_radius());
  return t;
}
}  // namespace

const char* PipelineConfig::validate() const {
  const PipelineConfig& c = *this;
  if (!c.cell.validate().ok()) return "cell parameters invalid";
  if (!c.goal.allFinite() || !(c.goal_radius > 0)) return "goal invalid";
  if (!(c.neighbour_sigma_margin >= 0.0 && c.neighbour_sigma_margin <= 10.0) ||
      !(c.neighbour_margin_max >= 0.0 && c.neighbour_margin_max <= 2.0) ||
      !(c.blind_neighbour_lead_s >= 0.0 && c.blind_neighbour_lead_s <= 10.0) ||
      !(c.blind_neighbour_lead_max >= 0.0 && c.blind_neighbour_lead_max <= 10.0) ||
      !(c.blind_neighbour_margin_deg >= 0.0 && c.blind_neighbour_margin_deg <= 90.0) ||
      !(c.closing_speed_bound >= 0.0 && c.closing_speed_bound <= 50.0)) {
    return "neighbour margin invalid";
  }
  if (!(c.sensor_elevation_min_deg >= -90.0 && c.sensor_elevation_min_deg < c.sensor_elevation_max_deg &&
        c.sensor_elevation_max_deg <= 90.0) ||
      !(c.tracker.max_blind_coast_s >= c.tracker.max_coast_s && c.tracker.max_blind_coast_s <= 30.0) ||
      !(c.blind_keep_reach >= 0.0 && c.blind_keep_reach <= 20.0) ||
      !(c.blind_level_drift_speed >= 0.0 && c.blind_level_drift_speed <= 10.0) ||
      !(c.blind_level_drift_max >= 0.0 && c.blind_level_drift_max <= 10.0) ||
      !(c.blind_hold_bias_radii >= 0.0 && c.blind_hold_bias_radii <= 10.0) ||
      !(c.tracker.blind_keep_radius >= 0.0 && c.tracker.blind_keep_radius <= 50.0) ||
      !(c.tracker.max_blind_keep_s >= 0.0 && c.tracker.max_blind_keep_s <= 300.0)) {
    return "sensor window or blind coast invalid";
  }
  if (!(c.planner_ceiling_margin >= 0.0) || !(c.planner_floor_margin >= 0.0) ||
      !(c.planner_ceiling_margin + c.planner_floor_margin < c.max_altitude - c.min_altitude)) {
    return "planner altitude margins invalid";  // the margins must leave the planner a band
  }
  if (!(c.cell_slab_min_half_height > 0.0 && c.cell_slab_min_half_height <= c.max_altitude)) {
    return "cell slab half height invalid";
  }
  if (!(c.obstacle_query_motion >= 0.0 && c.obstacle_query_motion <= 5.0)) {
    return "obstacle query motion allowance invalid";
  }
  // The failsafe's own numbers: a descent that never ends, or a dead reckoning that never starts.
  if (!(c.landing_speed > 0.0 && c.landing_speed <= 5.0) || !std::isfinite(c.ground_z)) {
    return "failsafe landing speed or ground height invalid";
  }
  if (!(c.odometry_dead_reckon_after_s > 0.0 && c.odometry_dead_reckon_after_s <= 1.0) ||
      !(c.drag_per_mass.allFinite() && c.drag_per_mass.minCoeff() >= 0.0) ||
      !(c.drag_velocity_time_s >= 0.0 && c.drag_velocity_time_s <= 60.0)) {
    return "dead reckoning parameters invalid";
  }
  return nullptr;
}

RobotPipeline::RobotPipeline(const PipelineConfig& cfg, const SensorMount& mount)
    : cfg_(cfg),
      mount_(mount),
      local_(cfg.local_map),
      global_(planner_map_config(cfg)),
      replanner_(planner_replan_config(cfg, mount)),
      detector_(cfg.markers),
      tracker_(tracker_config(cfg)) {
  cfg_.cell.obstacle_margin = cell_obstacle_margin(cfg);
  // What the sensor sees all round. The cell keeps to it (cell_within_sensor_window); a neighbour
  // with the same sensor and mount sees us iff we are inside it, widened by the margin (whether or
  // not our own cell keeps to the window: it is about the neighbour's sensor).
  const cell::SensorBand seen =
      cell::SensorBand::from_mount(mount.q, cfg_.sensor_elevation_min_deg, cfg_.sensor_elevation_max_deg);
  if (cfg_.cell_within_sensor_window) cfg_.cell.sensor_band = seen;
  const double m = std::max(0.0, cfg_.blind_neighbour_margin_deg);
  blind_test_band_ = seen.valid() ? cell::SensorBand{std::max(-90.0, seen.elevation_min_deg - m),
                                                     std::min(90.0, seen.elevation_max_deg + m)}
                                  : cell::SensorBand{};
  if (cfg_.cell_within_sensor_window && !cfg_.cell.sensor_band.valid()) {
    config_error_ = "sensor window sees no elevation at every azimuth (cell_within_sensor_window)";
  } else if (const char* e = cfg_.validate()) {
    config_error_ = e;
  } else if (local_.status() != map::MapStatus::kOk) {
    config_error_ = "local map configuration invalid";
  } else if (global_.status() != map::MapStatus::kOk) {
    config_error_ = "global map configuration invalid";
  } else if (mpc_.configure(cfg_.mpc) != control::MpcStatus::kOk) {
    config_error_ = "MPC configuration invalid";
  } else if (!mount_.t.allFinite() || !mount_.q.coeffs().allFinite()) {
    config_error_ = "sensor mount invalid";
  } else if (se3_.configure(cfg_.se3) != control::Se3Status::kOk) {
    config_error_ = "SE(3) controller parameters invalid";
  } else if (mixer_.configure(cfg_.motors) != control::MixerStatus::kOk) {
    config_error_ = "motor geometry invalid";
  } else if (attitude_.configure(cfg_.attitude_filter) != estimation::EstimatorStatus::kOk) {
    config_error_ = "attitude filter parameters invalid";
  }
  mount_.q.normalize();
  // Geofence of every cell: floor and ceiling (the ground is not in the obstacle map when the
  // LiDAR does not look down, and the local map is 6 m tall).
  (void)geofence_.push_back(geom::HalfSpace{-Vec3::UnitZ(), -(cfg_.ground_z + cfg_.min_altitude)});
  (void)geofence_.push_back(geom::HalfSpace{Vec3::UnitZ(), cfg_.ground_z + cfg_.max_altitude});
  // Both maps start all unknown, so the local map's construction-time "every block may have
  // changed" has nothing to fold: drop it rather than re-judge every global voxel of the window on
  // the first planner step (15 % of a 10-robot simulator start).
  local_.take_changed_blocks([](std::size_t, std::size_t, std::size_t) {});
}

MapStepReport RobotPipeline::step_map(std::int64_t now_ns, std::span<const estimation::ScanPoint> points,
                                      const PoseEstimate& pose, std::span<const cell::NeighbourEstimate> external) {
  MapStepReport rep;
  rep.points_in = static_cast<std::uint32_t>(points.size());
  if (config_error_ || !pose.p.allFinite() || !pose.q.coeffs().allFinite()) return rep;

  // Sensor frame -> world frame with the pose at the frame time.
  const Eigen::Quaterniond q_ws = pose.q.normalized() * mount_.q;
  const Vec3 origin = pose.p + pose.q.normalized() * mount_.t;
  // The marker detector takes the bright returns (it ignores the others); the map takes every
  // return, below in chunks of cap::kMaxScanPoints, so a frame larger than that loses nothing.
  world_scan_.clear();
  bool bright_overflow = false;
  for (const estimation::ScanPoint& sp : points) {
    if (!(sp.reflectivity >= cfg_.markers.reflectivity_threshold)) continue;
    if (world_scan_.push_back(estimation::ScanPoint{origin + q_ws * sp.p, sp.reflectivity, sp.t_ns}) !=
        ContainerStatus::kOk) {
      bright_overflow = true;  // far past kMaxMarkerPoints: the cell holds (below)
      ++rep.points_dropped;
    }
  }
  if (points.size() > cap::kMaxScanPoints) overflows_.note(Capacity::kScanPoints);

  // Neighbours: reflective markers -> detections -> constant-velocity tracks (the paper's relative
  // localisation), or the caller's ground truth. Their returns are not obstacles (sec. III-A).
  exclude_.clear();
  NeighbourSnapshot& snap = neighbours_.write_slot();
  snap.tracks.clear();
  snap.stamp_ns = now_ns;
  snap.unseen_range = std::numeric_limits<double>::infinity();
  snap.origin = origin;
  if (cfg_.external_neighbours) {
    for (const cell::NeighbourEstimate& e : external) {
      (void)exclude_.push_back(map::NeighbourSphere{e.position, e.radius + cfg_.neighbour_exclusion_margin});
    }
  } else {
    rep.detector = detector_.detect(world_scan_.span(), origin, &detections_);
    rep.markers = static_cast<std::uint32_t>(detections_.size());
    rep.markers_rejected_wide = detector_.rejected_wide();
    if (detector_.points_overflowed()) overflows_.note(Capacity::kMarkerPoints);
    if (detector_.detections_overflowed()) overflows_.note(Capacity::kMarkerDetections);
    estimation::SensorCoverage coverage;
    coverage.origin = origin;
    coverage.q_ws = q_ws;
    coverage.elevation_min_rad = cfg_.sensor_elevation_min_deg * std::numbers::pi / 180.0;
    coverage.elevation_max_rad = cfg_.sensor_elevation_max_deg * std::numbers::pi / 180.0;
    (void)tracker_.update(seconds(now_ns), detections_.span(), coverage, cfg_.neighbour_radius);
    if (tracker_.unseen_range() < estimation::NeighbourTracker::kNoUnseen) {  // full: a robot left without a track
      overflows_.note(Capacity::kNeighbourTracks);
      snap.unseen_range = tracker_.unseen_range();
    }
    // Robots beyond the bright returns kept, or whose clusters were dropped, may be undetected;
    // with more bright returns than a frame holds, any robot may be.
    snap.unseen_range = std::min({snap.unseen_range, detector_.kept_range(), detector_.dropped_range()});
    if (bright_overflow) {
      snap.unseen_range = 0.0;
      overflows_.note(Capacity::kMarkerPoints);
    }
    estimation::NeighbourEstimates est;
    tracker_.estimates(seconds(now_ns), &est);
    for (const estimation::NeighbourEstimate& e : est) (void)snap.tracks.push_back(e);
    for (const estimation::MarkerDetection& d : detections_) {
      (void)exclude_.push_back(
          map::NeighbourSphere{d.position, cfg_.neighbour_radius + cfg_.neighbour_exclusion_margin});
    }
  }
  neighbours_.publish();

  // Local map (robot-centric, rolling), then the global map for the planner.
  (void)local_.recenter(pose.p);
  for (std::size_t first = 0; first < points.size() || first == 0; first += cap::kMaxScanPoints) {
    world_points_.clear();
    const std::size_t last = std::min(points.size(), first + cap::kMaxScanPoints);
    for (std::size_t i = first; i < last; ++i) (void)world_points_.push_back(origin + q_ws * points[i].p);
    const map::ScanInsertStats st = local_.insert_scan(origin, world_points_.span(), exclude_.span());
    if (first == 0) {
      rep.insert = st;
    } else {
      if (st.status != map::MapStatus::kOk) rep.insert.status = st.status;
      rep.insert.hits += st.hits;
      rep.insert.beyond_range += st.beyond_range;
      rep.insert.excluded += st.excluded;
      rep.insert.rejected += st.rejected;
      rep.insert.voxel_updates += st.voxel_updates;
    }
  }

  // Every occupied voxel centre that can come within delta + margin of S, here or after moving up
  // to obstacle_query_motion; the nearest kMaxObstaclePoints first (bounded-point CIRI's input).
  ObstacleSnapshot& obs = obstacles_.write_slot();
  obs.points.clear();
  obs.stamp_ns = now_ns;
  obs.origin = pose.p;
  const double query_radius =
      cfg_.cell.r_s + cfg_.cell.delta + cfg_.cell.obstacle_margin + std::max(0.0, cfg_.obstacle_query_motion);
  obs.coverage = query_radius;
  rep.query = local_.query_occupied(pose.p, query_radius, obs.points);
  if (rep.query.status == map::MapStatus::kTruncated) {
    // Exact nearest-M: every voxel nearer than the farthest kept one is in (ties at it may not be).
    double far2 = 0.0;
    for (const Vec3& q : obs.points) far2 = std::max(far2, (q - pose.p).squaredNorm());
    obs.coverage = std::sqrt(far2);
    overflows_.note(Capacity::kObstaclePoints);
  }
  if (obs.points.size() > cap::kMaxObstaclePoints) {
    const Vec3 c = pose.p;
    std::nth_element(obs.points.begin(), obs.points.begin() + cap::kMaxObstaclePoints, obs.points.end(),
                     [&c](const Vec3& a, const Vec3& b) { return (a - c).squaredNorm() < (b - c).squaredNorm(); });
  }
  obstacles_.publish();
  return rep;
}

map::PlanStatus RobotPipeline::step_plan(std::int64_t now_ns, const PoseEstimate& pose) {
  if (config_error_ || !cfg_.use_replanner) return map::PlanStatus::kBadInput;
  // The global map takes the local map's changes at the planner's rate (only the blocks whose
  // voxels changed class since the last fold; a full sweep of the window costs ~10 ms). Same thread
  // as step_map: no race.
  (void)global_.accumulate_changes(local_);
  // A* stays inside the geofence's altitude band (altitude_band_map.hpp).
  const map::AltitudeBandMap<Global> banded(global_, cfg_.ground_z + cfg_.min_altitude + cfg_.planner_floor_margin,
                                            cfg_.ground_z + cfg_.max_altitude - cfg_.planner_ceiling_margin, pose.p,
                                            cfg_.goal);
  const map::ReplanOutcome out = replanner_.update(seconds(now_ns), pose.p, cfg_.goal, banded);
  if (out.replanned) {
    PathSnapshot& ps = paths_.write_slot();
    ps.stamp_ns = now_ns;
    ps.status = out.result.status;
    ps.path.clear();
    for (const Vec3& v : replanner_.path()) (void)ps.path.push_back(v);
    paths_.publish();
    return out.result.status;
  }
  return replanner_.last_result().status;
}

cell::CellStatus RobotPipeline::step_cell(std::int64_t now_ns, const PoseEstimate& pose,
                                          std::span<const cell::NeighbourEstimate> external) {
  obstacles_.update();
  neighbours_.update();
  paths_.update();
  CellTarget& target = cell_target_.write_slot();
  target.stamp_ns = now_ns;
  if (config_error_) {
    target.valid = false;
    cell_target_.publish();
    return cell::CellStatus::kInvalidParams;
  }

  // Neighbour estimates at this time (tracks extrapolated with their constant-velocity model).
  cell_neighbours_.clear();
  cell_neighbour_blind_.clear();  // empty with external neighbours: all see each other
  std::span<const cell::NeighbourEstimate> neighbours = cell_neighbours_.span();
  double neighbour_coverage = std::numeric_limits<double>::infinity();
  if (cfg_.external_neighbours) {
    neighbours = external;  // any number: the cell keeps the nearest and shrinks (kMaxNeighbours rule)
    for (const cell::NeighbourEstimate& e : external) {
      if (cell_neighbours_.push_back(e) != ContainerStatus::kOk) break;  // inspection copy only
    }
  } else {
    const NeighbourSnapshot& ns = neighbours_.read();
    const double dt = seconds(now_ns - ns.stamp_ns);
    // A robot left without a track may have come closer since the frame, and we moved.
    neighbour_coverage = ns.unseen_range - (pose.p - ns.origin).norm() - cfg_.closing_speed_bound * std::max(0.0, dt);
    const bool planar = cfg_.cell.planar();
    const double keep = cfg_.blind_keep_radius();
    for (const estimation::NeighbourEstimate& e : ns.tracks) {
      const double margin = std::min(cfg_.neighbour_margin_max, cfg_.neighbour_sigma_margin * e.position_sigma);
      Vec3 pj = e.position + e.velocity * dt;
      // A robot held outside our window may be anywhere under (over) us by now: its face is level,
      // and it grows by the partial-view bias and the drift since it was last seen.
      const bool below = e.hidden == estimation::HiddenSide::kBelow && pj.z() < pose.p.z();
      const bool above = e.hidden == estimation::HiddenSide::kAbove && pj.z() > pose.p.z();
      double drift = 0.0;  // >= 0: speed and cap validated at construction
      if (!planar && (below || above) && (pj - pose.p).head<2>().squaredNorm() < keep * keep) {
        if (cfg_.blind_track_level_face) pj.head<2>() = pose.p.head<2>();
        drift = cfg_.blind_hold_bias_radii * cfg_.neighbour_radius +
                std::min(cfg_.blind_level_drift_max, cfg_.blind_level_drift_speed * (e.unseen_s + std::max(0.0, dt)));
      }
      // The neighbour carries the same sensor as we do (one team): it sees us iff our band would.
      // The planar RBL-2D baseline keeps the paper's cell: its robots share one height, and a
      // track's height error in a crowd (up to 0.5 m at the edge of a view) flagged level
      // neighbours as blind (Table 2 RBL-2D, 10 seeds: 2 contacts, none before).
      const bool blind = !planar && !blind_test_band_.sees(pj, pose.p);
      const double lead =
          blind ? std::min(cfg_.blind_neighbour_lead_max, cfg_.blind_neighbour_lead_s * e.velocity.norm()) : 0.0;
      (void)cell_neighbours_.push_back(
          cell::NeighbourEstimate{pj, cfg_.neighbour_radius + std::max(0.0, margin) + lead + drift});
      (void)cell_neighbour_blind_.push_back(blind ? std::uint8_t{1} : std::uint8_t{0});
    }
    neighbours = cell_neighbours_.span();
  }

  // Moving waypoint wp_i (Fig. 6) on the latest A* path; RBL: the goal itself. Before the first
  // path, or when planning failed outright, the goal direction clipped to r_s.
  const Vec3 to_goal = cfg_.goal - pose.p;
  const double goal_dist = to_goal.norm();
  goal_reached_ = goal_reached_ || to_goal.head<2>().norm() <= cfg_.goal_radius;  // vertical cylinder, as the metrics
  Vec3 wp = goal_dist > cfg_.cell.r_s ? Vec3(pose.p + to_goal * (cfg_.cell.r_s / goal_dist)) : cfg_.goal;
  if (!cfg_.use_replanner) {
    wp = cfg_.goal;  // p-bar = goal in the RBL baseline
  } else if (!paths_.read().path.empty()) {
    const map::WaypointResult r = map::waypoint_on_path(paths_.read().path.span(), pose.p, cfg_.waypoint);
    if (r.status == map::WaypointStatus::kOk) wp = r.wp;
  }
  waypoint_ = wp;

  // Heading h: the body x axis in the horizontal plane (the FoV is defined about it).
  const double yaw = yaw_of(pose.q);
  cell::CellInput in;
  in.position = pose.p;
  in.heading = Vec3(std::cos(yaw), std::sin(yaw), 0.0);
  in.velocity = pose.v;
  in.neighbours = neighbours;
  in.neighbour_blind = cell_neighbour_blind_.span();
  in.neighbour_coverage = neighbour_coverage;
  const std::span<const Vec3> obstacle_points = obstacles_.read().points.span();
  const std::size_t n_near = std::min(obstacle_points.size(), cap::kMaxObstaclePoints);
  in.obstacle_points = obstacle_points.first(n_near);
  in.obstacle_points_far = obstacle_points.subspan(n_near);
  // We moved since the frame: the ball the kept points cover, seen from here, is that much smaller.
  in.obstacle_coverage = obstacles_.read().coverage - (pose.p - obstacles_.read().origin).norm();
  in.waypoint = wp;
  if (cfg_.symmetric_cell_slab) {  // see PipelineConfig::symmetric_cell_slab
    const double floor = cfg_.ground_z + cfg_.min_altitude;
    const double ceiling = cfg_.ground_z + cfg_.max_altitude;
    const double a = std::max(std::min(pose.p.z() - floor, ceiling - pose.p.z()), cfg_.cell_slab_min_half_height);
    geofence_[1].d = std::isfinite(a) ? std::min(ceiling, std::max(pose.p.z(), floor) + a) : ceiling;
  }
  in.geofence = geofence_.span();
  const cell::CellStatus st = cell_.step(in, cfg_.cell, cell_out_);
  if (cell::is_failure(st)) ++cell_failures_;
  const cell::CellDiagnostics& dg = cell_out_.diag;
  if (dg.neighbours_dropped > 0) overflows_.note(Capacity::kCellNeighbours);
  if (dg.ciri_face_capacity) overflows_.note(Capacity::kCiriFaces);
  if (dg.polytope_face_capacity) overflows_.note(Capacity::kPolytopeFaces);
  // On failure the cell's output already is the safe hold (p^D = p): pass it on either way.
  target.valid = true;
  target.desired_position = cell_out_.desired_position;
  target.region_valid = cfg_.mpc_cell_check && !cell::is_failure(st);  // the copy only when it is read
  if (target.region_valid) target.region = cell_.region();
  const Vec3& hd = cell_out_.desired_heading;
  target.desired_heading = (hd.head<2>().norm() > 1e-6) ? std::atan2(hd.y(), hd.x()) : yaw;
  cell_target_.publish();
  return st;
}

control::MpcStatus RobotPipeline::step_position(std::int64_t now_ns, const PoseEstimate& pose, VehicleMode mode) {
  cell_target_.update();
  const CellTarget& ct = cell_target_.read();
  const double dt = cfg_.mpc.dt_first;
  if (!mpc_started_) {
    // The tracker starts from the measured state, then follows its own reference (MRS style).
    mpc_state_ = control::MpcState{};
    mpc_state_.p = pose.p;
    mpc_state_.v = pose.v;
    mpc_state_.heading = yaw_of(pose.q);
    hold_position_ = pose.p;
    hold_heading_ = mpc_state_.heading;
    mpc_started_ = true;
  }
  if (mode != VehicleMode::kNominal && last_mode_ == VehicleMode::kNominal) {
    hold_position_ = mpc_state_.p;  // failsafe: hold where the reference is now, then descend
    hold_heading_ = mpc_state_.heading;
  }
  last_mode_ = mode;

  control::MpcTarget target;
  if (config_error_) {
    target.p = hold_position_;
    target.heading = hold_heading_;
  } else if (mode == VehicleMode::kNominal) {
    target.p = ct.valid ? ct.desired_position : Vec3(mpc_state_.p);
    target.heading = ct.valid ? ct.desired_heading : mpc_state_.heading;
  } else {
    if (mode == VehicleMode::kLand || mode == VehicleMode::kLanded) {
      hold_position_.z() = std::max(cfg_.ground_z, hold_position_.z() - cfg_.landing_speed * dt);
    }
    target.p = hold_position_;
    target.heading = hold_heading_;
  }
  const auto solve = [&]() {
    if (cfg_.mpc_norm_bounds) {
      mpc_.set_horizontal_direction(target.p.x() - mpc_state_.p.x(), target.p.y() - mpc_state_.p.y());
    }
    return mpc_.solve(mpc_state_, target, mpc_cmd_);
  };
  control::MpcStatus st = solve();
  if (cfg_.mpc_cell_check && !config_error_ && mode == VehicleMode::kNominal && ct.valid && ct.region_valid) {
    const Vec3 from = mpc_state_.p;
    const Vec3 to = target.p;
    constexpr int kHalvings = 3;
    const auto leaves = [&]() {
      return plan_leaves_cell(ct.region, mpc_cmd_, from, cfg_.mpc_cell_check_horizon, cfg_.mpc_cell_check_tolerance);
    };
    for (int i = 1; i <= kHalvings + 1 && leaves(); ++i) {
      target.p = i <= kHalvings ? Vec3(from + std::ldexp(1.0, -i) * (to - from)) : from;
      st = solve();
      if (i == 1) ++mpc_cell_cuts_;
    }
  }
  mpc_state_ = mpc_cmd_.next_state();

  PositionReference& ref = ref_out_.write_slot();
  ref.stamp_ns = now_ns;
  ref.valid = true;
  for (std::size_t c = 0; c < 3; ++c) {
    const auto i = static_cast<Eigen::Index>(c);
    const control::MpcAxisReference& n = mpc_cmd_.node[c][0];
    ref.p[i] = n.p;
    ref.v[i] = n.v;
    ref.a[i] = n.a;
    ref.j[i] = n.j;
  }
  ref.heading = mpc_cmd_.node[3][0].p;
  ref.heading_rate = mpc_cmd_.node[3][0].v;
  ref_out_.publish();
  return st;
}

void RobotPipeline::step_attitude(std::int64_t now_ns, const AttitudeInput& in, VehicleMode mode, AttitudeOutput& out) {
  (void)now_ns;
  if (!attitude_started_ && in.odometry_fresh) {
    attitude_.reset(in.odometry.q);
    attitude_started_ = true;
  }
  const bool odometry_late = !in.odometry_fresh && odometry_age_s_ + in.dt > cfg_.odometry_dead_reckon_after_s;
  if (in.imu_fresh && odometry_late) {
    (void)attitude_.update_gyro(in.gyro, in.dt);
  } else if (in.imu_fresh) {
    (void)attitude_.update_imu(in.gyro, in.accel, in.dt);
    if (in.odometry_fresh) (void)attitude_.update_odometry(in.odometry.q, in.odometry_dt);
  } else if (in.odometry_fresh) {
    (void)attitude_.follow_odometry(in.odometry.q, in.odometry_dt);
  } else {
    attitude_.coast(in.dt);
  }
  if (in.odometry_fresh) {
    reckoned_p_ = in.odometry.p;
    reckoned_v_ = in.odometry.v;
    odometry_age_s_ = 0.0;
  } else if (std::isfinite(in.dt) && in.dt > 0.0) {
    odometry_age_s_ += in.dt;
    if (in.imu_fresh && in.accel.allFinite()) {
      const Eigen::Quaterniond& q = attitude_.attitude();
      const Vec3 a = q * in.accel - Vec3(0.0, 0.0, cfg_.attitude_filter.gravity);
      reckoned_v_ += a * in.dt;
      // The drag-observed body velocity (x, y) corrects the integrated one: without it a gyro
      // bias of 0.002 rad/s tilts the estimate enough to fly the vehicle off at metres per second.
      if (cfg_.drag_per_mass.x() > 0.0 && cfg_.drag_per_mass.y() > 0.0 && cfg_.drag_velocity_time_s > 0.0) {
        Vec3 v_body = q.conjugate() * reckoned_v_;
        const double k = std::min(1.0, in.dt / cfg_.drag_velocity_time_s);
        v_body.x() += k * (-in.accel.x() / cfg_.drag_per_mass.x() - v_body.x());
        v_body.y() += k * (-in.accel.y() / cfg_.drag_per_mass.y() - v_body.y());
        reckoned_v_ = q * v_body;
      }
      reckoned_p_ += reckoned_v_ * in.dt;
    }
  }
  const bool reckon = odometry_late;

  const PositionReference& r = latest_reference();
  if (r.valid) att_ref_ = r;
  control::Se3Reference ref;
  ref.p = att_ref_.valid ? att_ref_.p : in.odometry.p;
  ref.v = att_ref_.v;
  ref.a = att_ref_.a;
  ref.j = att_ref_.j;
  ref.heading = att_ref_.valid ? att_ref_.heading : yaw_of(in.odometry.q);
  ref.heading_rate = att_ref_.heading_rate;
  control::Se3State st;
  st.p = reckon ? reckoned_p_ : in.odometry.p;
  st.v = reckon ? reckoned_v_ : in.odometry.v;
  st.q = attitude_.attitude();
  st.w = attitude_.angular_velocity();
  out.se3_status = se3_.update(ref, st, out.se3);
  if (mode == VehicleMode::kLanded || config_error_) {
    out.mixer_status = mixer_.mix(0.0, Vec3::Zero(), out.motors);  // idle
  } else {
    out.mixer_status = mixer_.mix(out.se3.thrust, out.se3.torque, out.motors);
  }
}

}  // namespace irbl::pipeline
