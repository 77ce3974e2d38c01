#pragma once
// AStarPlanner: 3D 26-connected A* on the global map, fixed memory.
//
// Moves go to the 26 neighbours; a move costs its length (res, res*sqrt2, res*sqrt3) times
// unknown_cost_factor when the target voxel is unknown (unknown space is traversable but costed),
// and blocked voxels (occupied or inflated, map.classify() == kBlocked) and voxels outside the map
// are never entered. The start voxel is exempt (a robot may start inside an inflated zone). The
// heuristic is the 3D octile distance (the exact free-space cost on the lattice), consistent for
// heuristic_weight = 1 and cost factors >= 1, so with weight 1 the returned cost is optimal (with
// weight w > 1, at most w times optimal); ties of f go to the larger g (straight runs in open space
// expand few nodes).
//
// Memory: a node pool of MaxNodes entries, an indexed binary heap over them and an open-addressing
// table key -> node with generation stamps (no clearing between plans). Everything is a member:
// create the planner once at init (about 120 bytes per node: 24 MB at the default 200,000).
//
// When the expansion budget or the node pool runs out, the result is kBudgetExhausted with the best
// partial path: to the expanded node nearest to the goal by the heuristic.
//
// The output path is the exact start, the chain of voxel centres, and the exact goal when reached;
// with `shorten`, greedy line-of-sight shortening keeps only the vertices needed so that every
// segment crosses no blocked or outside voxel (checked by DDA on the map).
//
// Map requirements: resolution(), key_of_point(const Vec3&, VoxelKey*), classify(const VoxelKey&).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <numbers>

#include "irbl/config/capacities.hpp"
#include "irbl/map/dda.hpp"
#include "irbl/map/map_types.hpp"
#include "irbl/map/voxel_key.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::map {

struct PlannerConfig {
  double unknown_cost_factor = 1.5;  ///< >= 1: cost multiplier for moves into unknown voxels
  std::size_t max_expansions = cap::kMaxPlannerNodes;  ///< nodes popped before kBudgetExhausted
  /// Weighted A*: cost <= weight x optimal. 1.0 is exact A* (optimal); the default 1.2 meets the
  /// 10 ms replan budget on a 40 x 40 x 8 m forest at 0.2 m (~40x fewer expansions, see bench_map).
  double heuristic_weight = 1.2;
  bool shorten = true;               ///< line-of-sight shortening of the output path
  /// >= 1: a move that descends one voxel costs (descent_cost_factor - 1) voxels on top of its
  /// length, so a straight drop costs descent_cost_factor per metre (ascent_cost_factor likewise
  /// for climbing). A robot whose sensor sees down only to elevation -e (upright MID-360: e = 7 deg)
  /// can descend by dz only over dz / tan(e) of horizontal flight (its cell keeps W inside the
  /// band), so 1 / tan(e) prices a descent at about the horizontal run it needs. Costs stay >= the
  /// move length, and the heuristic adds only the climb or descent to the goal's height that every
  /// path pays, so it stays consistent (exact A* is still optimal). 1: off.
  double descent_cost_factor = 1.0;
  double ascent_cost_factor = 1.0;
};

enum class PlanStatus : std::uint8_t {
  kOk = 0,
  kBadInput,         ///< NaN/inf start or goal, bad config: empty path
  kStartOutsideMap,  ///< empty path
  kGoalOutsideMap,   ///< empty path
  kGoalBlocked,      ///< goal voxel blocked: best partial path toward it
  kNoPath,           ///< goal unreachable (search complete): best partial path toward it
  kBudgetExhausted,  ///< expansion budget or node pool used up: best partial path
  kPathTruncated,    ///< goal reached but the path had more vertices than the output holds
};

constexpr const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kBadInput: return "bad_input";
    case PlanStatus::kStartOutsideMap: return "start_outside_map";
    case PlanStatus::kGoalOutsideMap: return "goal_outside_map";
    case PlanStatus::kGoalBlocked: return "goal_blocked";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kBudgetExhausted: return "budget_exhausted";
    case PlanStatus::kPathTruncated: return "path_truncated";
  }
  return "unknown";
}

struct PlanResult {
  PlanStatus status = PlanStatus::kBadInput;
  bool reached_goal = false;
  double cost = 0.0;             ///< A* cost g of the voxel chain (before shortening)
  std::size_t expansions = 0;    ///< nodes popped
  std::size_t chain_voxels = 0;  ///< voxels of the unshortened chain (start and end included)
};

/// 3D octile distance in voxel units: the free-lattice cost with 26-connectivity.
[[nodiscard]] inline double octile_distance(std::int32_t dx, std::int32_t dy, std::int32_t dz) {
  std::array<double, 3> d{std::fabs(static_cast<double>(dx)), std::fabs(static_cast<double>(dy)),
                          std::fabs(static_cast<double>(dz))};
  std::sort(d.begin(), d.end());  // d[0] <= d[1] <= d[2]
  return std::numbers::sqrt3 * d[0] + std::numbers::sqrt2 * (d[1] - d[0]) + (d[2] - d[1]);
}

/// True when every voxel the segment a-b crosses is inside the map and not blocked. With
/// `exempt_first`, the voxel of `a` may be blocked (a start inside an inflated zone).
template <typename Map>
[[nodiscard]] bool segment_free(const Map& map, const Vec3& a, const Vec3& b, bool exempt_first) {
  bool free = true;
  bool first = true;
  const bool ok = cast_ray(a, b, map.resolution(), [&](const VoxelKey& k) {
    const CellClass c = map.classify(k);
    const bool bad = c == CellClass::kOutside || c == CellClass::kBlocked;
    if (bad && !(first && exempt_first)) {
      free = false;
      return false;
    }
    first = false;
    return true;
  });
  return ok && free;
}

/// segment_free for a robot that may be inside an inflated zone: blocked voxels at the start of the
/// segment are exempt while their centre is within `exempt_length` of `a` (the way out of the zone);
/// any blocked voxel after the first free one, or farther than that, blocks. With exempt_length no
/// more than the inflation radius, a segment that runs into the occupied voxel itself is never
/// exempt: from inside the zone the occupied voxel's far side is more than a radius away.
template <typename Map>
[[nodiscard]] bool segment_free_leaving(const Map& map, const Vec3& a, const Vec3& b, double exempt_length) {
  bool free = true;
  bool leading = true;
  const double res = map.resolution();
  const bool ok = cast_ray(a, b, res, [&](const VoxelKey& k) {
    const CellClass c = map.classify(k);
    if (c == CellClass::kOutside) {
      free = false;
      return false;
    }
    if (c != CellClass::kBlocked) {
      leading = false;
      return true;
    }
    if (leading && (center_of(k, res) - a).norm() <= exempt_length) return true;
    free = false;
    return false;
  });
  return ok && free;
}

template <std::size_t MaxNodes = cap::kMaxPlannerNodes>
class AStarPlanner {
  static_assert(MaxNodes >= 2 && MaxNodes < (1u << 30), "bad node pool size");

 public:
  static constexpr std::size_t kMaxNodes = MaxNodes;

  /// The search table (16 MiB at the default pool) is not written here: a 4 KiB chunk of it is
  /// initialised when a search first probes into it, so a planner that explores little never
  /// touches most of it (the simulator builds ten per run). commit_table() writes it all at init.
  AStarPlanner() {
    std::size_t i = 0;
    for (std::int32_t dz = -1; dz <= 1; ++dz)
      for (std::int32_t dy = -1; dy <= 1; ++dy)
        for (std::int32_t dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int axes = (dx != 0) + (dy != 0) + (dz != 0);
          moves_[i] = Move{dx, dy, dz, std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)), axes > 1};
          ++i;
        }
  }
  AStarPlanner(const AStarPlanner&) = delete;
  AStarPlanner& operator=(const AStarPlanner&) = delete;

  /// Initialises every chunk of the search table (init only), for a process that must not take a
  /// first-touch page fault in its rate groups: searches then write only resident memory.
  void commit_table() {
    for (std::size_t c = 0; c < kChunks; ++c) ensure_chunk(c * kChunk);
  }
  /// Chunks of the search table initialised so far (of table_chunks()).
  [[nodiscard]] std::size_t chunks_ready() const {
    std::size_t n = 0;
    for (const std::uint64_t w : chunk_ready_) n += static_cast<std::size_t>(std::popcount(w));
    return n;
  }
  [[nodiscard]] static constexpr std::size_t table_chunks() { return kChunks; }

  /// Plans from `start` to `goal` on `map`; writes the path (see header comment) into `path`.
  template <typename Map, std::size_t P>
  [[nodiscard]] PlanResult plan(const Vec3& start, const Vec3& goal, const Map& map, const PlannerConfig& cfg,
                                StaticVector<Vec3, P>& path) {
    path.clear();
    PlanResult res;
    if (!all_finite(start) || !all_finite(goal) || !(cfg.unknown_cost_factor >= 1.0) ||
        !(cfg.heuristic_weight >= 1.0) || !std::isfinite(cfg.unknown_cost_factor) ||
        !std::isfinite(cfg.heuristic_weight) || !(cfg.descent_cost_factor >= 1.0) ||
        !std::isfinite(cfg.descent_cost_factor) || !(cfg.ascent_cost_factor >= 1.0) ||
        !std::isfinite(cfg.ascent_cost_factor)) {
      return res;
    }
    VoxelKey ks{};
    VoxelKey kg{};
    if (!map.key_of_point(start, &ks) || !map.key_of_point(goal, &kg)) return res;
    if (map.classify(ks) == CellClass::kOutside) {
      res.status = PlanStatus::kStartOutsideMap;
      return res;
    }
    if (map.classify(kg) == CellClass::kOutside) {
      res.status = PlanStatus::kGoalOutsideMap;
      return res;
    }
    const bool goal_blocked = map.classify(kg) == CellClass::kBlocked && !(kg == ks);
    const double step = map.resolution();
    const double hw = cfg.heuristic_weight * step;
    const double unknown_factor = cfg.unknown_cost_factor;
    const double descent_extra = cfg.descent_cost_factor - 1.0;  // per voxel of descent (|dz| = 1)
    const double ascent_extra = cfg.ascent_cost_factor - 1.0;
    // Octile distance plus the vertical prices no path can avoid (the goal lies dz voxels above or
    // below): still a lower bound and consistent, since every voxel of climb or descent pays its
    // price once. Without that term a priced replan that must descend 1.6 m across the bench_map
    // forest expanded 19k nodes (15 ms) instead of 0.8k.
    const auto h_of = [&](const VoxelKey& k) {
      const int dz = kg.z - k.z;  // > 0: the goal is above k
      const double vertical = dz < 0 ? descent_extra * -dz : ascent_extra * dz;
      return hw * (octile_distance(kg.x - k.x, kg.y - k.y, kg.z - k.z) + vertical);
    };

    begin_search();
    bool pool_full = false;
    bool hit = false;
    const std::int32_t s0 = add_node(probe(ks, &hit), ks, 0.0, -1);
    heap_push(s0, h_of(ks), 0.0);
    std::int32_t best = s0;
    double best_h = h_of(ks);
    double best_g = 0.0;
    std::int32_t found = -1;
    const std::size_t budget = std::min(cfg.max_expansions, MaxNodes);
    while (heap_size_ > 0) {
      if (res.expansions >= budget) break;
      const std::int32_t u = heap_pop();
      const Node& nu = nodes_[static_cast<std::size_t>(u)];
      Entry& eu = entry(nu.slot);
      eu.closed = true;
      ++res.expansions;
      const VoxelKey ku = nu.key;
      const double gu = eu.g;
      const double hu = h_of(ku);
      if (hu < best_h || (hu == best_h && gu < best_g)) {
        best = u;
        best_h = hu;
        best_g = gu;
      }
      if (ku == kg) {
        found = u;
        break;
      }
      for (const Move& m : moves_) {
        const VoxelKey kv{ku.x + m.dx, ku.y + m.dy, ku.z + m.dz};
        const CellClass c = map.classify(kv);
        if (c == CellClass::kOutside || c == CellClass::kBlocked) continue;
        // No corner cutting: every voxel of the box a diagonal move spans must be enterable, so the
        // DDA of the path segment it becomes (Replanner::path_blocked) finds it free. Without this a
        // fresh path read as blocked at once and was replanned at every check (measured: most
        // "blocked" replans in the clutter were 0.28/0.35 m diagonal steps).
        if (m.diagonal && !box_enterable(map, ku, m)) continue;
        const double vertical = m.dz < 0 ? descent_extra : (m.dz > 0 ? ascent_extra : 0.0);
        const double g = gu + (m.len + vertical) * step * (c == CellClass::kUnknown ? unknown_factor : 1.0);
        const std::size_t slot = probe(kv, &hit);
        if (!hit) {
          if (node_count_ == MaxNodes) {
            pool_full = true;
            continue;
          }
          const std::int32_t v = add_node(slot, kv, g, u);
          heap_push(v, g + h_of(kv), g);
          continue;
        }
        Entry& ev = entry(slot);
        if (ev.closed || g >= ev.g) continue;
        ev.g = g;
        nodes_[static_cast<std::size_t>(ev.node)].parent = u;
        heap_decrease(ev.node, g + h_of(kv), g);
      }
    }

    const std::int32_t end = found >= 0 ? found : best;
    res.reached_goal = found >= 0;
    res.cost = entry(nodes_[static_cast<std::size_t>(end)].slot).g;
    if (res.reached_goal) {
      res.status = PlanStatus::kOk;
    } else if (goal_blocked) {
      res.status = PlanStatus::kGoalBlocked;
    } else if (heap_size_ == 0 && !pool_full) {
      res.status = PlanStatus::kNoPath;
    } else {
      res.status = PlanStatus::kBudgetExhausted;
    }
    // Chain start..end into the (now unused) heap array.
    std::size_t n = 0;
    for (std::int32_t v = end; v >= 0; v = nodes_[static_cast<std::size_t>(v)].parent) heap_[n++].node = v;
    std::reverse(heap_.begin(), heap_.begin() + static_cast<std::ptrdiff_t>(n));
    res.chain_voxels = n;
    const bool complete = emit_path(map, start, res.reached_goal ? &goal : nullptr, n, cfg.shorten, path);
    if (!complete && res.status == PlanStatus::kOk) res.status = PlanStatus::kPathTruncated;
    return res;
  }

 private:
  struct Node {
    VoxelKey key;
    std::int32_t parent;
    std::uint32_t heap_pos;
    std::uint32_t slot;  ///< its table entry (g and closed live there)
  };
  // Search state per visited voxel, keyed by voxel: a probe touches one cache line, and the hot
  // "closed or no better" test never reads the node pool.
  struct Entry {
    double g = 0.0;
    VoxelKey key{};
    std::uint32_t generation = 0;
    std::int32_t node = -1;
    bool closed = false;
  };
  struct Move {
    std::int32_t dx, dy, dz;
    double len;
    bool diagonal;  ///< more than one axis changes (checked against corner cutting)
  };
  /// The voxels k + (a dx, b dy, c dz), a, b, c in {0, 1}, other than k and the target (classified
  /// by the caller), are neither blocked nor outside.
  template <typename Map>
  static bool box_enterable(const Map& map, const VoxelKey& k, const Move& m) {
    for (std::int32_t a = 0; a <= (m.dx != 0 ? 1 : 0); ++a)
      for (std::int32_t b = 0; b <= (m.dy != 0 ? 1 : 0); ++b)
        for (std::int32_t c = 0; c <= (m.dz != 0 ? 1 : 0); ++c) {
          const VoxelKey q{k.x + a * m.dx, k.y + b * m.dy, k.z + c * m.dz};
          if (q == k || (a * m.dx == m.dx && b * m.dy == m.dy && c * m.dz == m.dz)) continue;
          const CellClass cl = map.classify(q);
          if (cl == CellClass::kOutside || cl == CellClass::kBlocked) return false;
        }
    return true;
  }
  static constexpr std::size_t table_size() {
    std::size_t n = 1;
    while (n < 2 * MaxNodes) n <<= 1;
    return n;
  }
  static constexpr std::size_t kTable = table_size();
  // Lazily initialised chunks of the table: 128 entries (4 KiB, a page) each.
  static constexpr std::size_t kChunk = 128;
  static_assert(kTable % kChunk == 0, "the table is a whole number of chunks");
  static constexpr std::size_t kChunks = kTable / kChunk;
  /// Entry i, whose chunk is initialised (ensure_chunk or a probe that reached it).
  [[nodiscard]] Entry& entry(std::size_t i) {
    return *std::launder(reinterpret_cast<Entry*>(table_bytes_.data() + i * sizeof(Entry)));
  }
  [[nodiscard]] bool chunk_is_ready(std::size_t c) const { return ((chunk_ready_[c / 64] >> (c % 64)) & 1u) != 0; }
  /// Writes chunk c's entries fresh (generation 0: stale for every search).
  void init_chunk(std::size_t c) {
    std::byte* first = table_bytes_.data() + c * kChunk * sizeof(Entry);
    for (std::size_t j = 0; j < kChunk; ++j) ::new (static_cast<void*>(first + j * sizeof(Entry))) Entry{};
  }
  /// Initialises the chunk holding entry i, once.
  void ensure_chunk(std::size_t i) {
    const std::size_t c = i / kChunk;
    if (chunk_is_ready(c)) return;
    init_chunk(c);
    chunk_ready_[c / 64] |= std::uint64_t{1} << (c % 64);
  }

  void begin_search() {
    node_count_ = 0;
    heap_size_ = 0;
    if (++generation_ == 0) {  // wrapped: stale stamps could alias, wipe once every 2^32 plans
      for (std::size_t c = 0; c < kChunks; ++c) {
        if (chunk_is_ready(c)) init_chunk(c);  // the others are written fresh on their first probe
      }
      generation_ = 1;
    }
  }
  // Locality-preserving: the 4x4x4 voxel brick picks a 64-slot group at random, the voxel its slot
  // in the group, so the 26 neighbours of a node are mostly probed within a few KB of each other.
  static std::size_t hash(const VoxelKey& k) {
    const auto bx = static_cast<std::uint32_t>(k.x) >> 2, by = static_cast<std::uint32_t>(k.y) >> 2,
               bz = static_cast<std::uint32_t>(k.z) >> 2;
    std::uint64_t h = bx * 0x9E3779B97F4A7C15ull;
    h ^= by * 0xC2B2AE3D27D4EB4Full;
    h ^= bz * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    const auto in_brick = (static_cast<std::uint32_t>(k.x) & 3u) | ((static_cast<std::uint32_t>(k.y) & 3u) << 2) |
                          ((static_cast<std::uint32_t>(k.z) & 3u) << 4);
    return (static_cast<std::size_t>(h << 6) | in_brick) & (kTable - 1);
  }
  /// Slot of key k: where it is (*hit = true) or the free slot where it goes.
  std::size_t probe(const VoxelKey& k, bool* hit) {
    for (std::size_t i = hash(k);; i = (i + 1) & (kTable - 1)) {
      ensure_chunk(i);
      const Entry& e = entry(i);
      if (e.generation != generation_) {
        *hit = false;
        return i;
      }
      if (e.key == k) {
        *hit = true;
        return i;
      }
    }
  }
  std::int32_t add_node(std::size_t slot, const VoxelKey& k, double g, std::int32_t parent) {
    const auto id = static_cast<std::int32_t>(node_count_);
    nodes_[node_count_++] = Node{k, parent, 0, static_cast<std::uint32_t>(slot)};
    entry(slot) = Entry{g, k, generation_, id, false};
    return id;
  }

  // ---- indexed binary min-heap on f = g + h, ties to larger g ----
  // f and g live in the heap entries so comparisons never touch the node pool.
  struct HeapEntry {
    double f;
    double g;
    std::int32_t node;
  };
  static bool before(const HeapEntry& a, const HeapEntry& b) { return a.f < b.f || (a.f == b.f && a.g > b.g); }
  void place(std::size_t pos, const HeapEntry& e) {
    heap_[pos] = e;
    nodes_[static_cast<std::size_t>(e.node)].heap_pos = static_cast<std::uint32_t>(pos);
  }
  void sift_up(std::size_t pos) {
    const HeapEntry e = heap_[pos];
    while (pos > 0) {
      const std::size_t parent = (pos - 1) / 2;
      if (!before(e, heap_[parent])) break;
      place(pos, heap_[parent]);
      pos = parent;
    }
    place(pos, e);
  }
  void sift_down(std::size_t pos) {
    const HeapEntry e = heap_[pos];
    for (;;) {
      std::size_t c = 2 * pos + 1;
      if (c >= heap_size_) break;
      if (c + 1 < heap_size_ && before(heap_[c + 1], heap_[c])) ++c;
      if (!before(heap_[c], e)) break;
      place(pos, heap_[c]);
      pos = c;
    }
    place(pos, e);
  }
  void heap_push(std::int32_t v, double f, double g) {
    heap_[heap_size_] = HeapEntry{f, g, v};
    sift_up(heap_size_++);
  }
  std::int32_t heap_pop() {
    const std::int32_t top = heap_[0].node;
    --heap_size_;
    if (heap_size_ > 0) {
      heap_[0] = heap_[heap_size_];
      sift_down(0);
    }
    return top;
  }
  void heap_decrease(std::int32_t v, double f, double g) {
    const std::size_t pos = nodes_[static_cast<std::size_t>(v)].heap_pos;
    heap_[pos].f = f;
    heap_[pos].g = g;
    sift_up(pos);
  }

  /// Writes start, chain centres (shortened or not) and the goal. False if `path` overflowed.
  template <typename Map, std::size_t P>
  bool emit_path(const Map& map, const Vec3& start, const Vec3* goal, std::size_t n, bool shorten,
                 StaticVector<Vec3, P>& path) const {
    const double res = map.resolution();
    const auto centre = [&](std::size_t i) { return center_of(nodes_[static_cast<std::size_t>(heap_[i].node)].key, res); };
    if (path.push_back(start) != ContainerStatus::kOk) return false;
    if (!shorten) {
      for (std::size_t i = 1; i < n; ++i)
        if (path.push_back(centre(i)) != ContainerStatus::kOk) return false;
      if (goal != nullptr && path.push_back(*goal) != ContainerStatus::kOk) return false;
      return true;
    }
    // Greedy string pulling: from the anchor, keep extending to the farthest chain vertex in sight.
    Vec3 anchor = start;
    bool anchor_is_start = true;
    std::size_t i = 0;
    while (i + 1 < n) {
      std::size_t j = i + 1;
      while (j + 1 < n && segment_free(map, anchor, centre(j + 1), anchor_is_start)) ++j;
      anchor = centre(j);
      anchor_is_start = false;
      if (path.push_back(anchor) != ContainerStatus::kOk) return false;
      i = j;
    }
    if (goal != nullptr && path.push_back(*goal) != ContainerStatus::kOk) return false;
    return true;
  }

  std::array<Move, 26> moves_{};
  std::uint32_t generation_ = 0;
  std::size_t node_count_ = 0;
  std::size_t heap_size_ = 0;
  std::array<Node, MaxNodes> nodes_;
  std::array<HeapEntry, MaxNodes> heap_;
  // The search table as raw storage: chunks hold live Entry objects once ensure_chunk() ran.
  alignas(Entry) std::array<std::byte, kTable * sizeof(Entry)> table_bytes_;
  std::array<std::uint64_t, (kChunks + 63) / 64> chunk_ready_{};
};

}  // namespace irbl::map
