#pragma once
// The rate groups and tasks of an executive, fixed at init. Both executives keep them here and add
// to them by the same rules: a positive period, an existing group, a divider of at least 1, room
// left, nothing once the executive has started (freeze()).
#include <array>
#include <cstddef>
#include <cstdint>

#include "irbl/hal/scheduler.hpp"
#include "irbl/support/perf_counter.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::hal {

/// A task in its group: it runs on every `divider`-th cycle, measured by `perf`.
struct ScheduledTask {
  Task* task = nullptr;
  std::uint32_t divider = 1;
  PerfCounter perf;
};

/// Group: the executive's per-group state, with at least `RateGroupConfig cfg`, `PerfCounter perf`
/// and `StaticVector<ScheduledTask, N> tasks`.
template <typename Group, std::size_t kCapacity>
class RateGroupTable {
 public:
  /// The group's index, or -1 when frozen, full or the period is not positive.
  int add_group(const RateGroupConfig& cfg) {
    if (frozen_ || count_ >= kCapacity || cfg.period_ns <= 0) return -1;
    Group& g = groups_[count_];
    g.cfg = cfg;
    g.perf = PerfCounter(cfg.name, cfg.period_ns, cfg.budget_ns);
    return static_cast<int>(count_++);
  }

  bool add_task(int group, Task& task, const char* name, std::uint32_t divider, std::int64_t budget_ns) {
    if (frozen_ || group < 0 || static_cast<std::size_t>(group) >= count_ || divider == 0) return false;
    Group& g = groups_[static_cast<std::size_t>(group)];
    ScheduledTask slot;
    slot.task = &task;
    slot.divider = divider;
    slot.perf = PerfCounter(name, g.cfg.period_ns * divider, budget_ns);
    return g.tasks.push_back(slot) == ContainerStatus::kOk;
  }

  void freeze() { frozen_ = true; }
  [[nodiscard]] bool frozen() const { return frozen_; }
  [[nodiscard]] std::size_t size() const { return count_; }
  Group& operator[](std::size_t i) { return groups_[i]; }
  const Group& operator[](std::size_t i) const { return groups_[i]; }

 private:
  std::array<Group, kCapacity> groups_{};
  std::size_t count_ = 0;
  bool frozen_ = false;
};

}  // namespace irbl::hal
