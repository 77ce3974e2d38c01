#include "irbl/cell/cell.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "irbl/cell/ball_centroid.hpp"
#include "irbl/cell/beta_rule.hpp"
#include "irbl/cell/cwvd.hpp"
#include "irbl/cell/heading_rule.hpp"
#include "irbl/cell/obstacle_escape.hpp"
#include "irbl/cell/projection.hpp"

namespace irbl::cell {

namespace {

// beta never reaches 0 in the state: eq. (5)'s decay is exponential, and 1/beta must stay finite.
constexpr double kBetaFloor = 1e-9;

bool finite_input(const CellInput& in) {
  if (!in.position.allFinite() || !in.heading.allFinite() || !in.waypoint.allFinite()) return false;
  if (in.velocity.has_value() && !in.velocity->allFinite()) return false;
  if (!(in.heading.norm() > 1e-9)) return false;
  for (const NeighbourEstimate& nb : in.neighbours) {
    if (!nb.position.allFinite() || !std::isfinite(nb.radius) || nb.radius < 0.0) return false;
  }
  if (!in.neighbour_blind.empty() && in.neighbour_blind.size() != in.neighbours.size()) return false;
  if (std::isnan(in.neighbour_coverage) || std::isnan(in.obstacle_coverage)) return false;
  for (const geom::HalfSpace& g : in.geofence) {
    if (!g.n.allFinite() || !std::isfinite(g.d) || std::abs(g.n.norm() - 1.0) > 1e-6) return false;
  }
  if (in.geofence.size() > kMaxGeofenceFaces) return false;
  for (const std::span<const Vec3> set : {in.obstacle_points, in.obstacle_points_far}) {
    for (const Vec3& q : set) {
      const double* v = q.data();
      if (!std::isfinite(v[0] + v[1] + v[2])) return false;  // NaN or inf in any component
    }
  }
  return true;
}

// How far from p the ball S may reach so that every point's sphere (radius r) that no face of
// `faces` excludes stays outside it: min |o - p| - r over those points (+inf when all are excluded).
double unexcluded_reach(const Vec3& p, std::span<const Vec3> points, std::span<const geom::HalfSpace> faces, double r) {
  double reach = std::numeric_limits<double>::infinity();
  for (const Vec3& o : points) {
    bool excluded = false;
    for (const geom::HalfSpace& h : faces) {
      if (h.excludes_ball(o, r)) {
        excluded = true;
        break;
      }
    }
    if (!excluded) reach = std::min(reach, (o - p).norm() - r);
  }
  return reach;
}

// How far from p a CWVD face lets S reach (the face's distance from p; negative when p is outside).
double face_reach(const geom::HalfSpace& h, const Vec3& p) { return -h.signed_distance(p); }

// Degraded statuses: the first one seen is reported.
void note(CellStatus& current, CellStatus s) {
  if (current == CellStatus::kOk) current = s;
}

}  // namespace

const char* to_string(CellStatus s) {
  switch (s) {
    case CellStatus::kOk:
      return "ok";
    case CellStatus::kNeighboursTruncated:
      return "neighbours_truncated";
    case CellStatus::kNeighbourTooClose:
      return "neighbour_too_close";
    case CellStatus::kCiriNotConverged:
      return "ciri_not_converged";
    case CellStatus::kCellShrunk:
      return "cell_shrunk";
    case CellStatus::kInvalidParams:
      return "invalid_params";
    case CellStatus::kInvalidInput:
      return "invalid_input";
    case CellStatus::kNeighbourCoincident:
      return "neighbour_coincident";
    case CellStatus::kTooManyObstaclePoints:
      return "too_many_obstacle_points";
    case CellStatus::kSeedInObstacle:
      return "seed_in_obstacle";
    case CellStatus::kObstacleFaceCapacity:
      return "obstacle_face_capacity";
    case CellStatus::kObstacleSetFailed:
      return "obstacle_set_failed";
    case CellStatus::kEmptyCell:
      return "empty_cell";
  }
  return "unknown";
}

void Cell::reset() {
  initialised_ = false;
  seed_b_valid_ = false;
  wp_state_ = WaypointRuleState{};
  beta_ = 0.0;
  hold_valid_ = false;
}

Vec3 Cell::hold_at(const Vec3& p) {
  if (!hold_valid_ || (hold_point_ - p).norm() > kHoldRelatchDistance) {
    hold_point_ = p;
    hold_valid_ = true;
  }
  return hold_point_;
}

CellStatus Cell::fail(CellStatus s, const CellInput& in, CellOutput& out) {
  const Vec3 p = in.position.allFinite() ? in.position : last_position_;
  const double hn = in.heading.allFinite() ? in.heading.norm() : 0.0;
  const Vec3 h = hn > 1e-9 ? Vec3(in.heading / hn) : last_heading_;
  out.c_b = p;
  out.c_s = p;
  out.proj_w = p;
  out.desired_position = hold_at(p);  // hold position (latched)
  out.diag.holding = true;
  out.desired_heading = h;
  out.beta = beta_;
  out.beta_next = beta_;
  out.p_bar = wp_state_.p_bar;
  out.p_bar_next = wp_state_.p_bar;
  out.diag.status = s;
  seed_b_valid_ = false;  // restart CIRI from {p, p}
  return s;
}

CellStatus Cell::fail_in_obstacle(const CellInput& in, const CellParams& params, CellOutput& out) {
  (void)fail(CellStatus::kSeedInObstacle, in, out);
  if (!(params.escape_max_step > 0.0)) return CellStatus::kSeedInObstacle;
  // region_ holds A's faces and the geofence here (C failed before its faces were added).
  const EscapeResult e = obstacle_escape(in.position, in.obstacle_points, params.delta + params.obstacle_margin,
                                         params.escape_clearance, params.escape_max_step, params.planar(),
                                         region_.faces.span());
  if (!e.found) return CellStatus::kSeedInObstacle;
  out.desired_position = e.target;
  out.diag.escaping = true;
  out.diag.holding = false;
  hold_valid_ = false;  // the escape moves: a hold after it latches afresh
  return CellStatus::kSeedInObstacle;
}

CellStatus Cell::fail_empty(const CellInput& in, const CellParams& params, CellOutput& out) {
  (void)fail(CellStatus::kEmptyCell, in, out);
  const std::size_t n_cwvd = out.diag.cwvd_faces;  // region_: A's faces first, then geofence and C
  // Between robots that see each other the paper's hold stands: each yields its half (eqs. 1-3),
  // and a crowd that jumps out of its cells at once runs into itself (RBL, Table 2, delta 1).
  if (n_cwvd == 0 || !blind_present_ || !(params.neighbour_escape_reach > 0.0)) return CellStatus::kEmptyCell;
  const Vec3 p = in.position;
  // Clearance of q from the neighbours: how far outside the nearest one's Delta_ij it is.
  const auto clearance = [&](const Vec3& q) {
    double c = std::numeric_limits<double>::infinity();
    for (const NeighbourEstimate& nb : in.neighbours) {
      c = std::min(c, (q - nb.position).norm() - (params.delta + nb.radius));
    }
    return c;
  };
  escape_region_.center = region_.center;
  escape_region_.radius = std::min(region_.radius, params.neighbour_escape_reach);
  escape_region_.planar = region_.planar;
  escape_region_.faces.clear();
  for (std::size_t i = n_cwvd; i < region_.faces.size(); ++i) (void)escape_region_.faces.push_back(region_.faces[i]);
  if (samples_.build(escape_region_, params.sample_spacing, params.min_samples) != SampleStatus::kOk) {
    return CellStatus::kEmptyCell;
  }
  const std::span<const Vec3> q = samples_.points();
  double best_c = clearance(p);
  double best_d2 = 0.0;
  Vec3 best = p;
  for (const Vec3& s : q) {
    const double c = clearance(s);
    const double d2 = (s - p).squaredNorm();
    if (c > best_c + 1e-9 || (c > best_c - 1e-9 && d2 < best_d2)) {
      best_c = c;
      best_d2 = d2;
      best = s;
    }
  }
  if (best_d2 == 0.0) return CellStatus::kEmptyCell;  // nothing better than p: hold
  out.desired_position = best;
  if (region_.planar) out.desired_position.z() = p.z();
  out.diag.neighbour_escape = true;
  out.diag.holding = false;
  hold_valid_ = false;
  return CellStatus::kEmptyCell;
}

CellStatus Cell::build_region(const CellInput& in, const CellParams& params, CellOutput& out) {
  region_.center = in.position;
  region_.radius = params.r_s;
  region_.planar = params.planar();
  region_.faces.clear();
  const Vec3& p = in.position;

  // Capacities that overflowed upstream: S keeps to what was seen in full.
  if (in.obstacle_coverage < std::numeric_limits<double>::infinity()) {
    const double reach = in.obstacle_coverage - (params.delta + params.obstacle_margin);
    if (reach < region_.radius) {
      region_.radius = std::max(0.0, reach);
      out.diag.shrunk_for_obstacles = true;
    }
  }
  if (in.neighbour_coverage < std::numeric_limits<double>::infinity()) {
    // The face an unseen robot of the team (radius delta) at that range would give, toward any side.
    geom::HalfSpace h;
    const double d = std::max(in.neighbour_coverage, 1e-6);
    const double reach =
        cwvd_halfspace(p, params.delta, p + d * Vec3::UnitX(), params.delta, params.cwvd_epsilon, &h) == CwvdStatus::kInvalidInput
            ? 0.0
            : face_reach(h, p);
    if (reach < region_.radius) {
      region_.radius = std::max(0.0, reach);
      out.diag.shrunk_for_neighbours = true;
    }
  }

  // At most kMaxNeighbours: keep the nearest (insertion into a short sorted list). Over capacity,
  // only faces that cut S compete (the others cannot change B), and S then shrinks inside every
  // face left out, so B never reaches a dropped neighbour's side.
  const bool over = in.neighbours.size() > cap::kMaxNeighbours;
  const auto cuts_s = [&](std::size_t i) {
    geom::HalfSpace h;
    const NeighbourEstimate& nb = in.neighbours[i];
    const CwvdStatus s = cwvd_halfspace(p, params.delta, nb.position, nb.radius, params.cwvd_epsilon, &h);
    return s == CwvdStatus::kInvalidInput || s == CwvdStatus::kCoincident || face_reach(h, p) < region_.radius;
  };
  std::array<std::uint32_t, cap::kMaxNeighbours> chosen{};
  std::array<double, cap::kMaxNeighbours> chosen_d2{};
  std::size_t n_chosen = 0;
  for (std::size_t i = 0; i < in.neighbours.size(); ++i) {
    if (over && !cuts_s(i)) continue;
    const double d2 = (in.neighbours[i].position - p).squaredNorm();
    if (n_chosen == cap::kMaxNeighbours && d2 >= chosen_d2[n_chosen - 1]) continue;
    std::size_t k = n_chosen < cap::kMaxNeighbours ? n_chosen++ : n_chosen - 1;
    while (k > 0 && chosen_d2[k - 1] > d2) {
      chosen[k] = chosen[k - 1];
      chosen_d2[k] = chosen_d2[k - 1];
      --k;
    }
    chosen[k] = static_cast<std::uint32_t>(i);
    chosen_d2[k] = d2;
  }
  if (over) {
    std::array<std::uint32_t, cap::kMaxNeighbours> kept = chosen;
    std::sort(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(n_chosen));
    double reach = region_.radius;
    std::uint32_t dropped = 0;
    for (std::size_t i = 0; i < in.neighbours.size(); ++i) {
      if (std::binary_search(kept.begin(), kept.begin() + static_cast<std::ptrdiff_t>(n_chosen), static_cast<std::uint32_t>(i)) ||
          !cuts_s(i)) {
        continue;
      }
      geom::HalfSpace h;
      const NeighbourEstimate& nb = in.neighbours[i];
      const CwvdStatus s = cwvd_halfspace(p, params.delta, nb.position, nb.radius, params.cwvd_epsilon, &h);
      if (s == CwvdStatus::kInvalidInput) return CellStatus::kInvalidInput;
      if (s == CwvdStatus::kCoincident) return CellStatus::kNeighbourCoincident;
      reach = std::min(reach, face_reach(h, p));
      ++dropped;
    }
    out.diag.neighbours_dropped = dropped;
    if (dropped > 0) {
      region_.radius = std::max(0.0, reach);
      note(out.diag.status, CellStatus::kNeighboursTruncated);
    }
  }

  blind_inside_delta_ = false;
  blind_present_ = false;
  for (std::size_t k = 0; k < n_chosen; ++k) {
    const NeighbourEstimate& nb = in.neighbours[chosen[k]];
    const bool blind = !in.neighbour_blind.empty() && in.neighbour_blind[chosen[k]] != 0;
    geom::HalfSpace h;
    const CwvdStatus s = cwvd_halfspace(in.position, params.delta, nb.position, nb.radius, params.cwvd_epsilon, &h);
    if (s == CwvdStatus::kCoincident) return CellStatus::kNeighbourCoincident;
    if (s == CwvdStatus::kInvalidInput) return CellStatus::kInvalidInput;
    if (s == CwvdStatus::kInsideDelta) note(out.diag.status, CellStatus::kNeighbourTooClose);
    blind_present_ = blind_present_ || blind;
    blind_inside_delta_ = blind_inside_delta_ || (blind && s == CwvdStatus::kInsideDelta);
    (void)region_.faces.push_back(h);  // capacity: kMaxNeighbours CWVD + kMaxPolytopeFaces C faces
  }
  out.diag.cwvd_faces = static_cast<std::uint32_t>(n_chosen);
  out.diag.neighbours_used = static_cast<std::uint32_t>(n_chosen);
  if (out.diag.shrunk_for_obstacles || out.diag.shrunk_for_neighbours) note(out.diag.status, CellStatus::kCellShrunk);
  // Geofence (flight-stack limits such as a floor and a ceiling): B stays inside. When the robot is
  // already outside a face, the face is moved to pass through p, so the cell leads back inside.
  geofence_.clear();
  for (const geom::HalfSpace& g : in.geofence) {
    geom::HalfSpace f = g;
    if (f.signed_distance(in.position) > 0.0) f.d = f.n.dot(in.position);
    if (geofence_.push_back(f) != ContainerStatus::kOk || region_.faces.push_back(f) != ContainerStatus::kOk) {
      out.diag.polytope_face_capacity = true;
      return CellStatus::kObstacleFaceCapacity;
    }
  }
  return CellStatus::kOk;
}

bool Cell::shrink_to_unexcluded(const Vec3& p, std::span<const Vec3> points, std::span<const geom::HalfSpace> faces,
                                double radius, const CellParams& params, CellOutput& out) {
  const double reach = unexcluded_reach(p, points, faces, radius);
  // Too little room left to be worth a cell (less than one sample step): hold instead.
  if (!(reach > params.sample_spacing)) return false;
  if (reach < region_.radius) {
    region_.radius = reach;
    note(out.diag.status, CellStatus::kCellShrunk);
  }
  return true;
}

CellStatus Cell::build_obstacle_set(const CellInput& in, const CellParams& params, CellOutput& out) {
  const Vec3& p = in.position;
  const geom::Polytope* c_set = &obstacle_faces_;
  if (params.obstacle_set == ObstacleSetMethod::kCiri) {
    bounds_.clear();
    const double r = region_.radius;
    const Vec3 half = Vec3::Constant(r);
    (void)bounds_.add_box(p - half, p + half);
    for (const geom::HalfSpace& g : geofence_) (void)bounds_.add(g);  // C inside the geofence too
    // Direction: no more than ciri_back_extent behind p, against p_bar (see cell_params.hpp).
    Vec3 ahead = wp_state_.p_bar - p;
    if (params.planar()) ahead.z() = 0.0;
    const double ahead_norm = ahead.norm();
    if (ahead_norm > 1e-6 && params.ciri_back_extent < r) {
      geom::HalfSpace back;
      back.n = -ahead / ahead_norm;
      back.d = back.n.dot(p) + params.ciri_back_extent;
      static_assert(6 + kMaxGeofenceFaces + 1 <= cap::kMaxPolytopeFaces, "CIRI bounds: box, geofence, back cut");
      (void)bounds_.add(back);
    }
    // Seeds (sec. III-A): {p, p} at start, then {p, proj_W(c_B) of the previous step}.
    Vec3 seed_b = p;
    if (seed_b_valid_ && (seed_b_ - p).norm() < r) seed_b = seed_b_;
    if (params.planar()) seed_b.z() = p.z();
    // The last proj_W(c_B) can lie beyond this step's bounds (p_bar turned since, e.g. eq. (7)'s
    // reset): start again from {p, p} rather than fail.
    if (!bounds_.contains(seed_b, 1e-9)) seed_b = p;
    geom::CiriParams cp;
    cp.robot_radius = params.delta + params.obstacle_margin;
    cp.max_iterations = params.ciri_max_iterations;
    cp.min_volume_gain = params.ciri_min_volume_gain;
    cp.initial_radius = params.ciri_initial_radius;
    cp.start = params.ciri_line_seed ? geom::CiriStart::kLineSeed : geom::CiriStart::kNeedle;
    const geom::CiriStatus s = ciri_.inflate(p, seed_b, in.obstacle_points, bounds_, cp, ciri_result_);
    out.diag.ciri_iterations = ciri_result_.iterations;
    out.diag.seed_b_clipped = ciri_result_.seed_b_clipped;
    switch (s) {
      case geom::CiriStatus::kOk:
        break;
      case geom::CiriStatus::kMvieNotConverged:
        note(out.diag.status, CellStatus::kCiriNotConverged);
        break;
      case geom::CiriStatus::kSeedInObstacle:
        return CellStatus::kSeedInObstacle;
      case geom::CiriStatus::kFaceCapacity:
        out.diag.ciri_face_capacity = true;
        if (ciri_result_.points_unseparated != 0) {
          // C left some spheres in: S shrinks to the nearest of them (kMaxCiriCandidateFaces rule).
          if (!shrink_to_unexcluded(p, in.obstacle_points, ciri_result_.polytope.faces().span(), cp.robot_radius, params, out)) {
            return CellStatus::kObstacleFaceCapacity;
          }
        }
        break;
      case geom::CiriStatus::kInvalidInput:
        return CellStatus::kObstacleSetFailed;
    }
    // Bounded-point CIRI: the points beyond its input get faces from its final ellipsoid.
    const geom::FarSeparation fs = ciri_.separate_far(p, in.obstacle_points_far, cp, ciri_result_);
    out.diag.far_separated = fs.separated;
    out.diag.far_left = fs.left;
    c_set = &ciri_result_.polytope;
  } else {
    obstacle_faces_.clear();
    std::uint32_t added = 0;
    const SeparationStatus s = separator_.build(p, in.obstacle_points, params.delta + params.obstacle_margin,
                                                region_.radius, obstacle_faces_, added);
    switch (s) {
      case SeparationStatus::kOk:
        break;
      case SeparationStatus::kSeedInObstacle:
        return CellStatus::kSeedInObstacle;
      case SeparationStatus::kFaceCapacity:
        out.diag.ciri_face_capacity = true;
        if (!shrink_to_unexcluded(p, in.obstacle_points, obstacle_faces_.faces().span(), params.delta + params.obstacle_margin,
                                  params, out)) {
          return CellStatus::kObstacleFaceCapacity;
        }
        break;
      case SeparationStatus::kInvalidInput:
        return CellStatus::kObstacleSetFailed;
    }
  }
  for (const geom::HalfSpace& h : c_set->faces()) {
    if (region_.faces.push_back(h) != ContainerStatus::kOk) {
      out.diag.polytope_face_capacity = true;
      return CellStatus::kObstacleFaceCapacity;
    }
  }
  out.diag.obstacle_faces = static_cast<std::uint32_t>(c_set->size());
  out.diag.face_count = static_cast<std::uint32_t>(region_.faces.size());
  // Far points that no face of B excludes (CIRI's faces full, a point by the seed segment, or the
  // separator, which does not take them): S stops short of the nearest, or the cell holds.
  out.diag.far_points = static_cast<std::uint32_t>(in.obstacle_points_far.size());
  const bool far_checked_by_ciri = params.obstacle_set == ObstacleSetMethod::kCiri;
  if (!in.obstacle_points_far.empty() && (!far_checked_by_ciri || out.diag.far_left > 0)) {
    const double before = region_.radius;
    if (!shrink_to_unexcluded(p, in.obstacle_points_far, region_.faces.span(), params.delta + params.obstacle_margin,
                              params, out)) {
      return CellStatus::kObstacleFaceCapacity;
    }
    if (region_.radius < before) out.diag.shrunk_for_obstacles = true;
  }
  return CellStatus::kOk;
}

CellStatus Cell::step(const CellInput& in, const CellParams& params, CellOutput& out) {
  out = CellOutput{};
  out.param_check = params.validate();
  if (!out.param_check.ok()) return fail(CellStatus::kInvalidParams, in, out);
  if (!finite_input(in)) return fail(CellStatus::kInvalidInput, in, out);
  if (in.obstacle_points.size() > cap::kMaxObstaclePoints) return fail(CellStatus::kTooManyObstaclePoints, in, out);

  const Vec3 p = in.position;
  const Vec3 h = in.heading.normalized();
  last_position_ = p;
  last_heading_ = h;
  const bool planar = params.planar();
  const bool rbl2d = params.mode == CellMode::kRbl2D;
  Vec3 wp = in.waypoint;
  if (planar) wp.z() = p.z();
  if (!initialised_) {
    beta_ = params.beta_d;
    wp_state_ = WaypointRuleState{wp, false};
    seed_b_valid_ = false;
    initialised_ = true;
  }
  if (rbl2d) wp_state_ = WaypointRuleState{wp, false};  // RBL-2D: p_bar = goal, no replanner (item 8)
  if (planar) wp_state_.p_bar.z() = p.z();

  // 1-2: B's constraints.
  if (const CellStatus s = build_region(in, params, out); s != CellStatus::kOk) return fail(s, in, out);
  if (!(region_.radius > 0.0)) return fail_empty(in, params, out);  // shrunk to nothing: no room to move
  if (const CellStatus s = build_obstacle_set(in, params, out); s != CellStatus::kOk) {
    return s == CellStatus::kSeedInObstacle ? fail_in_obstacle(in, params, out) : fail(s, in, out);
  }

  // 3: samples, psi, centroids.
  switch (samples_.build(region_, params.sample_spacing, params.min_samples)) {
    case SampleStatus::kOk:
      break;
    case SampleStatus::kEmpty:
      return fail_empty(in, params, out);
    case SampleStatus::kInvalidInput:
      return fail(CellStatus::kInvalidInput, in, out);
  }
  const std::span<const Vec3> q = samples_.points();
  out.diag.sample_count = static_cast<std::uint32_t>(q.size());
  out.diag.effective_spacing = samples_.spacing();
  out.diag.samples_coarsened = samples_.spacing() > params.sample_spacing * (1.0 + 1e-9);
  out.diag.sensing_radius = region_.radius;

  const Vec3 p_bar = wp_state_.p_bar;
  double beta = std::max(beta_, kBetaFloor);
  dist_.compute(q, p_bar);
  Vec3 c_b = density_centroid(q, dist_, beta);
  std::uint32_t evals = 1;
  bool beta_min_unmet = false;  // eq. (6) could not put c_B d_u inside B (B thinner than 2 d_u)
  // eq. (6): beta <- max(beta, beta_min). dist(c_B(beta), dB) grows with beta (the centroid spreads
  // from the point of B nearest p_bar toward B's plain centroid), so beta_min > beta only when c_B is
  // closer than d_u to the boundary; only then is the bounded search run, on [beta, beta_search_max].
  if (region_.boundary_distance(c_b) < params.d_u && beta < params.beta_search_max) {
    const BetaMinResult r =
        search_beta_min(q, dist_, region_, params.d_u, std::max(beta, params.beta_search_min), params.beta_search_max,
                        static_cast<std::uint32_t>(params.beta_search_iterations));
    evals += r.evaluations;
    out.diag.beta_min = r.beta_min;
    if (r.beta_min > beta) {
      beta = r.beta_min;
      c_b = r.centroid;
      out.diag.beta_min_active = true;
    }
    beta_min_unmet = r.boundary_distance < params.d_u;
  }
  const Vec3 c_s = ball_centroid(p, region_.radius, p_bar, beta, planar);

  // 4: proj_W(c_B) and the MPC targets (eqs. 9-10).
  const FieldOfView fov = params.effective_fov();
  const FovFrame frame(p, h, fov, params.sensor_band);
  const ProjectionResult proj = project_to_visible(q, c_b, frame);
  const Vec3 proj_w = proj.found ? proj.point : p;  // p is in W by definition (step i)
  const HeadingDecision hd = heading_rule(p, h, c_b, proj_w, fov.cos_half_horizontal());

  // 5: the rules, integrated exactly over one period.
  const double dt = params.dt();
  const double beta_next = std::max(kBetaFloor, advance_beta(beta, beta_decay_active(p, c_b, c_s, params.d1, params.d2),
                                                             params.beta_d, params.k_beta, dt));
  if (!rbl2d) {
    bool reset = false;
    if (wp_state_.rotated) {
      dist_wp_.compute(q, wp);
      const Vec3 c_b_bar = density_centroid(q, dist_wp_, beta);  // c_bar_B: p_bar = wp
      ++evals;
      const Vec3 rotated = rotated_waypoint(p, wp, params.rotation_offset, params.rotate_counter_clockwise);
      reset = p_bar_reset_due(wp_state_, p, c_b, c_b_bar, rotated, params.p_bar_reset_tolerance);
    }
    if (reset) {
      wp_state_ = WaypointRuleState{wp, false};  // eq. (7), second line
      out.diag.p_bar_reset = true;
    } else {
      advance_p_bar(wp_state_, p, wp, rotation_active(p, c_b, c_s, params.d3, params.d4), params.rotation_offset,
                    params.rotate_counter_clockwise, params.k_wp, dt);
    }
  }
  beta_ = beta_next;
  seed_b_ = proj_w;
  seed_b_valid_ = true;

  out.c_b = c_b;
  out.c_s = c_s;
  out.proj_w = proj_w;
  out.desired_heading = hd.desired_heading;
  if (hd.advance) {
    out.desired_position = hd.desired_position;
    if (beta_min_unmet && params.unmet_step_cap > 0.0 && !rbl2d) {
      // eq. (6) left c_B closer than d_u to the boundary of B (B thinner than 2 d_u): the margin for
      // the tracking error is gone, so p^D stays within unmet_step_cap of p, on the segment p ->
      // proj_W(c_B) (inside B, which is convex and holds p). Not in the paper; the RBL-2D baseline
      // keeps the paper's cell.
      const Vec3 step = out.desired_position - p;
      const double n = step.norm();
      if (n > params.unmet_step_cap) out.desired_position = p + step * (params.unmet_step_cap / n);
      out.diag.step_capped = n > params.unmet_step_cap;
    }
    hold_valid_ = false;
  } else if (blind_inside_delta_ && !region_.within_faces(p, 1e-9)) {
    // eq. (10)'s hold, but a neighbour that cannot see us is closer than Delta_ij, so A cuts p off.
    // Holding would leave the whole separation to a robot that does not know we are there; back
    // into B instead, to its sample nearest p, while turning as eq. (10) asks. Not in the paper:
    // its robots always see each other.
    std::size_t best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < q.size(); ++i) {
      const double d2 = (q[i] - p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    out.desired_position = q[best];
    if (planar) out.desired_position.z() = p.z();
    hold_valid_ = false;
    out.diag.retreating = true;
  } else {
    // eq. (10)'s "otherwise": hold (latched) and turn. A latch outside a face of B (cut off since)
    // restarts at p, which C always holds (A too, unless a neighbour is closer than Delta_ij). The
    // planar cell keeps its plane z = p.z.
    if (hold_valid_ && !region_.within_faces(hold_point_, 1e-9)) hold_valid_ = false;
    if (!hold_valid_ && in.velocity.has_value() && params.hold_brake_lead > 0.0) {
      // A hold that begins while moving starts hold_brake_lead back along the velocity, on the way
      // just flown, if B still holds it (else at p): the tracker then brakes as if the hold had
      // begun that much earlier.
      Vec3 lead = p - params.hold_brake_lead * *in.velocity;
      if (planar) lead.z() = p.z();
      if ((lead - p).norm() < kHoldRelatchDistance && region_.within_faces(lead, 0.0)) {
        hold_point_ = lead;
        hold_valid_ = true;
      }
    }
    out.desired_position = hold_at(p);
    if (planar) out.desired_position.z() = p.z();
    out.diag.holding = true;
  }
  out.beta = beta;
  out.p_bar = p_bar;
  out.beta_next = beta_;
  out.p_bar_next = wp_state_.p_bar;
  out.diag.centroid_evaluations = evals;
  out.diag.centroid_visible = proj.centroid_visible;
  out.diag.advancing = hd.advance;
  out.diag.p_bar_rotated = wp_state_.rotated;
  return out.diag.status;
}

}  // namespace irbl::cell
