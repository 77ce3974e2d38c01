#pragma once
// --fault cpu-hog@T+D (real time only): a thread at SCHED_FIFO one above the highest flight group,
// pinned to the attitude group's CPU, that spins for D, so the RT executive's deadline accounting
// and the failsafe's deadline rule meet a real preemption (in lockstep, overrun-GROUP stands for
// it). SCHED_FIFO and the pinning need root, CAP_SYS_NICE or RLIMIT_RTPRIO; the report says
// whether they were granted. Switched by the FaultInjector from the main thread.
#include <atomic>
#include <cstdint>
#include <thread>

#include "fault_injector.hpp"

namespace irbl::app {

struct CpuHogReport {
  bool started = false;
  bool fifo = false;     ///< SCHED_FIFO granted
  bool pinned = false;   ///< the affinity was granted
  int cpu = -1;
  int priority = 0;
  double spun_ms = 0.0;  ///< how long it spun (measured by itself)
  double start_s = 0.0;  ///< monotonic seconds when it began spinning
};

class CpuHog final : public HostFaults {
 public:
  CpuHog(int cpu, int priority) : cpu_(cpu), priority_(priority) {}
  ~CpuHog() override { join(); }
  CpuHog(const CpuHog&) = delete;
  CpuHog& operator=(const CpuHog&) = delete;

  /// On: starts the spinning thread, once (it ends by itself after the fault's duration).
  bool set_fault(const FaultSpec& fault, bool active) override;
  void join() {
    if (thread_.joinable()) thread_.join();
  }
  /// Valid after join().
  [[nodiscard]] const CpuHogReport& report() const { return rep_; }

 private:
  int cpu_;
  int priority_;
  std::thread thread_;
  CpuHogReport rep_;
};

}  // namespace irbl::app
