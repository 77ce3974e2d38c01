#pragma once
// LockstepExecutive (hal::Scheduler) on simulated time: the rate groups' cycles run one after the
// other in time order on the caller's thread, each at its exact deadline (the SimClock is set to
// it first); cycles due at the same instant run in the order the groups were added. A run depends
// only on its inputs, so tests assert exact mode sequences and times, and a simulation runs as
// fast as the computation allows.
//
// Execution takes no simulated time, except where a test injects it (inject_overrun): a group
// then "runs" for the given time, and the deadline accounting is the RT executive's: a cycle late
// on its budget or its period is a miss, the periods it overran are skipped.
#include <array>
#include <cstdint>

#include "irbl/hal/rate_group_table.hpp"
#include "irbl/hal/scheduler.hpp"
#include "irbl/hal/sim/sim_clock.hpp"
#include "irbl/support/perf_counter.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::hal::sim {

class LockstepExecutive final : public Scheduler {
 public:
  static constexpr std::size_t kMaxGroups = 8;
  static constexpr std::size_t kMaxTasksPerGroup = 4;

  /// Groups start at the clock's time when the first run_until() is called.
  explicit LockstepExecutive(SimClock& clock) : clock_(clock) {}

  int add_group(const RateGroupConfig& cfg) override { return groups_.add_group(cfg); }
  bool add_task(int group, Task& task, const char* name, std::uint32_t divider, std::int64_t budget_ns) override {
    return groups_.add_task(group, task, name, divider, budget_ns);
  }

  /// Runs every cycle due up to and including `until_ns`; the clock ends at `until_ns`.
  void run_until(std::int64_t until_ns);

  /// From `from_ns` (inclusive) to `until_ns` (exclusive), each cycle of `group` takes `cost_ns` of
  /// simulated time (a slow task). One window per group; a later call replaces it.
  bool inject_overrun(std::size_t group, std::int64_t from_ns, std::int64_t until_ns, std::int64_t cost_ns);

  [[nodiscard]] std::size_t group_count() const override { return groups_.size(); }
  [[nodiscard]] std::uint32_t consecutive_misses(std::size_t i) const override {
    return groups_[i].consecutive_misses;
  }
  [[nodiscard]] const PerfCounter& group_perf(std::size_t i) const override { return groups_[i].perf; }
  [[nodiscard]] std::size_t task_count(std::size_t i) const override { return groups_[i].tasks.size(); }
  [[nodiscard]] const PerfCounter& task_perf(std::size_t i, std::size_t t) const override {
    return groups_[i].tasks[t].perf;
  }
  [[nodiscard]] std::uint64_t deadline_misses(std::size_t i) const override { return groups_[i].deadline_misses; }
  [[nodiscard]] std::uint32_t max_consecutive_misses(std::size_t i) const override {
    return groups_[i].max_consecutive_misses;
  }

 private:
  struct Group {
    RateGroupConfig cfg;
    StaticVector<ScheduledTask, kMaxTasksPerGroup> tasks;
    PerfCounter perf;
    std::int64_t deadline_ns = 0;
    std::uint64_t cycle = 0;
    std::uint32_t missed = 0;  ///< periods skipped before this cycle
    std::uint32_t consecutive_misses = 0;
    std::uint64_t deadline_misses = 0;
    std::uint32_t max_consecutive_misses = 0;
    std::int64_t overrun_from_ns = 0, overrun_until_ns = 0, overrun_cost_ns = 0;
  };

  void run_cycle(Group& g);

  SimClock& clock_;
  RateGroupTable<Group, kMaxGroups> groups_;
};

}  // namespace irbl::hal::sim
