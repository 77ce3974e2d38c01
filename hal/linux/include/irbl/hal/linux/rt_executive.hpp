#pragma once
// RtExecutive (hal::Scheduler): one periodic POSIX thread per rate group (PX4's work-queue idea, F Prime's rate
// groups). Each thread sleeps with clock_nanosleep(TIMER_ABSTIME) on absolute deadlines, runs its
// tasks in order, and records PX4-style perf counters. SCHED_FIFO priority and CPU affinity are
// applied when the process may (root or CAP_SYS_NICE / RLIMIT_RTPRIO); otherwise the group runs at
// normal priority and start() says so. Groups, tasks and counters are fixed at init.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "irbl/hal/rate_group_table.hpp"
#include "irbl/hal/scheduler.hpp"
#include "irbl/support/perf_counter.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::hal::linux_backend {

/// What start() managed to apply (each item falls back with a warning, never aborts).
struct RtSetupReport {
  bool memory_locked = false;
  int groups_fifo = 0;
  int groups_pinned = 0;
  std::string warnings;
};

class RtExecutive final : public Scheduler {
 public:
  static constexpr std::size_t kMaxGroups = 8;
  static constexpr std::size_t kMaxTasksPerGroup = 4;

  struct Group {
    RateGroupConfig cfg;
    StaticVector<ScheduledTask, kMaxTasksPerGroup> tasks;
    PerfCounter perf;
    std::atomic<std::uint32_t> consecutive_misses{0};
    std::atomic<std::uint64_t> deadline_misses{0};
    std::atomic<std::uint32_t> max_consecutive_misses{0};
    std::thread thread;
  };

  RtExecutive() = default;
  RtExecutive(const RtExecutive&) = delete;
  RtExecutive& operator=(const RtExecutive&) = delete;
  ~RtExecutive();

  int add_group(const RateGroupConfig& cfg) override { return groups_.add_group(cfg); }
  bool add_task(int group, Task& task, const char* name, std::uint32_t divider, std::int64_t budget_ns) override {
    return groups_.add_task(group, task, name, divider, budget_ns);
  }

  /// Init only: called first thing in every group thread (e.g. to mark it for allocation counting).
  void set_thread_start_hook(void (*hook)()) { thread_start_hook_ = hook; }
  /// Locks memory, spawns the group threads with a common time origin. Call once.
  RtSetupReport start();
  /// Asks every thread to finish its cycle and joins them.
  void stop();

  [[nodiscard]] std::size_t group_count() const override { return groups_.size(); }
  [[nodiscard]] const Group& group(std::size_t i) const { return groups_[i]; }
  [[nodiscard]] std::uint32_t consecutive_misses(std::size_t i) const override {
    return groups_[i].consecutive_misses.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t deadline_misses(std::size_t i) const override {
    return groups_[i].deadline_misses.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint32_t max_consecutive_misses(std::size_t i) const override {
    return groups_[i].max_consecutive_misses.load(std::memory_order_relaxed);
  }
  [[nodiscard]] const PerfCounter& group_perf(std::size_t i) const override { return groups_[i].perf; }
  [[nodiscard]] std::size_t task_count(std::size_t i) const override { return groups_[i].tasks.size(); }
  [[nodiscard]] const PerfCounter& task_perf(std::size_t i, std::size_t t) const override {
    return groups_[i].tasks[t].perf;
  }

 private:
  void thread_main(std::size_t index, std::int64_t origin_ns);

  RateGroupTable<Group, kMaxGroups> groups_;
  std::atomic<bool> running_{false};
  std::atomic<int> fifo_ok_{0};
  std::atomic<int> pinned_ok_{0};
  std::atomic<int> setup_done_{0};  ///< threads that have tried their scheduling setup
  void (*thread_start_hook_)() = nullptr;
};

}  // namespace irbl::hal::linux_backend
