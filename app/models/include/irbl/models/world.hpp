#pragma once
// The simulated world: a ground plane and static obstacles (obstacle.hpp: vertical cylinders for
// trunks and poles, spheres for branches and canopy, axis-aligned boxes for walls), with analytic ray
// intersection and exact distance-to-surface queries. Acceleration: a uniform 3-D grid for rays
// (3-D DDA; trunks and canopy fall in different cells) and a uniform 2-D x-y grid for distance
// queries (ring search), in world_index.cpp; the world file (JSON) in world_json.cpp. Used by the
// LiDAR simulator (through a per-frame RayFan, ray_fan.hpp, which returns this raycast's hits), the
// metrics (d^o_min) and the traversability estimate (eq. 8).
//
// Heap use: building the world and its index allocates; raycast() and distance() do not.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "irbl/geometry/types.hpp"
#include "irbl/models/obstacle.hpp"

namespace irbl::models {

struct RayHit {
  double t = kNoHit;  ///< ray parameter of the hit (distance for a unit direction)
  int obstacle = -1;  ///< index into World::obstacles(), -1 = ground, -2 = nothing
  double reflectivity = 0.0;
  [[nodiscard]] bool hit() const { return t != kNoHit; }
};

/// Start and goal of one robot of a scenario (world frame, metres).
struct RobotTask {
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
};

/// How the world's traversability was measured (eq. 8); stored in the world file.
struct TauRecord {
  double value = std::numeric_limits<double>::quiet_NaN();  ///< NaN: not measured / no obstacles
  double delta = 0.0;                                       ///< robot radius used
  std::uint64_t trials = 0;                                 ///< n of eq. (8)
  std::uint64_t seed = 0;                                   ///< Monte Carlo seed
  double cap = 0.0;                                         ///< longest distance one trial may count
  Vec3 region_lo = Vec3::Zero();                            ///< box where the random starts are drawn
  Vec3 region_hi = Vec3::Zero();
  double disc_radius = 0.0;  ///< > 0: starts drawn in this x-y disc of the region
  std::string method;        ///< which implementation measured it
};

class World {
 public:
  World() = default;

  // ---- contents ------------------------------------------------------------------------------
  void set_ground(bool enabled, double z = 0.0) {
    ground_enabled_ = enabled;
    ground_z_ = z;
  }
  [[nodiscard]] bool ground_enabled() const { return ground_enabled_; }
  [[nodiscard]] double ground_z() const { return ground_z_; }

  /// Adds an obstacle; invalidates the index (call build_index() before queries).
  void add(const Obstacle& ob);
  void clear_obstacles();
  [[nodiscard]] const std::vector<Obstacle>& obstacles() const { return obstacles_; }

  std::vector<RobotTask>& tasks() { return tasks_; }
  [[nodiscard]] const std::vector<RobotTask>& tasks() const { return tasks_; }

  // ---- provenance (written to / read from JSON) ----------------------------------------------
  std::string generator = "manual";
  std::uint64_t seed = 0;
  std::string params_json = "{}";  ///< generator parameters, as a JSON object text
  TauRecord tau;
  double ground_reflectivity = 20.0;  ///< Livox scale, like grass or soil

  // ---- index and queries ---------------------------------------------------------------------
  /// Builds the x-y grid (cell edge `cell` metres) and the 3-D ray grid. Queries before this see
  /// no obstacles. Returns false, leaving the world unindexed, when the obstacles are not finite or
  /// either grid would need more than kMaxIndexCells cells or kMaxIndexEntries obstacle entries
  /// (obstacles kilometres apart, or a huge box over a fine grid: memory the index must not take).
  bool build_index(double cell = 2.0);
  static constexpr std::size_t kMaxIndexCells = std::size_t{1} << 22;
  static constexpr std::size_t kMaxIndexEntries = std::size_t{1} << 24;
  [[nodiscard]] bool indexed() const { return indexed_; }

  /// Nearest hit of the ray o + t d, t in (t_min, t_max], d unit length; obstacles and ground.
  [[nodiscard]] RayHit raycast(const Vec3& o, const Vec3& d, double t_max, double t_min = 0.0) const;
  /// Smallest Euclidean distance from p to an obstacle surface (negative inside one; the ground
  /// is not an obstacle here). Returns +inf when the world has no obstacles. Searches no farther
  /// than `max_radius` in x-y (returns a value > max_radius when nothing is that close; that value is then a lower
  /// bound, so sphere tracing stays safe).
  [[nodiscard]] double distance(const Vec3& p, double max_radius = std::numeric_limits<double>::infinity()) const;
  /// Same, but also counts the ground plane (height of p above it) when it is enabled.
  [[nodiscard]] double distance_with_ground(const Vec3& p) const;

  /// Per obstacle (index as obstacles()): its x-y bounding circle, padded so rounding never culls a
  /// hit, and its z extent; built by build_index() (empty before).
  struct Bound {
    double cx, cy, r, zlo, zhi;
  };
  [[nodiscard]] const std::vector<Bound>& bounds() const { return bound_; }

  /// Bounds of all obstacles (valid after build_index(); lo > hi when empty).
  [[nodiscard]] const Vec3& obstacles_lo() const { return lo_; }
  [[nodiscard]] const Vec3& obstacles_hi() const { return hi_; }

  // ---- files ---------------------------------------------------------------------------------
  /// JSON text of the whole world (format "irbl-world" version 1). Doubles round-trip exactly.
  [[nodiscard]] std::string to_json() const;
  /// Parses JSON text; on failure returns false and writes a reason to *error (if given).
  bool from_json(const std::string& text, std::string* error = nullptr);
  bool save(const std::string& path, std::string* error = nullptr) const;
  bool load(const std::string& path, std::string* error = nullptr);

 private:
  void cell_of(double x, double y, long* cx, long* cy) const;
  [[nodiscard]] double raycast_obstacles(const Vec3& o, const Vec3& d, double t_min, double t_max, int* which) const;

  std::vector<Obstacle> obstacles_;
  std::vector<RobotTask> tasks_;
  bool ground_enabled_ = true;
  double ground_z_ = 0.0;

  // Grid (CSR: cell k holds cell_items_[cell_start_[k] .. cell_start_[k+1]) ).
  bool indexed_ = false;
  double cell_ = 2.0;
  double gx0_ = 0.0, gy0_ = 0.0;
  long nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_items_;
  std::vector<Bound> bound_;  // bounds(): cheap rejects in raycast and RayFan
  // 3-D grid for raycast() (CSR like the x-y one).
  double cell3_ = 1.5;
  Vec3 g3_lo_ = Vec3::Zero();
  long n3_[3] = {0, 0, 0};
  std::vector<std::uint32_t> c3_start_;
  std::vector<std::uint32_t> c3_items_;
  Vec3 lo_ = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi_ = Vec3::Constant(-std::numeric_limits<double>::infinity());
};

}  // namespace irbl::models
