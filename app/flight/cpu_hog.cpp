#include "cpu_hog.hpp"

#include <pthread.h>
#include <sched.h>

#include <chrono>

namespace irbl::app {

bool CpuHog::set_fault(const FaultSpec& fault, bool active) {
  if (fault.kind != FaultKind::kCpuHog) return false;
  if (!active || rep_.started) return true;  // it stops by itself
  rep_.started = true;
  rep_.cpu = cpu_;
  rep_.priority = priority_;
  const auto spin = std::chrono::duration<double>(fault.duration_s);
  thread_ = std::thread([this, spin] {
    sched_param sp{};
    sp.sched_priority = priority_;
    rep_.fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(cpu_), &set);
    rep_.pinned = pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
    pthread_setname_np(pthread_self(), "cpu-hog");
    const auto t0 = std::chrono::steady_clock::now();
    rep_.start_s = std::chrono::duration<double>(t0.time_since_epoch()).count();
    volatile std::uint64_t n = 0;
    while (std::chrono::steady_clock::now() - t0 < spin) n = n + 1;  // on the CPU, no syscall to yield in
    rep_.spun_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  return true;
}

}  // namespace irbl::app
