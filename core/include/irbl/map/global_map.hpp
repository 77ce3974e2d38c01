#pragma once
// GlobalMap: the bounded map of the mission area used by the planner.
//
// Extent NX x NY x NZ voxels (default 0.2 m, 100 x 100 x 12 m) from a configured min corner, on the
// world-anchored lattice. Storage is a dense directory of 8^3-voxel blocks pointing into a fixed
// pool that is part of the object; a block is taken from the pool (and zeroed, 1.5 KiB) on its
// first write. Reads of a block never written are "unknown, not inflated". Construction does not
// touch the pool, so its pages are not committed until used (a simulator with 10 maps of 48 MiB
// would otherwise spend 2 s per run zeroing them); on the robot, mlockall() at the executive's start
// commits them (or commit_pool() does, at init) so that taking a block never page-faults.
//
// Each voxel stores its state (unknown / free / occupied) and an inflation count: the number of
// occupied voxels whose centre lies within inflation_radius of its centre. The planner treats a
// voxel as blocked when that count is > 0, so inflation by delta costs nothing at query time and
// is kept exact incrementally when voxels turn occupied or free again.
//
// To be conservative for a sphere robot of radius delta whose centre moves anywhere inside a free
// voxel, set inflation_radius = delta + resolution * sqrt(3) (centre-to-centre: half a diagonal
// each side); delta + resolution is the usual compromise.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>

#include "irbl/config/capacities.hpp"
#include "irbl/map/local_map.hpp"
#include "irbl/map/map_types.hpp"
#include "irbl/map/voxel_key.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::map {

struct GlobalMapConfig {
  Vec3 origin = Vec3(-50.0, -50.0, -1.0);  ///< min corner of the mapped area [m]
  double resolution = cap::kGlobalMapResolution;
  double inflation_radius = 0.5;  ///< occupied voxels block every voxel within this centre distance
};

/// Counters of one accumulate() call.
struct AccumulateStats {
  MapStatus status = MapStatus::kOk;
  std::size_t visited = 0;  ///< global voxels covered by the local window (inside the map)
  std::size_t changed = 0;  ///< of those, voxels whose state changed
};

template <std::size_t NX = cap::kGlobalMapCellsX, std::size_t NY = cap::kGlobalMapCellsY,
          std::size_t NZ = cap::kGlobalMapCellsZ, std::size_t MaxBlocks = cap::kGlobalMapMaxBlocks>
class GlobalMap {
  static constexpr std::size_t kEdge = cap::kGlobalMapBlockEdge;
  static constexpr std::size_t kBlockVoxels = kEdge * kEdge * kEdge;
  static constexpr std::size_t kBX = (NX + kEdge - 1) / kEdge;
  static constexpr std::size_t kBY = (NY + kEdge - 1) / kEdge;
  static constexpr std::size_t kBZ = (NZ + kEdge - 1) / kEdge;
  static_assert(kBX * kBY * kBZ < (1u << 31), "global map directory too large");
  static_assert(MaxBlocks > 0 && MaxBlocks < (1u << 31), "bad block pool size");

 public:
  static constexpr std::size_t kCellsX = NX;
  static constexpr std::size_t kCellsY = NY;
  static constexpr std::size_t kCellsZ = NZ;
  static constexpr std::size_t kPoolBlocks = MaxBlocks;

  explicit GlobalMap(const GlobalMapConfig& config = {}) : config_(config) {
    ok_ = std::isfinite(config.resolution) && config.resolution > 0.0 && all_finite(config.origin) &&
          std::isfinite(config.inflation_radius) && config.inflation_radius >= 0.0;
    inv_res_ = ok_ ? 1.0 / config.resolution : 1.0;
    ok_ = ok_ && key_of(config.origin + Vec3::Constant(0.5 * config.resolution), inv_res_, &min_key_);
    if (ok_) ok_ = build_offsets();
    clear();
  }
  GlobalMap(const GlobalMap&) = delete;
  GlobalMap& operator=(const GlobalMap&) = delete;

  [[nodiscard]] MapStatus status() const { return ok_ ? MapStatus::kOk : MapStatus::kBadConfig; }
  [[nodiscard]] double resolution() const { return config_.resolution; }
  [[nodiscard]] const GlobalMapConfig& config() const { return config_; }
  [[nodiscard]] VoxelKey min_key() const { return min_key_; }
  [[nodiscard]] std::size_t blocks_used() const { return used_; }
  /// Block requests refused because the pool was empty, since construction/clear().
  [[nodiscard]] std::size_t pool_refusals() const { return refusals_; }
  [[nodiscard]] std::size_t inflation_offsets() const { return offsets_.size(); }

  /// Everything unknown again; every block returns to the pool (and is zeroed when taken again).
  void clear() {
    std::fill(directory_.begin(), directory_.end(), kNoBlock);
    used_ = 0;
    refusals_ = 0;
  }

  /// Writes every page of the block pool (init only), for a process that cannot mlockall(): after it,
  /// taking a block writes only memory that is already resident.
  void commit_pool() {
    for (std::size_t i = used_; i < MaxBlocks; ++i) ::new (block_storage(i)) Block{};
  }

  [[nodiscard]] bool key_of_point(const Vec3& p, VoxelKey* k) const { return key_of(p, inv_res_, k); }
  [[nodiscard]] bool contains(const VoxelKey& k) const {
    return static_cast<std::uint32_t>(k.x - min_key_.x) < NX && static_cast<std::uint32_t>(k.y - min_key_.y) < NY &&
           static_cast<std::uint32_t>(k.z - min_key_.z) < NZ;
  }

  [[nodiscard]] VoxelState state(const VoxelKey& k) const {
    const Block* b = find(k);
    return b == nullptr ? VoxelState::kUnknown : static_cast<VoxelState>(b->state[voxel_in_block(k)]);
  }
  [[nodiscard]] bool is_occupied(const VoxelKey& k) const { return state(k) == VoxelState::kOccupied; }
  [[nodiscard]] std::uint16_t inflation_count(const VoxelKey& k) const {
    const Block* b = find(k);
    return b == nullptr ? std::uint16_t{0} : b->inflation[voxel_in_block(k)];
  }

  /// The planner's view of a voxel (hot path of A*).
  [[nodiscard]] CellClass classify(const VoxelKey& k) const {
    if (!contains(k)) return CellClass::kOutside;
    const std::int32_t bi = directory_[block_index(k)];
    if (bi == kNoBlock) return CellClass::kUnknown;
    const Block& b = block(bi);
    const std::size_t v = voxel_in_block(k);
    if (b.inflation[v] != 0) return CellClass::kBlocked;
    return b.state[v] == static_cast<std::uint8_t>(VoxelState::kFree) ? CellClass::kFree : CellClass::kUnknown;
  }
  /// Blocked or outside the map, for a point (the waypoint's free-space clamp). NaN is blocked.
  [[nodiscard]] bool blocked_at(const Vec3& p) const {
    VoxelKey k{};
    if (!key_of(p, inv_res_, &k)) return true;
    const CellClass c = classify(k);
    return c == CellClass::kOutside || c == CellClass::kBlocked;
  }

  /// Sets one voxel's state, keeping the inflation counts exact. kPoolExhausted when a block could
  /// not be taken (the voxel itself unchanged, or its inflation incomplete near the pool limit).
  [[nodiscard]] MapStatus set_state(const VoxelKey& k, VoxelState s) {
    if (!ok_) return MapStatus::kBadConfig;
    if (!contains(k)) return MapStatus::kOutsideMap;
    Block* b = find_or_take(k);
    if (b == nullptr) return MapStatus::kPoolExhausted;
    const std::size_t v = voxel_in_block(k);
    const auto old = static_cast<VoxelState>(b->state[v]);
    if (old == s) return MapStatus::kOk;
    b->state[v] = static_cast<std::uint8_t>(s);
    MapStatus st = MapStatus::kOk;
    if (old == VoxelState::kOccupied) st = inflate(k, -1);
    if (s == VoxelState::kOccupied) st = inflate(k, +1);
    return st;
  }
  [[nodiscard]] MapStatus set_state_at(const Vec3& p, VoxelState s) {
    VoxelKey k{};
    if (!key_of(p, inv_res_, &k)) return MapStatus::kBadInput;
    return set_state(k, s);
  }

  /// Folds the local map into this one. The global resolution must be an integer multiple r of the
  /// local one; each global voxel covered by the local window takes: occupied if any of its r^3
  /// children is occupied, else free if any child is free, else (all unknown) its previous state:
  /// what the local window has forgotten stays remembered here. Cost: one pass over the window.
  template <std::size_t LX, std::size_t LY, std::size_t LZ>
  [[nodiscard]] AccumulateStats accumulate(const LocalMap<LX, LY, LZ>& local) {
    AccumulateStats st;
    Fold f;
    if (!begin_fold(local, f, st)) return st;
    std::array<std::int32_t, 3> g0{};
    std::array<std::int32_t, 3> g1{};
    for (std::size_t a = 0; a < 3; ++a) {
      g0[a] = detail::floor_div(f.wmin[a], f.r);
      g1[a] = detail::floor_div(f.wmin[a] + f.wn[a] - 1, f.r);
    }
    for (std::int32_t gz = g0[2]; gz <= g1[2]; ++gz)
      for (std::int32_t gy = g0[1]; gy <= g1[1]; ++gy)
        for (std::int32_t gx = g0[0]; gx <= g1[0]; ++gx) fold_voxel(local, f, VoxelKey{gx, gy, gz}, st);
    return st;
  }

  /// The same fold, restricted to the global voxels over the local blocks whose voxels changed
  /// class since the previous call (LocalMap::take_changed_blocks, which this resets): every other
  /// global voxel of the window would fold to the state it already has. A fraction of the full
  /// sweep's cost, since a scan changes few blocks (the planner group's main cost in the
  /// simulator before). Equal to accumulate() while the window stays put (a test checks it); when
  /// the window rolls, a global voxel that straddles its trailing edge keeps the state its
  /// forgotten children gave it, where the full sweep re-judges it on the children still inside.
  template <std::size_t LX, std::size_t LY, std::size_t LZ>
  [[nodiscard]] AccumulateStats accumulate_changes(LocalMap<LX, LY, LZ>& local) {
    AccumulateStats st;
    Fold f;
    if (!begin_fold(local, f, st)) return st;
    constexpr std::size_t E = LocalMap<LX, LY, LZ>::block_edge();
    local.take_changed_blocks([&](std::size_t bx, std::size_t by, std::size_t bz) {
      // Per axis, the distinct global keys over the block's E slots (the ring may put keys from
      // both ends of the window into one storage block).
      std::array<std::array<std::int32_t, E>, 3> keys{};
      std::array<std::size_t, 3> count{};
      const std::array<std::size_t, 3> b{bx, by, bz};
      for (int a = 0; a < 3; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        for (std::size_t i = 0; i < E; ++i) {
          const std::int32_t g = detail::floor_div(local.key_of_slot(a, b[ua] * E + i), f.r);
          bool seen = false;
          for (std::size_t j = 0; j < count[ua]; ++j) seen = seen || keys[ua][j] == g;
          if (!seen) keys[ua][count[ua]++] = g;
        }
      }
      for (std::size_t iz = 0; iz < count[2]; ++iz)
        for (std::size_t iy = 0; iy < count[1]; ++iy)
          for (std::size_t ix = 0; ix < count[0]; ++ix)
            fold_voxel(local, f, VoxelKey{keys[0][ix], keys[1][iy], keys[2][iz]}, st);
    });
    return st;
  }

 private:
  static constexpr std::int32_t kNoBlock = -1;

  /// What a fold needs of the local map: resolution ratio r, window min and size.
  struct Fold {
    std::int32_t r = 1;
    std::array<std::int32_t, 3> wmin{};
    std::array<std::int32_t, 3> wn{};
    std::int8_t occupied_threshold = 0;
  };
  template <typename Local>
  bool begin_fold(const Local& local, Fold& f, AccumulateStats& st) const {
    if (!ok_ || local.status() != MapStatus::kOk) {
      st.status = MapStatus::kBadConfig;
      return false;
    }
    const double ratio_d = config_.resolution / local.resolution();
    const double ratio_r = std::round(ratio_d);
    if (!(ratio_r >= 1.0 && std::fabs(ratio_d - ratio_r) < 1e-9 * ratio_r && ratio_r <= 16.0)) {
      st.status = MapStatus::kResolutionMismatch;
      return false;
    }
    f.r = static_cast<std::int32_t>(ratio_r);
    const VoxelKey w = local.window_min();
    f.wmin = {w.x, w.y, w.z};
    for (int a = 0; a < 3; ++a) f.wn[static_cast<std::size_t>(a)] = static_cast<std::int32_t>(Local::dim(a));
    f.occupied_threshold = local.log_odds_model().occupied_threshold;
    return true;
  }
  /// Global voxel g from its children inside the local window (see accumulate()).
  template <typename Local>
  void fold_voxel(const Local& local, const Fold& f, const VoxelKey& g, AccumulateStats& st) {
    if (!contains(g)) return;
    ++st.visited;
    bool any_occ = false;
    bool any_free = false;
    const std::int32_t r = f.r;
    const std::int32_t cz0 = std::max(g.z * r, f.wmin[2]), cz1 = std::min(g.z * r + r, f.wmin[2] + f.wn[2]);
    const std::int32_t cy0 = std::max(g.y * r, f.wmin[1]), cy1 = std::min(g.y * r + r, f.wmin[1] + f.wn[1]);
    const std::int32_t cx0 = std::max(g.x * r, f.wmin[0]), cx1 = std::min(g.x * r + r, f.wmin[0] + f.wn[0]);
    for (std::int32_t z = cz0; z < cz1 && !any_occ; ++z) {
      for (std::int32_t y = cy0; y < cy1 && !any_occ; ++y) {
        for (std::int32_t x = cx0; x < cx1; ++x) {
          const std::int8_t v = local.value_at_index(local.index_of(VoxelKey{x, y, z}));
          if (v == kUnknownLogOdds) continue;
          if (v > f.occupied_threshold) {
            any_occ = true;
            break;
          }
          any_free = true;
        }
      }
    }
    if (!any_occ && !any_free) return;
    const VoxelState ns = any_occ ? VoxelState::kOccupied : VoxelState::kFree;
    if (state(g) == ns) return;
    ++st.changed;
    const MapStatus s = set_state(g, ns);
    if (s != MapStatus::kOk) st.status = s;
  }
  struct Block {
    std::array<std::uint8_t, kBlockVoxels> state{};
    std::array<std::uint16_t, kBlockVoxels> inflation{};  // 16-bit: up to kMaxInflationOffsets contributors
  };
  struct Offset {
    std::int32_t dx, dy, dz;
  };

  bool build_offsets() {
    const double rv = config_.inflation_radius * inv_res_;
    const auto n = static_cast<std::int32_t>(std::floor(rv));
    if (n > 8) return false;
    static_assert(cap::kMaxInflationOffsets <= 65535, "the inflation count is 16-bit");
    for (std::int32_t dz = -n; dz <= n; ++dz)
      for (std::int32_t dy = -n; dy <= n; ++dy)
        for (std::int32_t dx = -n; dx <= n; ++dx) {
          const auto d2 = static_cast<double>(dx * dx + dy * dy + dz * dz);
          if (d2 > rv * rv + 1e-9) continue;
          if (offsets_.push_back(Offset{dx, dy, dz}) != ContainerStatus::kOk) return false;
        }
    return true;
  }

  [[nodiscard]] std::size_t block_index(const VoxelKey& k) const {
    const auto lx = static_cast<std::size_t>(k.x - min_key_.x) / kEdge;
    const auto ly = static_cast<std::size_t>(k.y - min_key_.y) / kEdge;
    const auto lz = static_cast<std::size_t>(k.z - min_key_.z) / kEdge;
    return lx + kBX * (ly + kBY * lz);
  }
  [[nodiscard]] std::size_t voxel_in_block(const VoxelKey& k) const {
    const auto lx = static_cast<std::size_t>(k.x - min_key_.x) % kEdge;
    const auto ly = static_cast<std::size_t>(k.y - min_key_.y) % kEdge;
    const auto lz = static_cast<std::size_t>(k.z - min_key_.z) % kEdge;
    return lx + kEdge * (ly + kEdge * lz);
  }
  [[nodiscard]] const Block* find(const VoxelKey& k) const {
    if (!contains(k)) return nullptr;
    const std::int32_t bi = directory_[block_index(k)];
    return bi == kNoBlock ? nullptr : &block(bi);
  }
  Block* find_or_take(const VoxelKey& k) {
    std::int32_t& bi = directory_[block_index(k)];
    if (bi == kNoBlock) {
      if (used_ == MaxBlocks) {
        ++refusals_;
        return nullptr;
      }
      bi = static_cast<std::int32_t>(used_);
      return ::new (block_storage(used_++)) Block{};  // zeroed on take
    }
    return &block(bi);
  }
  // Blocks [0, used_) of the pool hold live Block objects (placement-new on take).
  [[nodiscard]] void* block_storage(std::size_t i) { return pool_bytes_.data() + i * sizeof(Block); }
  [[nodiscard]] const Block& block(std::int32_t bi) const {
    return *std::launder(
        reinterpret_cast<const Block*>(pool_bytes_.data() + static_cast<std::size_t>(bi) * sizeof(Block)));
  }
  [[nodiscard]] Block& block(std::int32_t bi) { return const_cast<Block&>(std::as_const(*this).block(bi)); }

  MapStatus inflate(const VoxelKey& k, int sign) {
    MapStatus st = MapStatus::kOk;
    for (const Offset& o : offsets_) {
      const VoxelKey n{k.x + o.dx, k.y + o.dy, k.z + o.dz};
      if (!contains(n)) continue;
      if (sign > 0) {
        Block* b = find_or_take(n);
        if (b == nullptr) {
          st = MapStatus::kPoolExhausted;
          continue;
        }
        ++b->inflation[voxel_in_block(n)];
      } else {
        Block* b = const_cast<Block*>(find(n));
        if (b == nullptr) continue;
        std::uint16_t& c = b->inflation[voxel_in_block(n)];
        if (c > 0) --c;
      }
    }
    return st;
  }

  GlobalMapConfig config_;
  double inv_res_ = 1.0;
  bool ok_ = false;
  VoxelKey min_key_{};
  StaticVector<Offset, cap::kMaxInflationOffsets> offsets_;
  std::size_t used_ = 0;
  std::size_t refusals_ = 0;
  std::array<std::int32_t, kBX * kBY * kBZ> directory_;
  // Raw storage, deliberately left uninitialised (see the header comment); Block is trivially
  // destructible, so nothing has to run when the map goes.
  static_assert(std::is_trivially_destructible_v<Block>);
  alignas(Block) std::array<std::byte, MaxBlocks * sizeof(Block)> pool_bytes_;
};

}  // namespace irbl::map
