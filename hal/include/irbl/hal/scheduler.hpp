#pragma once
// Scheduler: rate groups of periodic tasks, the part of the HAL that says when code runs. Two
// implementations run the same tasks: the POSIX RT executive (hal/linux: one SCHED_FIFO thread per
// group on absolute deadlines) and the lockstep executive (hal/sim: simulated time, one thread,
// deterministic). Groups and tasks are fixed at init.
#include <cstddef>
#include <cstdint>

#include "irbl/support/perf_counter.hpp"

namespace irbl::hal {

/// Work done by a rate group every `divider`-th cycle. run() must not block, allocate or throw.
class Task {
 public:
  virtual ~Task() = default;
  virtual void run(std::int64_t now_ns) = 0;
};

struct RateGroupConfig {
  const char* name = "";
  std::int64_t period_ns = 0;
  std::int64_t budget_ns = 0;  ///< execution-time budget of the whole group per cycle
  int priority = 0;            ///< SCHED_FIFO priority (1..99); 0 = normal scheduling
  int cpu = -1;                ///< CPU to pin to; -1 = any
};

class Scheduler {
 public:
  virtual ~Scheduler() = default;
  /// Init only. Returns the group index, or -1 when full or the config is invalid.
  virtual int add_group(const RateGroupConfig& cfg) = 0;
  /// Init only. The task runs every `divider`-th cycle of the group, measured against `budget_ns`.
  virtual bool add_task(int group, Task& task, const char* name, std::uint32_t divider, std::int64_t budget_ns) = 0;

  [[nodiscard]] virtual std::size_t group_count() const = 0;
  /// Cycles in a row that overran the group's budget or period (0 after a good cycle).
  [[nodiscard]] virtual std::uint32_t consecutive_misses(std::size_t group) const = 0;
  /// Missed deadlines of the group so far, and the longest run of them in a row.
  [[nodiscard]] virtual std::uint64_t deadline_misses(std::size_t group) const = 0;
  [[nodiscard]] virtual std::uint32_t max_consecutive_misses(std::size_t group) const = 0;
  /// Perf counters (read after the run: not synchronised with the group threads).
  [[nodiscard]] virtual const PerfCounter& group_perf(std::size_t group) const = 0;
  [[nodiscard]] virtual std::size_t task_count(std::size_t group) const = 0;
  [[nodiscard]] virtual const PerfCounter& task_perf(std::size_t group, std::size_t task) const = 0;
};

}  // namespace irbl::hal
