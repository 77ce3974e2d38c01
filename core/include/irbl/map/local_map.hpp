#pragma once
// LocalMap: the robot-centric rolling voxel grid.
//
// A fixed window of NX x NY x NZ voxels of the world-anchored lattice (voxel_key.hpp) around the
// robot. Storage is ring-indexed: world key k lives in slot k mod N on each axis, so recentering
// moves no data; only the slabs that leave the window are cleared (they become the slabs that
// enter it). Each voxel holds an int8 log-odds value (log_odds.hpp).
//
// Scan insertion follows OctoMap's insertPointCloud: for each return, the voxels of the beam from
// the sensor (3D DDA) are misses and the end voxel is a hit; beams longer than max_range are cut
// there and give no hit. Within one scan each voxel is updated at most once and a hit wins over
// a miss (a per-scan bit per voxel does the dedup). Returns inside a known
// neighbour robot are not hits, but their beam still clears free space up to the return.
// Free space is cleared only within free_range of the sensor (OctoMap clears the whole beam): the
// beam walk is most of the map's cost, and beyond the cell's ball free evidence only lowers the
// planner's cost of a voxel from unknown (x1.2) to free.
//
// Each 4^3 block of storage keeps a 64-bit mask of its occupied voxels, so queries visit only
// occupied voxels (and skip empty space a block at a time).
// The object is large (1 byte per voxel plus two per-scan bit sets: 3 MB at the default
// 200 x 200 x 60): create it once at init (std::make_unique, static storage or an InitArena) and never copy it.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/map/dda.hpp"
#include "irbl/map/log_odds.hpp"
#include "irbl/map/map_types.hpp"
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

/// Result of an occupied-voxel query.
struct QueryResult {
  MapStatus status = MapStatus::kOk;  ///< kTruncated: more than capacity (may be), nearest kept
  /// Occupied voxels of the region (all of them, also when truncated).
  std::size_t found = 0;
};

namespace detail {
[[nodiscard]] inline std::int32_t floor_div(std::int32_t a, std::int32_t b) {
  const std::int32_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}
[[nodiscard]] inline std::int32_t pos_mod(std::int32_t a, std::int32_t n) {
  const std::int32_t r = a % n;
  return r < 0 ? r + n : r;
}
}  // namespace detail

template <std::size_t NX = cap::kLocalMapCellsX, std::size_t NY = cap::kLocalMapCellsY,
          std::size_t NZ = cap::kLocalMapCellsZ>
class LocalMap {
  static constexpr std::size_t kEdge = cap::kLocalMapSummaryEdge;
  static_assert(NX % kEdge == 0 && NY % kEdge == 0 && NZ % kEdge == 0,
                "local map dimensions must be multiples of kLocalMapSummaryEdge");
  static_assert(NX < (1u << 20) && NY < (1u << 20) && NZ < (1u << 20), "local map too large");
  static_assert(cap::kLocalMapSummaryEdge == 4, "the occupancy mask is one 64-bit word per 4^3 block");

 public:
  static constexpr std::size_t kCellsX = NX;
  static constexpr std::size_t kCellsY = NY;
  static constexpr std::size_t kCellsZ = NZ;
  static constexpr std::size_t kVoxels = NX * NY * NZ;

  /// Window initially centred on the world origin. Check status(): a bad config (resolution not
  /// positive, log-odds params invalid) makes every operation return kBadConfig.
  explicit LocalMap(const LocalMapConfig& config = {}) : config_(config) {
    ok_ = std::isfinite(config.resolution) && config.resolution > 0.0 && config.max_range > 0.0 &&
          config.free_range > 0.0 &&
          config.min_range >= 0.0 && quantize(config.log_odds, &lo_);
    inv_res_ = ok_ ? 1.0 / config.resolution : 1.0;
    clear();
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
    clear_all_values();
    std::fill(touched_.begin(), touched_.end(), std::uint64_t{0});
    std::fill(missed_.begin(), missed_.end(), std::uint64_t{0});
  }

  /// Forgets one voxel (unknown again); no-op outside the window.
  void clear_voxel(const VoxelKey& k) {
    if (in_window(k)) forget(index_of(k));
  }

  /// Moves the window so that `robot_position` is in its centre voxel (key - N/2). Voxels that
  /// leave the window are forgotten; those that stay keep their values (no copy).
  [[nodiscard]] MapStatus recenter(const Vec3& robot_position) {
    if (!ok_ && min_key_set_) return MapStatus::kBadConfig;
    VoxelKey k{};
    if (!key_of(robot_position, inv_res_, &k)) return MapStatus::kBadInput;
    const std::array<std::int32_t, 3> target{k.x - static_cast<std::int32_t>(NX / 2),
                                             k.y - static_cast<std::int32_t>(NY / 2),
                                             k.z - static_cast<std::int32_t>(NZ / 2)};
    if (!min_key_set_) {
      min_ = target;
      min_key_set_ = true;
      return MapStatus::kOk;
    }
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      const std::int32_t shift = target[ua] - min_[ua];
      if (shift == 0) continue;
      const auto n = static_cast<std::int32_t>(dim(a));
      if (shift >= n || shift <= -n) {
        clear_all_values();
      } else if (shift > 0) {
        clear_slab(a, min_[ua], shift);  // keys [min, min + shift) leave
      } else {
        clear_slab(a, min_[ua] + n + shift, -shift);  // keys [max + 1 + shift, max] leave
      }
      min_[ua] = target[ua];
    }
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
      apply(idx, lo_.hit);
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
    return query_region(center - r3, center + r3, center, radius * radius, out);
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
    return query_region(box_min, box_max, 0.5 * (box_min + box_max), -1.0, out);
  }

  [[nodiscard]] bool key_of_point(const Vec3& p, VoxelKey* k) const { return key_of(p, inv_res_, k); }
  [[nodiscard]] bool in_window(const VoxelKey& k) const {
    return static_cast<std::uint32_t>(k.x - min_[0]) < NX && static_cast<std::uint32_t>(k.y - min_[1]) < NY &&
           static_cast<std::uint32_t>(k.z - min_[2]) < NZ;
  }
  /// Smallest key of the window (the window is [min, min + N) per axis).
  [[nodiscard]] VoxelKey window_min() const { return VoxelKey{min_[0], min_[1], min_[2]}; }

  /// Raw log-odds of voxel k (kUnknownLogOdds outside the window or never observed).
  [[nodiscard]] std::int8_t log_odds(const VoxelKey& k) const {
    return in_window(k) ? values_[index_of(k)] : kUnknownLogOdds;
  }
  [[nodiscard]] VoxelState state(const VoxelKey& k) const { return state_of(log_odds(k)); }
  [[nodiscard]] bool is_occupied(const VoxelKey& k) const { return state(k) == VoxelState::kOccupied; }
  [[nodiscard]] VoxelState state_of(std::int8_t v) const {
    if (v == kUnknownLogOdds) return VoxelState::kUnknown;
    return v > lo_.occupied_threshold ? VoxelState::kOccupied : VoxelState::kFree;
  }
  [[nodiscard]] std::size_t occupied_count() const { return occupied_total_; }

  // ---- change tracking, for the global map's incremental fold (GlobalMap::accumulate_changes) --
  [[nodiscard]] static constexpr std::size_t block_edge() { return kEdge; }
  /// Calls f(bx, by, bz) for every storage block holding a voxel whose class (unknown, free,
  /// occupied) changed since the last call (insertions, forgetting on recenter, clear), and
  /// resets the set. A storage block's slots hold the window keys key_of_slot() gives.
  template <typename F>
  void take_changed_blocks(F&& f) {
    for (std::size_t w = 0; w < changed_.size(); ++w) {
      std::uint64_t bits = changed_[w];
      changed_[w] = 0;
      while (bits != 0) {
        const std::size_t b = 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
        bits &= bits - 1;
        if (b >= kBX * kBY * kBZ) break;
        f(b % kBX, (b / kBX) % kBY, b / (kBX * kBY));
      }
    }
  }
  /// The window key stored in slot s of `axis` (inverse of the ring index).
  [[nodiscard]] std::int32_t key_of_slot(int axis, std::size_t s) const {
    const std::size_t n = dim(axis);
    const std::int32_t m = min_[static_cast<std::size_t>(axis)];
    return m + static_cast<std::int32_t>((s + n - slot(m, n)) % n);
  }

  /// Storage slot of a key of the window (ring index); exposed for the global map's sweep.
  [[nodiscard]] std::size_t index_of(const VoxelKey& k) const {
    return slot(k.x, NX) + NX * (slot(k.y, NY) + NY * slot(k.z, NZ));
  }
  [[nodiscard]] std::int8_t value_at_index(std::size_t idx) const { return values_[idx]; }
  [[nodiscard]] static constexpr std::size_t dim(int axis) { return axis == 0 ? NX : (axis == 1 ? NY : NZ); }

 private:
  enum class ReturnKind : std::uint8_t { kHit, kBeyondRange, kExcluded, kRejected };
  struct Return {
    ReturnKind kind;
    Vec3 end;
  };
  static constexpr std::size_t kBX = NX / kEdge;
  static constexpr std::size_t kBY = NY / kEdge;
  static constexpr std::size_t kBZ = NZ / kEdge;
  static constexpr std::size_t kRowWords = (kBX + 63) / 64;

  static std::size_t slot(std::int32_t k, std::size_t n) {
    return static_cast<std::size_t>(detail::pos_mod(k, static_cast<std::int32_t>(n)));
  }
  static std::size_t block_of_index(std::size_t idx) {
    const std::size_t sx = idx % NX;
    const std::size_t sy = (idx / NX) % NY;
    const std::size_t sz = idx / (NX * NY);
    return sx / kEdge + kBX * (sy / kEdge + kBY * (sz / kEdge));
  }
  void mark_changed(std::size_t idx) {
    const std::size_t b = block_of_index(idx);
    changed_[b / 64] |= std::uint64_t{1} << (b % 64);
  }
  /// Flips the occupancy bit of slot idx in its block mask.
  void toggle_occupied(std::size_t idx) {
    const std::size_t sx = idx % NX;
    const std::size_t sy = (idx / NX) % NY;
    const std::size_t sz = idx / (NX * NY);
    const std::size_t block = sx / kEdge + kBX * (sy / kEdge + kBY * (sz / kEdge));
    const std::size_t bit = sx % kEdge + kEdge * (sy % kEdge + kEdge * (sz % kEdge));
    block_mask_[block] ^= std::uint64_t{1} << bit;
    // Row summary: bit sx / kEdge of row (sy / kEdge, sz / kEdge) says "this block holds an occupied
    // voxel", so the query skips empty blocks without touching the 300 KB block-mask array.
    const std::size_t bx = sx / kEdge;
    std::uint64_t& word = row_mask_[(block / kBX) * kRowWords + bx / 64];
    const std::uint64_t row_bit = std::uint64_t{1} << (bx % 64);
    word = block_mask_[block] != 0 ? (word | row_bit) : (word & ~row_bit);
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
  static bool test_and_set(std::array<std::uint64_t, (kVoxels + 63) / 64>& bits, std::size_t idx) {
    std::uint64_t& w = bits[idx >> 6];
    const std::uint64_t b = std::uint64_t{1} << (idx & 63);
    const bool was = (w & b) != 0;
    w |= b;
    return was;
  }
  static bool is_set(const std::array<std::uint64_t, (kVoxels + 63) / 64>& bits, std::size_t idx) {
    return (bits[idx >> 6] & (std::uint64_t{1} << (idx & 63))) != 0;
  }

  void apply(std::size_t idx, std::int8_t delta) {
    const std::int8_t old = values_[idx];
    const int base = old == kUnknownLogOdds ? 0 : static_cast<int>(old);
    const int nv = std::clamp(base + static_cast<int>(delta), static_cast<int>(lo_.min), static_cast<int>(lo_.max));
    values_[idx] = static_cast<std::int8_t>(nv);
    const int thr = lo_.occupied_threshold;
    if (old == kUnknownLogOdds || (old > thr) != (nv > thr)) class_changed(idx, old, nv);
  }

  /// The bookkeeping for a voxel whose value went from `old` to `nv` and whose class changed
  /// (apply(), and cast_free's inlined miss).
  void class_changed(std::size_t idx, std::int8_t old, int nv) {
    mark_changed(idx);
    const bool was = old != kUnknownLogOdds && old > lo_.occupied_threshold;
    const bool now = nv > static_cast<int>(lo_.occupied_threshold);
    if (was != now) {
      toggle_occupied(idx);
      if (now) {
        ++occupied_total_;
      } else {
        --occupied_total_;
      }
    }
  }

  /// A free beam's miss on a voxel first visited in this scan, deferred: its value is prefetched
  /// now and updated kMissLag misses later (or at the end of the scan), so the beam walk does not
  /// wait on the value array's cache miss. Exact: within a scan each voxel takes at most one miss
  /// (the touched_ bit set), no walk reads the values, and one voxel's update does not depend on
  /// another's (the class bookkeeping only sets bits and counts).
  void defer_miss(std::size_t idx) {
    __builtin_prefetch(&values_[idx], 1);
    const std::size_t slot_i = pending_count_ % kMissLag;
    if (pending_count_ >= kMissLag) apply_miss(pending_[slot_i]);
    pending_[slot_i] = static_cast<std::uint32_t>(idx);
    ++pending_count_;
  }
  /// A miss only lowers a value (quantize() makes lo_.miss negative): only the lower clamp acts.
  void apply_miss(std::size_t idx) {
    const std::int8_t old = values_[idx];
    const int base = old == kUnknownLogOdds ? 0 : static_cast<int>(old);
    const int nv = std::max(base + static_cast<int>(lo_.miss), static_cast<int>(lo_.min));
    values_[idx] = static_cast<std::int8_t>(nv);
    const int thr = lo_.occupied_threshold;
    if (old == kUnknownLogOdds || (old > thr) != (nv > thr)) class_changed(idx, old, nv);
  }
  void drain_misses() {
    const std::size_t n = std::min(pending_count_, kMissLag);
    for (std::size_t i = pending_count_ - n; i < pending_count_; ++i) apply_miss(pending_[i % kMissLag]);
    pending_count_ = 0;
  }

  void forget(std::size_t idx) {
    const std::int8_t old = values_[idx];
    if (old != kUnknownLogOdds) mark_changed(idx);
    if (old != kUnknownLogOdds && old > lo_.occupied_threshold) {
      toggle_occupied(idx);
      --occupied_total_;
    }
    values_[idx] = kUnknownLogOdds;
  }

  /// One DDA step of a beam walk on one axis of the ring storage: slot s moves by st, wrapping at n,
  /// and the storage index by st * stride (the axis' stride in values_).
  static void ring_step(std::int32_t& s, std::ptrdiff_t& idx, std::int32_t st, std::int32_t n, std::ptrdiff_t stride) {
    s += st;
    idx += st * stride;
    if (s == n) {
      s = 0;
      idx -= n * stride;
    } else if (s < 0) {
      s = n - 1;
      idx += n * stride;
    }
  }

  /// Misses along the beam from `o` (inside the window) to `end`, end voxel excluded; stops where
  /// the beam leaves the window. Returns the number of voxels updated.
  std::uint32_t cast_free(const Vec3& o, const Vec3& end) {
    DdaWalker w;
    if (!w.init(o, end, config_.resolution)) return 0;
    const VoxelKey k0 = w.key();
    std::array<std::int32_t, 3> s{static_cast<std::int32_t>(slot(k0.x, NX)), static_cast<std::int32_t>(slot(k0.y, NY)),
                                  static_cast<std::int32_t>(slot(k0.z, NZ))};
    // Steps left on each axis before the beam leaves the window.
    std::array<std::int32_t, 3> win{};
    const std::array<std::int32_t, 3> kk{k0.x, k0.y, k0.z};
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      win[ua] = w.step(a) >= 0 ? min_[ua] + static_cast<std::int32_t>(dim(a)) - 1 - kk[ua] : kk[ua] - min_[ua];
    }
    // The walk inlined on raw state with one scalar per axis (this loop is the simulator's hottest;
    // per-axis arrays indexed by the step's axis kept it in memory): the same voxels in the same
    // order as DdaWalker::next_axis()/advance(), ties to the first axis.
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const DdaWalker::Raw r = w.raw();
    double tx = r.t_max[0], ty = r.t_max[1], tz = r.t_max[2];
    const double dtx = r.t_delta[0], dty = r.t_delta[1], dtz = r.t_delta[2];
    std::uint32_t rx = r.remaining[0], ry = r.remaining[1], rz = r.remaining[2];
    std::int32_t wx = win[0], wy = win[1], wz = win[2];
    std::int32_t sx = s[0], sy = s[1], sz = s[2];
    const std::int32_t stx = w.step(0), sty = w.step(1), stz = w.step(2);
    constexpr auto kNX = static_cast<std::int32_t>(NX), kNY = static_cast<std::int32_t>(NY),
                   kNZ = static_cast<std::int32_t>(NZ);
    auto idx = static_cast<std::ptrdiff_t>(index_of(k0));
    std::uint32_t updates = 0;
    for (;;) {
      const double tmin = std::min(tx, std::min(ty, tz));
      if (tmin == kInf) break;  // no step left: the current voxel is the end voxel, not a miss
      const auto uidx = static_cast<std::size_t>(idx);
      // A revisit (most steps near the sensor) reads only the 300 KB bit set; the 2.4 MB value
      // array is read once per voxel and scan, later (defer_miss).
      if (!test_and_set(touched_, uidx)) {
        defer_miss(uidx);
        ++updates;
      }
      if (tx == tmin) {
        if (wx-- == 0) break;  // the next voxel is outside the window
        tx = --rx == 0 ? kInf : tx + dtx;
        ring_step(sx, idx, stx, kNX, 1);
      } else if (ty == tmin) {
        if (wy-- == 0) break;
        ty = --ry == 0 ? kInf : ty + dty;
        ring_step(sy, idx, sty, kNY, kNX);
      } else {
        if (wz-- == 0) break;
        tz = --rz == 0 ? kInf : tz + dtz;
        ring_step(sz, idx, stz, kNZ, static_cast<std::ptrdiff_t>(kNX) * kNY);
      }
    }
    return updates;
  }

  /// The same beam walked from `end` back to the sensor voxel (included), stopping at the first voxel
  /// already missed in this scan (LocalMapConfig::early_stop_free_beams). As in cast_free the end
  /// voxel is not a miss; a beam that leaves the window starts at its last voxel inside, which is.
  std::uint32_t cast_free_back(const Vec3& o, const Vec3& end) {
    // Clip the segment to the window's box (o is inside): the walk then never leaves it.
    const Vec3 d = end - o;
    double t_exit = 1.0;
    for (int a = 0; a < 3; ++a) {
      const auto ua = static_cast<std::size_t>(a);
      if (d[a] == 0.0) continue;
      const double lo = static_cast<double>(min_[ua]) * config_.resolution;
      const double hi = static_cast<double>(min_[ua] + static_cast<std::int32_t>(dim(a))) * config_.resolution;
      t_exit = std::min(t_exit, ((d[a] > 0.0 ? hi : lo) - o[a]) / d[a]);
    }
    Vec3 start = end;
    bool skip_first = true;
    if (t_exit < 1.0) {
      skip_first = false;
      VoxelKey k{};
      double t = t_exit;
      for (int i = 0; i < 4; ++i) {  // step inside past rounding at the box face
        t = std::max(0.0, t - config_.resolution * 1e-3 * static_cast<double>(1 << (2 * i)) / std::max(d.norm(), 1e-12));
        start = o + t * d;
        if (key_of(start, inv_res_, &k) && in_window(k)) break;
      }
      if (!key_of(start, inv_res_, &k) || !in_window(k)) return 0;
    }
    DdaWalker w;
    if (!w.init(start, o, config_.resolution)) return 0;
    const VoxelKey k0 = w.key();
    std::int32_t sx = static_cast<std::int32_t>(slot(k0.x, NX)), sy = static_cast<std::int32_t>(slot(k0.y, NY)),
                 sz = static_cast<std::int32_t>(slot(k0.z, NZ));
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const DdaWalker::Raw r = w.raw();
    double tx = r.t_max[0], ty = r.t_max[1], tz = r.t_max[2];
    const double dtx = r.t_delta[0], dty = r.t_delta[1], dtz = r.t_delta[2];
    std::uint32_t rx = r.remaining[0], ry = r.remaining[1], rz = r.remaining[2];
    const std::int32_t stx = w.step(0), sty = w.step(1), stz = w.step(2);
    constexpr auto kNX = static_cast<std::int32_t>(NX), kNY = static_cast<std::int32_t>(NY),
                   kNZ = static_cast<std::int32_t>(NZ);
    auto idx = static_cast<std::ptrdiff_t>(index_of(k0));
    std::uint32_t updates = 0;
    bool first = true;
    for (;;) {
      const auto uidx = static_cast<std::size_t>(idx);
      if (!(first && skip_first)) {
        if (is_set(missed_, uidx)) break;  // an earlier beam cleared this voxel and, near enough, the rest
        if (!test_and_set(touched_, uidx)) {  // a hit of this scan is neither cleared nor a stop
          (void)test_and_set(missed_, uidx);
          apply_miss(uidx);
          ++updates;
        }
      }
      first = false;
      const double tmin = std::min(tx, std::min(ty, tz));
      if (tmin == kInf) break;  // the sensor's voxel was the last
      if (tx == tmin) {
        tx = --rx == 0 ? kInf : tx + dtx;
        ring_step(sx, idx, stx, kNX, 1);
      } else if (ty == tmin) {
        ty = --ry == 0 ? kInf : ty + dty;
        ring_step(sy, idx, sty, kNY, kNX);
      } else {
        tz = --rz == 0 ? kInf : tz + dtz;
        ring_step(sz, idx, stz, kNZ, static_cast<std::ptrdiff_t>(kNX) * kNY);
      }
    }
    return updates;
  }

  void clear_all_values() {
    std::fill(values_.begin(), values_.end(), kUnknownLogOdds);
    std::fill(block_mask_.begin(), block_mask_.end(), std::uint64_t{0});
    std::fill(row_mask_.begin(), row_mask_.end(), std::uint64_t{0});
    std::fill(changed_.begin(), changed_.end(), ~std::uint64_t{0});  // every block may have changed
    occupied_total_ = 0;
  }

  /// Forgets the `count` consecutive keys starting at `first` on `axis` (all of the other axes).
  void clear_slab(int axis, std::int32_t first, std::int32_t count) {
    for (std::int32_t i = 0; i < count; ++i) {
      const std::size_t sa = slot(first + i, dim(axis));
      if (axis == 0) {
        for (std::size_t z = 0; z < NZ; ++z)
          for (std::size_t y = 0; y < NY; ++y) forget(sa + NX * (y + NY * z));
      } else if (axis == 1) {
        for (std::size_t z = 0; z < NZ; ++z)
          for (std::size_t x = 0; x < NX; ++x) forget(x + NX * (sa + NY * z));
      } else {
        for (std::size_t y = 0; y < NY; ++y)
          for (std::size_t x = 0; x < NX; ++x) forget(x + NX * (y + NY * sa));
      }
    }
  }

  /// Shared by the ball (r2 >= 0: centre distance^2 <= r2) and box (r2 < 0) queries.
  ///
  /// Selection of the nearest M without a heap over all of them: pass 1 visits every occupied
  /// voxel of the region (empty blocks skipped through the row summary, blocks beyond the ball
  /// culled), fills `out` while it has room and bins every distance^2 into a histogram. When all
  /// fit, that is the answer. Otherwise the histogram gives the boundary bin: pass 2 keeps every
  /// voxel of the nearer bins and, in the slots left, the nearest of the boundary bin by a small
  /// max-heap over those slots only. Exact nearest-M; no voxel of a nearer bin is ever dropped.
  template <std::size_t M>
  QueryResult query_region(const Vec3& lo, const Vec3& hi, const Vec3& ref, double r2,
                           StaticVector<Vec3, M>& out) const {
    VoxelKey klo{};
    VoxelKey khi{};
    if (!key_of(lo, inv_res_, &klo) || !key_of(hi, inv_res_, &khi)) return {MapStatus::kBadInput, 0};
    // Voxel whose centre is in [lo, hi]: floor(x/res - 0.5) + 1 .. floor(x/res - 0.5).
    const double res = config_.resolution;
    const std::array<std::int32_t, 3> a0{
        std::max(static_cast<std::int32_t>(std::floor(lo.x() * inv_res_ - 0.5)) + 1, min_[0]),
        std::max(static_cast<std::int32_t>(std::floor(lo.y() * inv_res_ - 0.5)) + 1, min_[1]),
        std::max(static_cast<std::int32_t>(std::floor(lo.z() * inv_res_ - 0.5)) + 1, min_[2])};
    const std::array<std::int32_t, 3> a1{std::min(static_cast<std::int32_t>(std::floor(hi.x() * inv_res_ - 0.5)),
                                                  min_[0] + static_cast<std::int32_t>(NX) - 1),
                                         std::min(static_cast<std::int32_t>(std::floor(hi.y() * inv_res_ - 0.5)),
                                                  min_[1] + static_cast<std::int32_t>(NY) - 1),
                                         std::min(static_cast<std::int32_t>(std::floor(hi.z() * inv_res_ - 0.5)),
                                                  min_[2] + static_cast<std::int32_t>(NZ) - 1)};
    QueryResult qr;
    if (a0[0] > a1[0] || a0[1] > a1[1] || a0[2] > a1[2]) return qr;
    constexpr auto E = static_cast<std::int32_t>(kEdge);
    const double block_len = res * static_cast<double>(kEdge);
    std::array<std::int32_t, 3> b0{};
    std::array<std::int32_t, 3> b1{};
    for (std::size_t ax = 0; ax < 3; ++ax) {
      b0[ax] = detail::floor_div(a0[ax], E);
      b1[ax] = detail::floor_div(a1[ax], E);
    }
    // Storage block of each world block of the range (no modulo in the block loop). The range lies
    // in the window, so it spans at most kB + 1 blocks per axis.
    std::array<std::size_t, kBX + 1> tx{};
    std::array<std::size_t, kBY + 1> ty{};
    std::array<std::size_t, kBZ + 1> tz{};
    for (std::int32_t b = b0[0]; b <= b1[0]; ++b) tx[static_cast<std::size_t>(b - b0[0])] = slot(b * E, NX) / kEdge;
    for (std::int32_t b = b0[1]; b <= b1[1]; ++b) ty[static_cast<std::size_t>(b - b0[1])] = slot(b * E, NY) / kEdge;
    for (std::int32_t b = b0[2]; b <= b1[2]; ++b) tz[static_cast<std::size_t>(b - b0[2])] = slot(b * E, NZ) / kEdge;

    // Per-axis tables over the range's world blocks, shared by every block of the query: squared
    // distance to ref of the block's kEdge voxel centres on that axis, which of them are in
    // [a0, a1], and the block's nearest squared gap to ref (a block or row beyond limit2 is culled).
    struct AxisBlock {
      std::array<double, kEdge> d2{};
      double gap2 = 0.0;
      unsigned in_range = 0;
    };
    std::array<AxisBlock, kBX + 1> axis_x{};
    std::array<AxisBlock, kBY + 1> axis_y{};
    std::array<AxisBlock, kBZ + 1> axis_z{};
    const auto fill_axis = [&](std::size_t ax, auto& table) {
      const double rc = ref[static_cast<Eigen::Index>(ax)];
      for (std::int32_t b = b0[ax]; b <= b1[ax]; ++b) {
        AxisBlock& t = table[static_cast<std::size_t>(b - b0[ax])];
        const double lo_edge = static_cast<double>(b) * block_len;
        const double g = std::max({0.0, lo_edge - rc, rc - (lo_edge + block_len)});
        t.gap2 = g * g;
        for (std::int32_t i = 0; i < E; ++i) {
          const std::int32_t k = b * E + i;
          const double d = (static_cast<double>(k) + 0.5) * res - rc;
          t.d2[static_cast<std::size_t>(i)] = d * d;
          if (k >= a0[ax] && k <= a1[ax]) t.in_range |= 1U << i;
        }
      }
    };
    fill_axis(0, axis_x);
    fill_axis(1, axis_y);
    fill_axis(2, axis_z);

    // Calls f(key, d2) for every occupied voxel of the region with d2 <= limit2 (r2 for
    // the ball, +inf for the box). Blocks are found from the set bits of each row's summary (ring
    // order: storage block sx is world block b0 + (sx - tx[0]) mod kBX), and culled when their
    // nearest point is beyond limit2.
    const std::int32_t span_x = b1[0] - b0[0];  // <= kBX: the first and last may share storage
    const auto for_each_occupied = [&](double limit2, auto&& f) {
      const auto visit = [&](std::int32_t bx, std::int32_t by, std::int32_t bz, std::uint64_t mask) {
        const AxisBlock& X = axis_x[static_cast<std::size_t>(bx - b0[0])];
        const AxisBlock& Y = axis_y[static_cast<std::size_t>(by - b0[1])];
        const AxisBlock& Z = axis_z[static_cast<std::size_t>(bz - b0[2])];
        if (X.gap2 + Y.gap2 + Z.gap2 > limit2) return;
        // Bit i + 4 j + 16 k is the voxel (bx*4 + i, by*4 + j, bz*4 + k) (the slot of a key within
        // an aligned block is its offset in the block). Keys outside [a0, a1] (outside the region
        // or the window) are masked off; distance^2 is a sum of three per-axis table entries.
        if ((X.in_range & Y.in_range & Z.in_range) != 0xFU) {  // a block on the region's edge
          std::uint64_t keep = 0;
          for (unsigned bit = 0; bit < 64; ++bit) {
            if (((X.in_range >> (bit & 3U)) & (Y.in_range >> ((bit >> 2) & 3U)) & (Z.in_range >> (bit >> 4))) & 1U) {
              keep |= std::uint64_t{1} << bit;
            }
          }
          mask &= keep;
        }
        while (mask != 0) {
          const auto bit = static_cast<unsigned>(std::countr_zero(mask));
          mask &= mask - 1;
          const double d2 = X.d2[bit & 3U] + Y.d2[(bit >> 2) & 3U] + Z.d2[bit >> 4];
          if (d2 > limit2) continue;
          f(VoxelKey{bx * E + static_cast<std::int32_t>(bit & 3U), by * E + static_cast<std::int32_t>((bit >> 2) & 3U),
                     bz * E + static_cast<std::int32_t>(bit >> 4)},
            d2);
        }
      };
      for (std::int32_t bz = b0[2]; bz <= b1[2]; ++bz) {
        for (std::int32_t by = b0[1]; by <= b1[1]; ++by) {
          if (axis_y[static_cast<std::size_t>(by - b0[1])].gap2 + axis_z[static_cast<std::size_t>(bz - b0[2])].gap2 >
              limit2) {
            continue;  // the whole row is beyond the limit
          }
          const std::size_t row =
              ty[static_cast<std::size_t>(by - b0[1])] + kBY * tz[static_cast<std::size_t>(bz - b0[2])];
          for (std::size_t w = 0; w < kRowWords; ++w) {
            std::uint64_t bits = row_mask_[row * kRowWords + w];
            while (bits != 0) {
              const std::size_t sx = 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
              bits &= bits - 1;
              const auto off = static_cast<std::int32_t>((sx + kBX - tx[0]) % kBX);
              if (off > span_x) continue;
              const std::uint64_t mask = block_mask_[sx + kBX * row];
              visit(b0[0] + off, by, bz, mask);
              if (off == 0 && span_x == static_cast<std::int32_t>(kBX)) visit(b0[0] + span_x, by, bz, mask);
            }
          }
        }
      }
    };

    // Histogram of distance^2 over [0, max_d2]: the box's corners bound it for box queries.
    constexpr std::size_t kBins = 1024;
    const double max_d2 = r2 >= 0.0 ? r2 : 0.25 * (hi - lo).squaredNorm();
    const double bin_scale = max_d2 > 0.0 ? static_cast<double>(kBins) / max_d2 : 0.0;
    const auto bin_of = [&](double d2) { return std::min(kBins - 1, static_cast<std::size_t>(d2 * bin_scale)); };
    std::array<std::uint32_t, kBins> hist{};
    const double limit2 = r2 >= 0.0 ? r2 : std::numeric_limits<double>::infinity();
    for_each_occupied(limit2, [&](const VoxelKey& k, double d2) {
      ++qr.found;
      ++hist[bin_of(d2)];
      if (!out.full()) (void)out.push_back(center_of(k, res));
    });
    if (qr.found <= M) return qr;

    qr.status = MapStatus::kTruncated;
    std::size_t boundary = 0;
    std::size_t below = 0;  // voxels of the bins nearer than the boundary bin (< M)
    while (below + hist[boundary] <= M) below += hist[boundary++];
    // `out` is full (pass 1 filled it): its M slots are overwritten in place. Slots [below, M) hold the boundary bin's
    // nearest, as a max-heap once they are full.
    const std::size_t room = M - below;
    Vec3* heap = out.data() + below;
    std::size_t in_heap = 0;
    std::size_t near = 0;
    const auto farther = [&ref](const Vec3& p, const Vec3& q) {
      return (p - ref).squaredNorm() < (q - ref).squaredNorm();
    };
    // Only bins up to the boundary matter: blocks beyond its outer edge are culled.
    const double boundary_d2 = std::min(limit2, (static_cast<double>(boundary + 1) / bin_scale) * (1.0 + 1e-9));
    for_each_occupied(boundary_d2, [&](const VoxelKey& k, double d2) {
      const std::size_t b = bin_of(d2);
      const Vec3 c = center_of(k, res);
      if (b < boundary) {
        out[near++] = c;
      } else if (b == boundary && room > 0) {
        if (in_heap < room) {
          heap[in_heap++] = c;
          if (in_heap == room) std::make_heap(heap, heap + room, farther);
        } else if (d2 < (heap[0] - ref).squaredNorm()) {
          replace_top(heap, room, ref, c, d2);
        }
      }
    });
    return qr;
  }

  /// Max-heap (on distance to ref) of n points: replaces the top by c (distance^2 d2) and sifts it
  /// down; one pass instead of std::pop_heap + std::push_heap.
  static void replace_top(Vec3* h, std::size_t n, const Vec3& ref, const Vec3& c, double d2) {
    std::size_t pos = 0;
    for (;;) {
      std::size_t child = 2 * pos + 1;
      if (child >= n) break;
      double dc = (h[child] - ref).squaredNorm();
      if (child + 1 < n) {
        const double dr = (h[child + 1] - ref).squaredNorm();
        if (dr > dc) {
          ++child;
          dc = dr;
        }
      }
      if (dc <= d2) break;
      h[pos] = h[child];
      pos = child;
    }
    h[pos] = c;
  }

  LocalMapConfig config_;
  QuantizedLogOdds lo_{};
  double inv_res_ = 1.0;
  bool ok_ = false;
  bool min_key_set_ = false;
  std::array<std::int32_t, 3> min_{};
  std::size_t occupied_total_ = 0;
  /// Log-odds per voxel (1 byte: the free-beam walk is memory bound, about 40 % of the forest
  /// simulation's CPU), and the scan's bit sets (300 KB each), which a beam step that revisits a
  /// voxel reads instead of the 2.4 MB value array.
  std::array<std::int8_t, kVoxels> values_;
  std::array<std::uint64_t, (kVoxels + 63) / 64> touched_;
  std::array<std::uint64_t, (kVoxels + 63) / 64> missed_;
  // cast_free's misses in flight (prefetched, not yet applied): a ring of the last kMissLag
  // (64: measured on a 10-robot run, 16 and 256 gained less).
  static constexpr std::size_t kMissLag = 64;
  static_assert(kVoxels <= 0xFFFFFFFFu, "pending_ holds 32-bit storage indices");
  std::array<std::uint32_t, kMissLag> pending_{};
  std::size_t pending_count_ = 0;
  std::array<std::uint64_t, kBX * kBY * kBZ> block_mask_;
  std::array<std::uint64_t, kRowWords * kBY * kBZ> row_mask_;
  std::array<std::uint64_t, (kBX * kBY * kBZ + 63) / 64> changed_;  ///< see take_changed_blocks()
};

}  // namespace irbl::map
