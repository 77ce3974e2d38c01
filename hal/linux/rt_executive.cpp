#include "irbl/hal/linux/rt_executive.hpp"

#include "irbl/hal/deadline_accounting.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cstring>

namespace irbl::hal::linux_backend {
namespace {

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

// Touch the stack a rate group will use so its pages are resident before the first cycle
// (with mlockall(MCL_FUTURE) they then stay resident: no page fault on the RT path).
void prefault_stack() {
  constexpr std::size_t kBytes = 256 * 1024;
  unsigned char buf[kBytes];
  std::memset(buf, 0, kBytes);
  asm volatile("" : : "r"(buf) : "memory");  // keep the writes: the point is the page faults
}

}  // namespace

RtExecutive::~RtExecutive() { stop(); }

RtSetupReport RtExecutive::start() {
  RtSetupReport rep;
  if (groups_.frozen()) return rep;
  groups_.freeze();
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    rep.memory_locked = true;
  } else {
    rep.warnings += std::string("mlockall failed (") + std::strerror(errno) +
                    "): pages may fault on the RT path; run as root or raise LimitMEMLOCK\n";
  }
  running_.store(true);
  const std::int64_t origin = now_ns() + 20'000'000;  // common phase for all groups, 20 ms ahead
  for (std::size_t i = 0; i < groups_.size(); ++i) {
    groups_[i].thread = std::thread([this, i, origin] { thread_main(i, origin); });
  }
  // Wait until every thread has tried its scheduling setup (they do it before the first sleep);
  // a loaded machine may start them late, so count them rather than guess a delay (2 s cap).
  const std::int64_t until = now_ns() + 2'000'000'000;
  while (setup_done_.load() < static_cast<int>(groups_.size()) && now_ns() < until) std::this_thread::yield();
  rep.groups_fifo = fifo_ok_.load();
  rep.groups_pinned = pinned_ok_.load();
  int wanted_fifo = 0;
  for (std::size_t i = 0; i < groups_.size(); ++i) wanted_fifo += groups_[i].cfg.priority > 0;
  if (rep.groups_fifo < wanted_fifo) {
    rep.warnings += "SCHED_FIFO refused for " + std::to_string(wanted_fifo - rep.groups_fifo) +
                    " rate group(s) (not root, no CAP_SYS_NICE or RLIMIT_RTPRIO): running at normal priority\n";
  }
  return rep;
}

void RtExecutive::stop() {
  running_.store(false);
  for (std::size_t i = 0; i < groups_.size(); ++i) {
    if (groups_[i].thread.joinable()) groups_[i].thread.join();
  }
}

void RtExecutive::thread_main(std::size_t index, std::int64_t origin_ns) {
  Group& g = groups_[index];
  if (thread_start_hook_) thread_start_hook_();
  if (g.cfg.priority > 0) {
    sched_param sp{};
    sp.sched_priority = g.cfg.priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0) fifo_ok_.fetch_add(1);
  }
  if (g.cfg.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(g.cfg.cpu), &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0) pinned_ok_.fetch_add(1);
  }
  char name[16] = {};
  std::strncpy(name, g.cfg.name, sizeof(name) - 1);
  pthread_setname_np(pthread_self(), name);
  setup_done_.fetch_add(1);
  prefault_stack();

  const std::int64_t period = g.cfg.period_ns;
  std::int64_t deadline = origin_ns;
  std::uint64_t cycle = 0;
  std::uint32_t missed = 0;
  while (running_.load(std::memory_order_relaxed)) {
    const timespec ts = to_timespec(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t woke = now_ns();
    for (ScheduledTask& slot : g.tasks) {
      if (cycle % slot.divider != 0) continue;
      const std::int64_t t0 = now_ns();
      slot.task->run(woke);
      slot.perf.record(now_ns() - t0, woke - deadline, 0);
    }
    const std::int64_t end = now_ns();
    const std::int64_t exec = end - woke;
    g.perf.record(exec, woke - deadline, missed);
    const CycleAccount acc = account_cycle(deadline, end, exec, period, g.cfg.budget_ns);
    deadline = acc.next_deadline_ns;
    missed = acc.skipped;
    if (acc.miss) {
      const std::uint32_t run = g.consecutive_misses.fetch_add(1, std::memory_order_relaxed) + 1;
      if (run > g.max_consecutive_misses.load(std::memory_order_relaxed)) {
        g.max_consecutive_misses.store(run, std::memory_order_relaxed);  // this group's thread only writes it
      }
      g.deadline_misses.fetch_add(1, std::memory_order_relaxed);
    } else {
      g.consecutive_misses.store(0, std::memory_order_relaxed);
    }
    ++cycle;
  }
}

}  // namespace irbl::hal::linux_backend
