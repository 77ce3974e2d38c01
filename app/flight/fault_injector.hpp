#pragma once
// FaultInjector: switches the --fault specs of a SITL flight on and off at their times, through
// the backend (sensor and bus faults), the host (the CPU hog, real time) or the lockstep executive
// (overruns, set at init). Polled by the main thread in real time, or run as a task on the
// lockstep clock; update() allocates nothing.
#include <cstdint>
#include <vector>

#include "fault_spec.hpp"
#include "flight_backend.hpp"
#include "irbl/hal/scheduler.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::app {

/// Faults of the machine rather than the world (the CPU hog): switched like the backend's.
class HostFaults {
 public:
  virtual ~HostFaults() = default;
  /// False when this host cannot inject the fault.
  virtual bool set_fault(const FaultSpec& fault, bool active) = 0;
};

class FaultInjector final : public hal::Task {
 public:
  struct Event {
    double t_s = 0.0;
    std::uint32_t fault = 0;  ///< index into faults()
    bool active = false;      ///< switched on (true) or off
    bool applied = false;     ///< false: the backend cannot inject this fault
  };
  static constexpr std::size_t kMaxEvents = 64;

  FaultInjector(FlightBackend& backend, std::vector<FaultSpec> faults, std::int64_t start_ns,
                HostFaults* host = nullptr)
      : backend_(backend), host_(host), faults_(std::move(faults)), on_(faults_.size(), false), start_ns_(start_ns) {}

  void run(std::int64_t now_ns) override { update(now_ns); }
  void update(std::int64_t now_ns) {
    const double t = 1e-9 * static_cast<double>(now_ns - start_ns_);
    for (std::size_t i = 0; i < faults_.size(); ++i) {
      const FaultSpec& f = faults_[i];
      if (f.kind == FaultKind::kOverrun) continue;  // the executive's (set at init)
      const bool want = f.active_at(t);
      if (want == on_[i]) continue;
      on_[i] = want;
      const bool ok = f.kind == FaultKind::kCpuHog ? host_ != nullptr && host_->set_fault(f, want)
                                                   : backend_.set_fault(f, want);
      if (events_.push_back(Event{t, static_cast<std::uint32_t>(i), want, ok}) != ContainerStatus::kOk) ++events_lost_;
    }
  }

  [[nodiscard]] const std::vector<FaultSpec>& faults() const { return faults_; }
  [[nodiscard]] std::int64_t start_ns() const { return start_ns_; }
  [[nodiscard]] const StaticVector<Event, kMaxEvents>& events() const { return events_; }
  [[nodiscard]] std::uint64_t events_lost() const { return events_lost_; }

 private:
  FlightBackend& backend_;
  HostFaults* host_;
  std::vector<FaultSpec> faults_;
  std::vector<bool> on_;
  std::int64_t start_ns_;
  StaticVector<Event, kMaxEvents> events_;
  std::uint64_t events_lost_ = 0;
};

}  // namespace irbl::app
