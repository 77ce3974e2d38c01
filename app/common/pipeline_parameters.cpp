#include "pipeline_parameters.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "irbl/config/capacities.hpp"

namespace irbl::app {
namespace {

using pipeline::PipelineConfig;

struct Entry {
  ParameterInfo info;
  void (*set)(PipelineConfig&, double);
  double (*get)(const PipelineConfig&);
};


// One entry per field: `expr` is the field's path inside PipelineConfig.
#define IRBL_REAL(name, expr, lo, hi, doc)                                                       \
  Entry {                                                                                        \
    {name, ParameterType::kReal, lo, hi, doc}, [](PipelineConfig& c, double v) { c.expr = v; },  \
        [](const PipelineConfig& c) { return static_cast<double>(c.expr); }                      \
  }
#define IRBL_COUNT(name, expr, lo, hi, doc)                                                                  \
  Entry {                                                                                                    \
    {name, ParameterType::kCount, lo, hi, doc},                                                              \
        [](PipelineConfig& c, double v) { c.expr = static_cast<decltype(c.expr)>(v); },                      \
        [](const PipelineConfig& c) { return static_cast<double>(c.expr); }                                  \
  }
#define IRBL_FLAG(name, expr, doc)                                                                        \
  Entry {                                                                                                 \
    {name, ParameterType::kFlag, 0.0, 1.0, doc}, [](PipelineConfig& c, double v) { c.expr = v != 0.0; }, \
        [](const PipelineConfig& c) { return c.expr ? 1.0 : 0.0; }                                        \
  }
// The MPC's weights and limits: one value for the x, y and z channels.
#define IRBL_MPC_XYZ(name, field, lo, hi, doc)                                                          \
  Entry {                                                                                               \
    {name, ParameterType::kReal, lo, hi, doc},                                                          \
        [](PipelineConfig& c, double v) {                                                               \
          for (std::size_t k = 0; k < 3; ++k) c.mpc.channel[k].field = v;                               \
        },                                                                                              \
        [](const PipelineConfig& c) { return c.mpc.channel[0].field; }                                  \
  }

// The horizontal (x and y) channels alike.
#define IRBL_MPC_XY(name, field, lo, hi, doc)                                                           \
  Entry {                                                                                               \
    {name, ParameterType::kReal, lo, hi, doc},                                                          \
        [](PipelineConfig& c, double v) {                                                               \
          for (std::size_t k = 0; k < 2; ++k) c.mpc.channel[k].field = v;                               \
        },                                                                                              \
        [](const PipelineConfig& c) { return c.mpc.channel[0].field; }                                  \
  }

const std::array kEntries{
    // --- the cell (names of the flight config's [cell] section) ---
    IRBL_REAL("cell.d_u", cell.d_u, 0.0, 5.0, "eq. (6): distance c_B keeps from the boundary of B (m)"),
    IRBL_REAL("cell.beta_d", cell.beta_d, 1e-6, 100.0, "eq. (5): beta's rest value beta^D"),
    IRBL_REAL("cell.cwvd_epsilon", cell.cwvd_epsilon, 0.0, 10.0, "eqs. (1-3): CWVD epsilon"),
    IRBL_REAL("cell.rotation_offset", cell.rotation_offset, 0.0, 1.5, "eq. (7): varepsilon (rad)"),
    IRBL_FLAG("cell.rotate_counter_clockwise", cell.rotate_counter_clockwise, "eq. (7): rotation sense about +z"),
    IRBL_REAL("cell.d1", cell.d1, 0.0, 20.0, "eq. (5): d1 (m)"),
    IRBL_REAL("cell.d2", cell.d2, 0.0, 20.0, "eq. (5): d2 (m)"),
    IRBL_REAL("cell.d3", cell.d3, 0.0, 20.0, "eq. (7): d3 (m)"),
    IRBL_REAL("cell.d4", cell.d4, 0.0, 20.0, "eq. (7): d4 (m)"),
    IRBL_REAL("cell.r_s", cell.r_s, 0.5, 20.0, "radius of the sensing ball S (m)"),
    IRBL_REAL("cell.k_beta", cell.k_beta, 0.0, 100.0, "eq. (5) gain (1/s)"),
    IRBL_REAL("cell.k_wp", cell.k_wp, 0.0, 100.0, "eq. (7) gain (1/s)"),
    IRBL_REAL("cell.obstacle_margin", cell.obstacle_margin, 0.0, 1.0, "clearance to obstacle points beyond delta (m)"),
    IRBL_REAL("cell.sample_spacing", cell.sample_spacing, 0.02, 2.0, "grid spacing h of B's samples (m)"),
    IRBL_COUNT("cell.min_samples", cell.min_samples, 1.0, static_cast<double>(cap::kMaxCellSamples),
               "refine h while B has fewer samples"),
    IRBL_REAL("cell.beta_search_min", cell.beta_search_min, 1e-6, 100.0, "eq. (6): lower end of the beta search"),
    IRBL_REAL("cell.beta_search_max", cell.beta_search_max, 1e-6, 1000.0, "eq. (6): upper end of the beta search"),
    IRBL_COUNT("cell.beta_search_iterations", cell.beta_search_iterations, 1.0, 64.0,
               "eq. (6): golden-section iterations"),
    IRBL_COUNT("cell.ciri_max_iterations", cell.ciri_max_iterations, 1.0, static_cast<double>(cap::kMaxCiriIterations),
               "CIRI outer iterations"),
    IRBL_REAL("cell.ciri_initial_radius", cell.ciri_initial_radius, 0.001, 2.0, "CIRI's first ellipsoid: minor half-axis (m)"),
    IRBL_FLAG("cell.ciri_line_seed", cell.ciri_line_seed, "CIRI's first ellipsoid: line-seed inflation (else the needle)"),
    IRBL_REAL("cell.ciri_min_volume_gain", cell.ciri_min_volume_gain, 0.0, 1.0, "CIRI stops below this MVIE growth"),
    IRBL_REAL("cell.ciri_back_extent", cell.ciri_back_extent, 0.0, 20.0, "CIRI's reach behind p, against p_bar (m)"),
    IRBL_REAL("cell.p_bar_reset_tolerance", cell.p_bar_reset_tolerance, 0.0, 1.0,
              "eq. (7): reset when p_bar is this fraction of |wp - p| from R wp"),
    IRBL_REAL("cell.escape_clearance", cell.escape_clearance, 0.0, 2.0, "escape from inside delta: clearance sought (m)"),
    IRBL_REAL("cell.escape_max_step", cell.escape_max_step, 0.0, 5.0, "escape step cap (m); 0: hold"),
    IRBL_REAL("cell.hold_brake_lead", cell.hold_brake_lead, 0.0, 5.0, "eq. (10) hold latched this long ahead (s)"),
    IRBL_REAL("cell.neighbour_escape_reach", cell.neighbour_escape_reach, 0.0, 5.0,
              "empty cell with a blind neighbour: escape reach (m); 0: hold"),
    IRBL_REAL("cell.unmet_step_cap", cell.unmet_step_cap, 0.0, 20.0, "eq. (6) unmet: step cap (m); 0: off"),
    IRBL_REAL("cell.blind_neighbour_lead_s", blind_neighbour_lead_s, 0.0, 10.0, "blind neighbour: lead (s)"),
    IRBL_REAL("cell.blind_neighbour_lead_max", blind_neighbour_lead_max, 0.0, 10.0, "blind neighbour: lead cap (m)"),
    IRBL_REAL("cell.blind_neighbour_margin_deg", blind_neighbour_margin_deg, 0.0, 90.0,
              "blind only this far outside the band (deg)"),
    IRBL_FLAG("cell.blind_track_level_face", blind_track_level_face, "a near track held outside our window is a floor/ceiling"),
    IRBL_REAL("cell.blind_keep_reach", blind_keep_reach, 0.0, 20.0, "that holds within 2 delta + margin + this (m)"),
    IRBL_REAL("cell.blind_level_drift_speed", blind_level_drift_speed, 0.0, 10.0,
              "a level face's neighbour grows this fast while unseen (m/s)"),
    IRBL_REAL("cell.blind_level_drift_max", blind_level_drift_max, 0.0, 10.0, "cap of that growth (m)"),
    IRBL_REAL("cell.blind_hold_bias_radii", blind_hold_bias_radii, 0.0, 10.0,
              "and by this many radii from the start (partial-view bias)"),
    // --- the pipeline around the cell ---
    IRBL_REAL("pipeline.goal_radius", goal_radius, 0.05, 10.0, "goal region radius (m)"),
    IRBL_REAL("pipeline.neighbour_sigma_margin", neighbour_sigma_margin, 0.0, 10.0,
              "neighbour radius grows by this many track sigmas"),
    IRBL_REAL("pipeline.neighbour_margin_max", neighbour_margin_max, 0.0, 2.0, "cap of that growth (m)"),
    IRBL_REAL("pipeline.neighbour_exclusion_margin", neighbour_exclusion_margin, 0.0, 2.0,
              "returns this close to a neighbour are not obstacles (m)"),
    IRBL_REAL("pipeline.closing_speed_bound", closing_speed_bound, 0.0, 50.0, "unseen robots close at most this fast (m/s)"),
    IRBL_REAL("pipeline.obstacle_query_motion", obstacle_query_motion, 0.0, 5.0,
              "obstacle query reaches this far past S + delta (m)"),
    IRBL_REAL("pipeline.min_altitude", min_altitude, 0.0, 50.0, "geofence floor above ground (m)"),
    IRBL_REAL("pipeline.max_altitude", max_altitude, 0.1, 50.0, "geofence ceiling above ground (m)"),
    IRBL_REAL("pipeline.planner_ceiling_margin", planner_ceiling_margin, 0.0, 10.0, "A* keeps below the ceiling (m)"),
    IRBL_REAL("pipeline.planner_floor_margin", planner_floor_margin, 0.0, 10.0, "A* keeps above the floor (m)"),
    IRBL_REAL("pipeline.planner_clearance", planner_clearance, -1.0, 2.0,
              "A* room beyond delta + obstacle margin (m); < 0: cell.d_u"),
    IRBL_FLAG("pipeline.symmetric_cell_slab", symmetric_cell_slab, "cut the cell's slab level with the robot"),
    IRBL_REAL("pipeline.cell_slab_min_half_height", cell_slab_min_half_height, 0.01, 50.0, "that slab's least half height (m)"),
    IRBL_FLAG("pipeline.cell_within_sensor_window", cell_within_sensor_window, "W stays inside the LiDAR's window"),
    IRBL_FLAG("pipeline.mpc_norm_bounds", mpc_norm_bounds, "bound the horizontal norm of v, a, j"),
    IRBL_FLAG("pipeline.mpc_cell_check", mpc_cell_check, "the MPC's plan stays in B (target pulled back)"),
    IRBL_REAL("pipeline.mpc_cell_check_horizon", mpc_cell_check_horizon, 0.0, 8.0, "s of the plan checked against B"),
    IRBL_REAL("pipeline.mpc_cell_check_tolerance", mpc_cell_check_tolerance, 0.0, 1.0, "m a node may leave B by"),
    // --- moving waypoint and replanner ---
    IRBL_REAL("waypoint.lookahead", waypoint.lookahead, 0.1, 20.0, "wp this far beyond the projection on the path (m)"),
    IRBL_REAL("waypoint.corner_lookahead", waypoint.corner_lookahead, 0.0, 20.0, "corner cap (m); 0: off"),
    IRBL_REAL("waypoint.clamp_step", waypoint.clamp_step, 0.01, 1.0, "step of the walk back to free space (m)"),
    IRBL_REAL("replan.period_s", replan.period_s, 0.05, 60.0, "replanning period (s)"),
    IRBL_REAL("replan.goal_tolerance", replan.goal_tolerance, 0.0, 10.0, "goal moves that trigger a replan (m)"),
    IRBL_REAL("replan.switch_gain", replan.switch_gain, 0.0, 0.99, "a new path must be this much shorter"),
    IRBL_REAL("replan.start_exempt_length", replan.start_exempt_length, 0.0, 5.0, "first segment may leave inflation (m)"),
    IRBL_REAL("planner.unknown_cost_factor", replan.planner.unknown_cost_factor, 1.0, 100.0, "cost x into unknown voxels"),
    IRBL_REAL("planner.heuristic_weight", replan.planner.heuristic_weight, 1.0, 10.0, "weighted A*"),
    IRBL_REAL("planner.descent_cost_factor", replan.planner.descent_cost_factor, 1.0, 100.0,
              "per-metre price of descent (1: off; the pipeline may raise it)"),
    IRBL_REAL("planner.ascent_cost_factor", replan.planner.ascent_cost_factor, 1.0, 100.0, "same for climbing"),
    IRBL_COUNT("planner.max_expansions", replan.planner.max_expansions, 1.0, static_cast<double>(cap::kMaxPlannerNodes),
               "A* nodes per plan"),
    IRBL_REAL("global_map.inflation_radius", global_map.inflation_radius, 0.0, 2.0,
              "planner inflation floor (m; the pipeline raises it to delta + margin + d_u)"),
    // --- neighbour tracker ---
    IRBL_REAL("tracker.max_coast_s", tracker.max_coast_s, 0.05, 30.0, "drop a track unseen this long (s)"),
    IRBL_REAL("tracker.max_blind_coast_s", tracker.max_blind_coast_s, 0.05, 30.0,
              "same, while it is outside the LiDAR's window (s)"),
    IRBL_FLAG("tracker.blind_coast_horizontal_velocity", tracker.blind_coast_horizontal_velocity,
              "a blind track keeps its horizontal velocity"),
    IRBL_REAL("tracker.max_blind_keep_s", tracker.max_blind_keep_s, 0.0, 300.0,
              "a blind track this near horizontally is kept this long (s; the radius is cell.blind_keep_reach's)"),
    IRBL_REAL("tracker.birth_exclusion", tracker.birth_exclusion, 0.0, 5.0, "no new track this close to one (m)"),
    IRBL_REAL("tracker.gate_max_dist", tracker.gate_max_dist, 0.01, 20.0, "association gate (m)"),
    IRBL_COUNT("tracker.confirm_hits", tracker.confirm_hits, 1.0, 100.0, "hits to confirm a track"),
    IRBL_REAL("tracker.meas_sigma", tracker.meas_sigma, 1e-4, 5.0, "detection noise per axis (m)"),
    IRBL_REAL("tracker.accel_noise", tracker.accel_noise, 1e-4, 50.0, "white-noise acceleration (m/s^2)"),
    // --- MPC (x, y and z channels alike) ---
    IRBL_MPC_XYZ("mpc.q_p", weights.q_p, 0.0, 1e4, "position weight"),
    IRBL_MPC_XYZ("mpc.q_v", weights.q_v, 0.0, 1e4, "velocity weight"),
    IRBL_MPC_XYZ("mpc.q_a", weights.q_a, 0.0, 1e4, "acceleration weight"),
    IRBL_MPC_XYZ("mpc.r_j", weights.r_j, 1e-9, 1e4, "jerk weight (> 0)"),
    IRBL_MPC_XYZ("mpc.a_max", limits.a_max, 0.01, 50.0, "acceleration bound (m/s^2)"),
    IRBL_MPC_XYZ("mpc.j_max", limits.j_max, 0.01, 500.0, "jerk bound (m/s^3)"),
    IRBL_MPC_XY("mpc.v_max_xy", limits.v_max, 0.01, 50.0, "horizontal speed bound (m/s)"),
    IRBL_REAL("mpc.v_max_z", mpc.channel[2].limits.v_max, 0.01, 50.0, "vertical speed bound (m/s)"),
};

#undef IRBL_REAL
#undef IRBL_COUNT
#undef IRBL_FLAG
#undef IRBL_MPC_XYZ
#undef IRBL_MPC_XY

const std::array<ParameterInfo, kEntries.size()> kInfos = [] {
  std::array<ParameterInfo, kEntries.size()> a{};
  for (std::size_t i = 0; i < kEntries.size(); ++i) a[i] = kEntries[i].info;
  return a;
}();

const Entry* find(std::string_view name) {
  for (const Entry& e : kEntries) {
    if (name == e.info.name) return &e;
  }
  return nullptr;
}

std::string text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

bool parse(const Entry& e, std::string_view s, double* out) {
  if (e.info.type == ParameterType::kFlag) {
    if (s == "true" || s == "1") *out = 1.0;
    else if (s == "false" || s == "0") *out = 0.0;
    else return false;
    return true;
  }
  if (s.empty()) return false;
  double v = 0.0;
  if (e.info.type == ParameterType::kCount) {
    unsigned long long n = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), n);
    if (r.ec != std::errc{} || r.ptr != s.data() + s.size()) return false;
    v = static_cast<double>(n);
  } else {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc{} || r.ptr != s.data() + s.size() || !std::isfinite(v)) return false;
  }
  *out = v;
  return true;
}

}  // namespace

std::span<const ParameterInfo> pipeline_parameters() { return kInfos; }

std::string set_pipeline_parameter(pipeline::PipelineConfig& cfg, std::string_view name, std::string_view value) {
  const Entry* e = find(name);
  if (e == nullptr) return std::string(name) + ": unknown parameter (irbl-sim params lists them)";
  double v = 0.0;
  if (!parse(*e, value, &v)) {
    const char* want = e->info.type == ParameterType::kFlag    ? "true or false"
                       : e->info.type == ParameterType::kCount ? "a non-negative integer"
                                                               : "a finite number";
    return std::string(name) + ": must be " + want + " (got \"" + std::string(value) + "\")";
  }
  if (v < e->info.min || v > e->info.max) {
    return std::string(name) + ": must be in [" + text(e->info.min) + ", " + text(e->info.max) + "] (got " +
           std::string(value) + ")";
  }
  e->set(cfg, v);
  return {};
}

std::string set_pipeline_parameter(pipeline::PipelineConfig& cfg, std::string_view assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    std::string e(1, '"');  // appended, not "..." + string: GCC 12's -Wrestrict misfires on that at -O3
    e.append(assignment).append("\": expected KEY=VALUE");
    return e;
  }
  return set_pipeline_parameter(cfg, assignment.substr(0, eq), assignment.substr(eq + 1));
}

std::string get_pipeline_parameter(const pipeline::PipelineConfig& cfg, std::string_view name) {
  const Entry* e = find(name);
  if (e == nullptr) return {};
  const double v = e->get(cfg);
  if (e->info.type == ParameterType::kFlag) return v != 0.0 ? "true" : "false";
  return text(v);
}

}  // namespace irbl::app
