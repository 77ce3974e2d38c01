#include "irbl/hal/sim/lockstep_executive.hpp"

#include "irbl/hal/deadline_accounting.hpp"

namespace irbl::hal::sim {

bool LockstepExecutive::inject_overrun(std::size_t group, std::int64_t from_ns, std::int64_t until_ns,
                                       std::int64_t cost_ns) {
  if (group >= groups_.size() || until_ns < from_ns || cost_ns < 0) return false;
  Group& g = groups_[group];
  g.overrun_from_ns = from_ns;
  g.overrun_until_ns = until_ns;
  g.overrun_cost_ns = cost_ns;
  return true;
}

void LockstepExecutive::run_until(std::int64_t until_ns) {
  if (!groups_.frozen()) {
    groups_.freeze();
    for (std::size_t i = 0; i < groups_.size(); ++i) groups_[i].deadline_ns = clock_.now_ns();
  }
  for (;;) {
    // The earliest due cycle; on a tie the group added first (the table's data-flow order).
    Group* next = nullptr;
    for (std::size_t i = 0; i < groups_.size(); ++i) {
      if (!next || groups_[i].deadline_ns < next->deadline_ns) next = &groups_[i];
    }
    if (!next || next->deadline_ns > until_ns) break;
    (void)clock_.advance(next->deadline_ns - clock_.now_ns());
    run_cycle(*next);
  }
  if (until_ns > clock_.now_ns()) (void)clock_.advance(until_ns - clock_.now_ns());
}

void LockstepExecutive::run_cycle(Group& g) {
  const std::int64_t woke = g.deadline_ns;  // on time: nothing else competes for simulated time
  const bool slow = g.overrun_cost_ns > 0 && woke >= g.overrun_from_ns && woke < g.overrun_until_ns;
  const std::int64_t exec = slow ? g.overrun_cost_ns : 0;
  for (ScheduledTask& slot : g.tasks) {
    if (g.cycle % slot.divider != 0) continue;
    slot.task->run(woke);
    slot.perf.record(exec, 0, 0);
  }
  g.perf.record(exec, 0, g.missed);
  const CycleAccount acc = account_cycle(g.deadline_ns, woke + exec, exec, g.cfg.period_ns, g.cfg.budget_ns);
  g.deadline_ns = acc.next_deadline_ns;
  g.missed = acc.skipped;
  if (acc.miss) {
    ++g.consecutive_misses;
    ++g.deadline_misses;
    if (g.consecutive_misses > g.max_consecutive_misses) g.max_consecutive_misses = g.consecutive_misses;
  } else {
    g.consecutive_misses = 0;
  }
  ++g.cycle;
}

}  // namespace irbl::hal::sim
