#pragma once
// The deadline rule both executives apply after a rate-group cycle (hal::Scheduler): a cycle is
// a miss when it ran longer than the group's budget or past its next deadline; an overrun skips to
// the first period boundary at or after the cycle's end, rather than running late bursts.
#include <cstdint>

namespace irbl::hal {

struct CycleAccount {
  std::int64_t next_deadline_ns = 0;
  std::uint32_t skipped = 0;  ///< whole periods skipped
  bool miss = false;
};

inline CycleAccount account_cycle(std::int64_t deadline_ns, std::int64_t end_ns, std::int64_t exec_ns,
                                  std::int64_t period_ns, std::int64_t budget_ns) {
  CycleAccount a;
  a.next_deadline_ns = deadline_ns + period_ns;
  if (end_ns > a.next_deadline_ns) {
    a.skipped = static_cast<std::uint32_t>((end_ns - a.next_deadline_ns + period_ns - 1) / period_ns);
    a.next_deadline_ns += static_cast<std::int64_t>(a.skipped) * period_ns;
  }
  a.miss = (budget_ns > 0 && exec_ns > budget_ns) || a.skipped > 0;
  return a;
}

}  // namespace irbl::hal
