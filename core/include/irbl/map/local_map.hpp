#pragma once
// LocalMap: the robot-centric rolling voxel grid.
//
// A fixed window of NX x NY x NZ voxels of the world-anchored lattice (voxel_key.hpp) around the
// robot, kept in a RingVoxelGrid (ring_voxel_grid.hpp: recentering moves no data). Each voxel
// holds an int8 log-odds value (log_odds.hpp).
//
// Scan insertion follows OctoMap's insertPointCloud: for each return, the voxels of the beam from
// the sensor (3D DDA, ring_dda.hpp) are misses and the end voxel is a hit; beams longer than
// max_range are cut there and give no hit. Within one scan each voxel is updated at most once and a
// hit wins over a miss (a per-scan bit per voxel does the dedup). Returns inside a known
// neighbour robot are not hits, but their beam still clears free space up to the return.
// Free space is cleared only within free_range of the sensor (OctoMap clears the whole beam): the
// beam walk is most of the map's cost, and beyond the cell's ball free evidence only lowers the
// planner's cost of a voxel from unknown (x1.2) to free.
//
// Queries visit only occupied voxels, a storage block at a time (nearest_occupied.hpp).
// The object is large (1 byte per voxel plus two per-scan bit sets: 3 MB at the default
// 200 x 200 x 60): create it once at init (std::make_unique, static storage or an InitArena) and never copy it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>

#include "irbl/config/capacities.hpp"
#include "irbl/map/log_odds.hpp"
#include "irbl/map/map_types.hpp"
#include "irbl/map/nearest_occupied.hpp"
#include "irbl/map/ring_dda.hpp"
#include "irbl/map/ring_voxel_grid.hpp"
#include "irbl/map/voxel_key.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::map {

struct LocalMapConfig {
  double resolution = cap::kLocalMapResolution;  ///< voxel edge [m]
  double max_range = 20.0;                       ///< beams are cut here; a return beyond it gives no hit [m]
  double free_range = 20.0;                      ///< misses only this far along a beam [m] (>= max_range: all)
  double min_range = 0.0;                        ///< returns closer than this are ignored (self hits) [m]
  /// Walk each free beam from its end back toward the sensor and stop at the first voxel an earlier
  /// beam of the same scan already cleared (Fast-Planner's SDFMap::raycastProcess does this). Near
  /// the sensor the beams of one frame overlap, so most of every walk is skipped; a voxel that only
  /// this beam would have reached past such a stop is not cleared this frame (a nearby beam of a
  /// later frame clears it), so a stale hit can stay occupied longer. Measured (bench_map): a
  /// 20,000-point forest frame (the MID-360 at 10 Hz) inserts in 4.5 ms instead of 13.6 ms, with
  /// 359k instead of 576k voxel updates; in the simulator's 4,000-point frames it takes 17-19 % off
  /// a run's CPU. false (this struct's default): every beam is walked whole (OctoMap's
  /// semantics); pipeline::default_local_map() turns it on.
  bool early_stop_free_beams = false;
  LogOddsParams log_odds{};
};

/// Counters of one insert_scan call.
struct ScanInsertStats {
  MapStatus status = MapStatus::kOk;
  std::uint32_t hits = 0;           ///< returns that updated a voxel as occupied
  std::uint32_t beyond_range = 0;   ///< returns farther than max_range (free beam only)
  std::uint32_t excluded = 0;       ///< returns inside a neighbour sphere (free beam only)
  std::uint32_t rejected = 0;       ///< non-finite returns or closer than min_range (ignored)
  std::uint32_t voxel_updates = 0;  ///< log-odds updates applied (hits + misses)
};

template <std::size_t NX = cap::kLocalMapCellsX, std::size_t NY = cap::kLocalMapCellsY,
          std::size_t NZ = cap::kLocalMapCellsZ>
class LocalMap {
  using Grid = RingVoxelGrid<NX, NY, NZ>;

 public:
  static constexpr std::size_t kCellsX = NX;
  static constexpr std::size_t kCellsY = NY;
  static constexpr std::size_t kCellsZ = NZ;
  static constexpr std::size_t kVoxels = NX * NY * NZ;

  /// Window initially centred on the world origin. Check status(): a bad config (resolution not
  /// positive, log-odds params invalid) makes every operation return kBadConfig.
  explicit LocalMap(const LocalMapConfig& config = {})
      : config_(config),
        ok_(accepts(config, &lo_)),
        inv_res_(ok_ ? 1.0 / config.resolution : 1.0),
        grid_(lo_.occupied_threshold) {
    std::fill(touched_.begin(), touched_.end(), std::uint64_t{0});
    std::fill(missed_.begin(), missed_.end(), std::uint64_t{0});
    ok_ = ok_ && recenter(Vec3::Zero()) == MapStatus::kOk;
  }
  LocalMap(const LocalMap&) = delete;
  LocalMap& operator=(const LocalMap&) = delete;

  [[nodiscard]] MapStatus status() const { return ok_ ? MapStatus::kOk : MapStatus::kBadConfig; }
  [[nodiscard]] double resolution() const { return config_.resolution; }
  [[nodiscard]] const LocalMapConfig& config() const { return config_; }
  [[nodiscard]] const QuantizedLogOdds& log_odds_model() const { return lo_; }

  /// Forgets everything (all voxels unknown). The window does not move.
  void clear() {
    grid_.forget_all();
    std::fill(touched_.begin(), touched_.end(), std::uint64_t{0});
    std::fill(missed_.begin(), missed_.end(), std::uint64_t{0});
  }

  /// Forgets one voxel (unknown again); no-op outside the window.
  void clear_voxel(const VoxelKey& k) {
    if (in_window(k)) grid_.forget(index_of(k));
  }

  /// Moves the window so that `robot_position` is in its centre voxel (key - N/2). Voxels that
  /// leave the window are forgotten; those that stay keep their values (no copy).
  [[nodiscard]] MapStatus recenter(const Vec3& robot_position) {
    if (!ok_ && grid_.placed()) return MapStatus::kBadConfig;
    VoxelKey k{};
    if (!key_of(robot_position, inv_res_, &k)) return MapStatus::kBadInput;
    grid_.move_window({k.x - static_cast<std::int32_t>(NX / 2), k.y - static_cast<std::int32_t>(NY / 2),
                       k.z - static_cast<std::int32_t>(NZ / 2)});
    return MapStatus::kOk;
  }

  /// Inserts one LiDAR frame. `points_world` are returns in the world frame, `sensor_origin` the
  /// sensor position (must lie inside the window: recenter first). Returns within any neighbour
  /// sphere (distance <= radius) are not hits. Non-finite points are counted and skipped.
  [[nodiscard]] ScanInsertStats insert_scan(const Vec3& sensor_origin, std::span<const Vec3> points_world,
                                            std::span<const NeighbourSphere> exclude = {}) {
    ScanInsertStats st;
    if (!ok_) {
      st.status = MapStatus::kBadConfig;
      return st;
    }
    VoxelKey ok{};
    if (!key_of(sensor_origin, inv_res_, &ok)) {
      st.status = MapStatus::kBadInput;
      return st;
    }
    if (!in_window(ok)) {
      st.status = MapStatus::kSensorOutsideMap;
      return st;
    }
    for (const NeighbourSphere& s : exclude) {
      if (!all_finite(s.center) || !std::isfinite(s.radius)) {
        st.status = MapStatus::kBadInput;
        return st;
      }
    }
    next_scan_id();
    // Pass 1: hits (so that a later beam through a hit voxel of the same scan cannot clear it).
    for (const Vec3& p : points_world) {
      const Return r = classify(sensor_origin, p, exclude);
      if (r.kind != ReturnKind::kHit) continue;
      VoxelKey k{};
      if (!key_of(p, inv_res_, &k) || !in_window(k)) continue;
      const std::size_t idx = index_of(k);
      if (test_and_set(touched_, idx)) continue;
      apply_hit(idx);
      ++st.hits;
      ++st.voxel_updates;
    }
    // Pass 2: free beams.
    for (const Vec3& p : points_world) {
      const Return r = classify(sensor_origin, p, exclude);
      switch (r.kind) {
        case ReturnKind::kRejected:
          ++st.rejected;
          continue;
        case ReturnKind::kBeyondRange:
          ++st.beyond_range;
          break;
        case ReturnKind::kExcluded:
          ++st.excluded;
          break;
        case ReturnKind::kHit:
          break;
      }
      Vec3 end = r.end;  // the free part of the beam stops at free_range
      const double len2 = (end - sensor_origin).squaredNorm();
      if (len2 > config_.free_range * config_.free_range) {
        end = sensor_origin + (end - sensor_origin) * (config_.free_range / std::sqrt(len2));
      }
      st.voxel_updates += config_.early_stop_free_beams ? cast_free_back(sensor_origin, end) : cast_free(sensor_origin, end);
    }
    drain_misses();
    return st;
  }

  /// Occupied voxel centres with centre distance <= radius from `center`. When more than M are
  /// inside, the M nearest to `center` are kept (status kTruncated); output order is unspecified.
  template <std::size_t M>
  [[nodiscard]] QueryResult query_occupied(const Vec3& center, double radius, StaticVector<Vec3, M>& out) const {
    out.clear();
    if (!ok_) return {MapStatus::kBadConfig, 0};
    if (!all_finite(center) || !std::isfinite(radius) || radius < 0.0) return {MapStatus::kBadInput, 0};
    const Vec3 r3(radius, radius, radius);
    return nearest_occupied(grid_, config_.resolution, center - r3, center + r3, center, radius * radius, out);
  }

  /// Occupied voxel centres inside the box [box_min, box_max]; nearest to the box centre kept when
  /// more than M.
  template <std::size_t M>
  [[nodiscard]] QueryResult query_occupied_box(const Vec3& box_min, const Vec3& box_max,
                                               StaticVector<Vec3, M>& out) const {
    out.clear();
    if (!ok_) return {MapStatus::kBadConfig, 0};
    if (!all_finite(box_min) || !all_finite(box_max) || (box_max.array() < box_min.array()).any()) {
      return {MapStatus::kBadInput, 0};
    }
    return nearest_occupied(grid_, config_.resolution, box_min, box_max, 0.5 * (box_min + box_max), -1.0, out);
  }

  [[nodiscard]] bool key_of_point(const Vec3& p, VoxelKey* k) const { return key_of(p, inv_res_, k); }
  [[nodiscard]] bool in_window(const VoxelKey& k) const { return grid_.in_window(k); }
  /// Smallest key of the window (the window is [min, min + N) per axis).
  [[nodiscard]] VoxelKey window_min() const {
    const std::array<std::int32_t, 3>& m = grid_.window_min();
    return VoxelKey{m[0], m[1], m[2]};
  }

  /// Raw log-odds of voxel k (kUnknownLogOdds outside the window or never observed).
  [[nodiscard]] std::int8_t log_odds(const VoxelKey& k) const {
    return in_window(k) ? grid_.value(index_of(k)) : kUnknownLogOdds;
  }
  [[nodiscard]] VoxelState state(const VoxelKey& k) const { return state_of(log_odds(k)); }
  [[nodiscard]] bool is_occupied(const VoxelKey& k) const { return state(k) == VoxelState::kOccupied; }
  [[nodiscard]] VoxelState state_of(std::int8_t v) const {
    if (v == kUnknownLogOdds) return VoxelState::kUnknown;
    return v > lo_.occupied_threshold ? VoxelState::kOccupied : VoxelState::kFree;
  }
  [[nodiscard]] std::size_t occupied_count() const { return grid_.occupied_count(); }

  // ---- change tracking, for the global map's incremental fold (GlobalMap::accumulate_changes) --
  [[nodiscard]] static constexpr std::size_t block_edge() { return Grid::kEdge; }
  /// Calls f(bx, by, bz) for every storage block holding a voxel whose class (unknown, free,
  /// occupied) changed since the last call (insertions, forgetting on recenter, clear), and
  /// resets the set. A storage block's slots hold the window keys key_of_slot() gives.
  template <typename F>
  void take_changed_blocks(F&& f) {
    grid_.take_changed_blocks(std::forward<F>(f));
  }
  /// The window key stored in slot s of `axis` (inverse of the ring index).
  [[nodiscard]] std::int32_t key_of_slot(int axis, std::size_t s) const { return grid_.key_of_slot(axis, s); }

  /// Storage slot of a key of the window (ring index); exposed for the global map's sweep.
  [[nodiscard]] std::size_t index_of(const VoxelKey& k) const { return Grid::index_of(k); }
  [[nodiscard]] std::int8_t value_at_index(std::size_t idx) const { return grid_.value(idx); }
  [[nodiscard]] static constexpr std::size_t dim(int axis) { return Grid::dim(axis); }

 private:
  enum class ReturnKind : std::uint8_t { kHit, kBeyondRange, kExcluded, kRejected };
  struct Return {
    ReturnKind kind;
    Vec3 end;
  };
  using ScanBits = std::array<std::uint64_t, (kVoxels + 63) / 64>;

  /// Whether the config is usable; quantizes its log-odds model into *lo.
  static bool accepts(const LocalMapConfig& c, QuantizedLogOdds* lo) {
    return std::isfinite(c.resolution) && c.resolution > 0.0 && c.max_range > 0.0 && c.free_range > 0.0 &&
           c.min_range >= 0.0 && quantize(c.log_odds, lo);
  }

  Return classify(const Vec3& o, const Vec3& p, std::span<const NeighbourSphere> exclude) const {
    if (!all_finite(p)) return {ReturnKind::kRejected, p};
    const Vec3 d = p - o;
    const double len2 = d.squaredNorm();
    if (len2 < config_.min_range * config_.min_range) return {ReturnKind::kRejected, p};
    if (len2 > config_.max_range * config_.max_range) {
      return {ReturnKind::kBeyondRange, o + d * (config_.max_range / std::sqrt(len2))};
    }
    for (const NeighbourSphere& s : exclude) {
      if ((p - s.center).squaredNorm() <= s.radius * s.radius) return {ReturnKind::kExcluded, p};
    }
    return {ReturnKind::kHit, p};
  }

  // Per-scan bit sets: touched_ = updated by this scan (hit or miss), missed_ = cleared by a beam
  // of this scan (kept only for the early-stopping walk, which stops only at a miss: a hit voxel of
  // another beam does not mean the way to the sensor was cleared).
  void next_scan_id() {
    std::fill(touched_.begin(), touched_.end(), std::uint64_t{0});
    if (config_.early_stop_free_beams) std::fill(missed_.begin(), missed_.end(), std::uint64_t{0});
  }
  /// Sets bit idx of `bits` and says whether it was set already.
  static bool test_and_set(ScanBits& bits, std::size_t idx) {
    std::uint64_t& w = bits[idx >> 6];
    const std::uint64_t b = std::uint64_t{1} << (idx & 63);
    const bool was = (w & b) != 0;
    w |= b;
    return was;
  }
  static bool is_set(const ScanBits& bits, std::size_t idx) {
    return (bits[idx >> 6] & (std::uint64_t{1} << (idx & 63))) != 0;
  }

  /// A hit: the value rises by lo_.hit, clamped to [lo_.min, lo_.max].
  void apply_hit(std::size_t idx) {
    const std::int8_t old = grid_.value(idx);
    const int base = old == kUnknownLogOdds ? 0 : static_cast<int>(old);
    grid_.store(idx, static_cast<std::int8_t>(std::clamp(base + static_cast<int>(lo_.hit), static_cast<int>(lo_.min),
                                                         static_cast<int>(lo_.max))));
  }

  /// A free beam's miss on a voxel first visited in this scan, deferred: its value is prefetched
  /// now and updated kMissLag misses later (or at the end of the scan), so the beam walk does not
  /// wait on the value array's cache miss. Exact: within a scan each voxel takes at most one miss
  /// (the touched_ bit set), no walk reads the values, and one voxel's update does not depend on
  /// another's (the class bookkeeping only sets bits and counts).
  void defer_miss(std::size_t idx) {
    grid_.prefetch_for_store(idx);
    const std::size_t slot_i = pending_count_ % kMissLag;
    if (pending_count_ >= kMissLag) apply_miss(pending_[slot_i]);
    pending_[slot_i] = static_cast<std::uint32_t>(idx);
    ++pending_count_;
  }
  /// A miss only lowers a value (quantize() makes lo_.miss negative): only the lower clamp acts.
  void apply_miss(std::size_t idx) {
    const std::int8_t old = grid_.value(idx);
    const int base = old == kUnknownLogOdds ? 0 : static_cast<int>(old);
    grid_.store(idx, static_cast<std::int8_t>(std::max(base + static_cast<int>(lo_.miss), static_cast<int>(lo_.min))));
  }
  void drain_misses() {
    const std::size_t n = std::min(pending_count_, kMissLag);
    for (std::size_t i = pending_count_ - n; i < pending_count_; ++i) apply_miss(pending_[i % kMissLag]);
    pending_count_ = 0;
  }

  /// Misses along the beam from `o` (inside the window) to `end`, end voxel excluded; stops where
  /// the beam leaves the window. Returns the number of voxels updated.
  std::uint32_t cast_free(const Vec3& o, const Vec3& end) {
    RingDdaWalker<RingWalk::kOutward, NX, NY, NZ> w;
    std::uint32_t updates = 0;
    for (bool more = w.start(grid_, o, end, config_.resolution); more; more = w.advance()) {
      const std::size_t idx = w.index();
      // A revisit (most steps near the sensor) reads only the 300 KB bit set; the 2.4 MB value
      // array is read once per voxel and scan, later (defer_miss).
      if (!test_and_set(touched_, idx)) {
        defer_miss(idx);
        ++updates;
      }
    }
    return updates;
  }

  /// The same voxels walked from `end` back to the sensor, stopping at the first voxel already
  /// missed in this scan (LocalMapConfig::early_stop_free_beams).
  std::uint32_t cast_free_back(const Vec3& o, const Vec3& end) {
    RingDdaWalker<RingWalk::kInward, NX, NY, NZ> w;
    std::uint32_t updates = 0;
    for (bool more = w.start(grid_, o, end, config_.resolution); more; more = w.advance()) {
      const std::size_t idx = w.index();
      if (is_set(missed_, idx)) break;  // an earlier beam cleared this voxel and, near enough, the rest
      if (!test_and_set(touched_, idx)) {  // a hit of this scan is neither cleared nor a stop
        (void)test_and_set(missed_, idx);
        apply_miss(idx);
        ++updates;
      }
    }
    return updates;
  }

  LocalMapConfig config_;
  QuantizedLogOdds lo_{};  // before ok_: accepts() fills it
  bool ok_ = false;
  double inv_res_ = 1.0;
  /// Log-odds per voxel (1 byte: the free-beam walk is memory bound, about 40 % of the forest
  /// simulation's CPU), and the scan's bit sets (300 KB each), which a beam step that revisits a
  /// voxel reads instead of the 2.4 MB value array.
  Grid grid_;  // after lo_: built with its occupied threshold
  ScanBits touched_;
  ScanBits missed_;
  // cast_free's misses in flight (prefetched, not yet applied): a ring of the last kMissLag
  // (64: measured on a 10-robot run, 16 and 256 gained less).
  static constexpr std::size_t kMissLag = 64;
  static_assert(kVoxels <= 0xFFFFFFFFu, "pending_ holds 32-bit storage indices");
  std::array<std::uint32_t, kMissLag> pending_{};
  std::size_t pending_count_ = 0;
};

}  // namespace irbl::map
