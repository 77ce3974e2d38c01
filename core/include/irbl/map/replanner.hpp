#pragma once
// Replanner: when to run A*. Replans at a fixed period, at once when the goal
// moves, or when the current path becomes blocked on the map (checked every update from the
// robot's projection on the path onward, by DDA). Keeps the last good path: a failed replan with
// no partial progress keeps the previous path; a partial path (budget, no path, goal blocked)
// replaces it, since it reflects the newest map.
//
// Holds an AStarPlanner (large): create once at init. Time is passed in (seconds, monotonic).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/map/astar_planner.hpp"
#include "irbl/map/path_geometry.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::map {

struct ReplanConfig {
  double period_s = 1.0;             ///< fixed replanning period
  double goal_tolerance = 0.25;      ///< [m] goal moves larger than this trigger a replan
  /// Hysteresis of a periodic replan: when the current path still reaches the goal unblocked, a new
  /// one replaces it only if it is shorter than (1 - switch_gain) x the current path's remainder
  /// (from the robot's projection, plus the distance to it). Both lengths price vertical moves as
  /// the planner does (priced_length), so a path around an obstacle, longer but cheaper than the
  /// current one over it, is not refused for its length. Without it, two routes of about equal
  /// cost around an obstacle alternated at every replan (measured in the Table 1 clutter: the
  /// waypoint jumped between them every 1-2 s and the robot flew back and forth for 100 s).
  /// 0 turns it off.
  double switch_gain = 0.15;
  /// The robot often flies inside the planner's inflation (0.6 m) of a trunk: the blocked check lets
  /// the path's first segment leave such a zone over this length (m) instead of only exempting the
  /// robot's own voxel, which in the clutter made almost every replan a "blocked" one (120 in 60 s)
  /// and the waypoint jump between routes. Keep it <= the global map's inflation radius.
  double start_exempt_length = 0.5;
  PlannerConfig planner{};
};

enum class ReplanReason : std::uint8_t { kNone = 0, kFirst, kPeriod, kBlocked, kGoalMoved };

struct ReplanOutcome {
  bool replanned = false;
  ReplanReason reason = ReplanReason::kNone;
  PlanResult result{};  ///< of this call's plan (default when not replanned)
  bool kept_previous = false;  ///< periodic replan found no path enough shorter: the old one stays
};

template <std::size_t MaxNodes = cap::kMaxPlannerNodes, std::size_t P = cap::kMaxPathPoints>
class Replanner {
 public:
  explicit Replanner(const ReplanConfig& cfg = {}) : cfg_(cfg) {}
  Replanner(const Replanner&) = delete;
  Replanner& operator=(const Replanner&) = delete;

  template <typename Map>
  [[nodiscard]] ReplanOutcome update(double now_s, const Vec3& position, const Vec3& goal, const Map& map) {
    ReplanOutcome out;
    if (!std::isfinite(now_s) || !all_finite(position) || !all_finite(goal)) {
      out.result.status = PlanStatus::kBadInput;
      return out;
    }
    if (!has_plan_) {
      out.reason = ReplanReason::kFirst;
    } else if ((goal - goal_).norm() > cfg_.goal_tolerance) {
      out.reason = ReplanReason::kGoalMoved;
    } else if (now_s - last_plan_s_ >= cfg_.period_s) {
      out.reason = ReplanReason::kPeriod;
    } else if (path_blocked(position, map)) {
      out.reason = ReplanReason::kBlocked;
    } else {
      return out;
    }
    out.replanned = true;
    // The current path's remainder, measured before planning (the check must see the same map).
    const bool hysteresis = out.reason == ReplanReason::kPeriod && cfg_.switch_gain > 0.0 && last_.reached_goal &&
                            path_.size() >= 2 && !path_blocked(position, map);
    const double fd = cfg_.planner.descent_cost_factor;
    const double fa = cfg_.planner.ascent_cost_factor;
    double remaining = 0.0;
    if (hysteresis) {
      const std::span<const Vec3> p = path_.span();
      const PathProjection proj = project_on_path(p, position);
      remaining = priced_length(position, proj.point, fd, fa) + priced_length(proj.point, p[proj.segment + 1], fd, fa) +
                  priced_path_length(p.subspan(proj.segment + 1), fd, fa);
    }
    out.result = planner_.plan(position, goal, map, cfg_.planner, scratch_);
    last_plan_s_ = now_s;
    goal_ = goal;
    has_plan_ = true;
    if (hysteresis && out.result.reached_goal && scratch_.size() >= 2 &&
        priced_path_length(scratch_.span(), fd, fa) > (1.0 - cfg_.switch_gain) * remaining) {
      out.kept_previous = true;  // last_ keeps describing the path that is flown
      return out;
    }
    last_ = out.result;
    if (scratch_.size() >= 2 || path_.empty()) path_ = scratch_;
    return out;
  }

  /// True when a segment of the path from the robot's projection on, is blocked on the map.
  template <typename Map>
  [[nodiscard]] bool path_blocked(const Vec3& position, const Map& map) const {
    if (path_.size() < 2) return false;
    const std::span<const Vec3> p = path_.span();
    const PathProjection proj = project_on_path(p, position);
    if (!segment_free_leaving(map, proj.point, p[proj.segment + 1], cfg_.start_exempt_length)) return true;
    for (std::size_t i = proj.segment + 1; i + 1 < p.size(); ++i) {
      if (!segment_free(map, p[i], p[i + 1], false)) return true;
    }
    return false;
  }

  /// Writes the planner's whole search table (init only; see AStarPlanner::commit_table).
  void commit_planner() { planner_.commit_table(); }
  [[nodiscard]] const StaticVector<Vec3, P>& path() const { return path_; }
  [[nodiscard]] const PlanResult& last_result() const { return last_; }
  [[nodiscard]] const ReplanConfig& config() const { return cfg_; }

 private:
  ReplanConfig cfg_;
  AStarPlanner<MaxNodes> planner_;
  StaticVector<Vec3, P> path_;
  StaticVector<Vec3, P> scratch_;
  PlanResult last_{};
  Vec3 goal_ = Vec3::Zero();
  double last_plan_s_ = 0.0;
  bool has_plan_ = false;
};

}  // namespace irbl::map
