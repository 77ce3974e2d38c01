#pragma once
// PerfCounter: PX4-style per-task execution statistics in fixed memory. record() is O(1) and
// allocation-free (for the RT path); percentiles are computed from a fixed histogram when a report
// is made (off the RT path).
#include <array>
#include <cstdint>
#include <limits>

namespace irbl {

class PerfCounter {
 public:
  /// Histogram: 1 us bins below 1024 us, then 64 us bins up to ~66 ms; later values go in the last.
  static constexpr std::size_t kFineBins = 1024;
  static constexpr std::size_t kCoarseBins = 1024;
  static constexpr std::int64_t kCoarseWidthUs = 64;

  PerfCounter() = default;
  PerfCounter(const char* name, std::int64_t period_ns, std::int64_t budget_ns)
      : name_(name), period_ns_(period_ns), budget_ns_(budget_ns) {}

  /// One run: how long it executed, how late it started, and how many wake-ups it missed.
  void record(std::int64_t exec_ns, std::int64_t jitter_ns, std::uint32_t missed_wakeups) {
    ++runs_;
    last_ns_ = exec_ns;
    if (exec_ns < min_ns_) min_ns_ = exec_ns;
    if (exec_ns > max_ns_) max_ns_ = exec_ns;
    sum_ns_ += exec_ns;
    if (budget_ns_ > 0 && exec_ns > budget_ns_) ++overruns_;
    missed_ += missed_wakeups;
    const std::int64_t aj = jitter_ns < 0 ? -jitter_ns : jitter_ns;
    if (aj > max_jitter_ns_) max_jitter_ns_ = aj;
    ++hist_[bin_of(exec_ns)];
    ++wake_hist_[bin_of(aj)];
  }

  /// Exec-time percentile in ns (upper edge of the bin holding the q-quantile), 0 when empty.
  [[nodiscard]] std::int64_t percentile_ns(double q) const { return quantile(hist_, q, max_ns_); }
  /// Wake-up latency percentile (|start - deadline|, as cyclictest reports it), same bins.
  [[nodiscard]] std::int64_t wake_percentile_ns(double q) const { return quantile(wake_hist_, q, max_jitter_ns_); }

  [[nodiscard]] const char* name() const { return name_; }
  [[nodiscard]] std::int64_t period_ns() const { return period_ns_; }
  [[nodiscard]] std::int64_t budget_ns() const { return budget_ns_; }
  [[nodiscard]] std::uint64_t runs() const { return runs_; }
  [[nodiscard]] std::int64_t last_ns() const { return last_ns_; }
  [[nodiscard]] std::int64_t min_ns() const { return runs_ ? min_ns_ : 0; }
  [[nodiscard]] std::int64_t max_ns() const { return max_ns_; }
  [[nodiscard]] std::int64_t mean_ns() const { return runs_ ? sum_ns_ / static_cast<std::int64_t>(runs_) : 0; }
  [[nodiscard]] std::uint64_t overruns() const { return overruns_; }
  [[nodiscard]] std::uint64_t missed_wakeups() const { return missed_; }
  [[nodiscard]] std::int64_t max_jitter_ns() const { return max_jitter_ns_; }

 private:
  using Histogram = std::array<std::uint32_t, kFineBins + kCoarseBins>;

  [[nodiscard]] std::int64_t quantile(const Histogram& h, double q, std::int64_t max_ns) const {
    if (runs_ == 0) return 0;
    const auto target = static_cast<std::uint64_t>(q * static_cast<double>(runs_ - 1)) + 1;
    std::uint64_t acc = 0;
    for (std::size_t b = 0; b < h.size(); ++b) {
      acc += h[b];
      if (acc >= target) {
        const std::int64_t upper = bin_upper_us(b) * 1000;
        return upper < max_ns ? upper : max_ns;
      }
    }
    return max_ns;
  }

  static std::size_t bin_of(std::int64_t ns) {
    const std::int64_t us = ns <= 0 ? 0 : ns / 1000;
    if (us < static_cast<std::int64_t>(kFineBins)) return static_cast<std::size_t>(us);
    const std::int64_t coarse = (us - static_cast<std::int64_t>(kFineBins)) / kCoarseWidthUs;
    const std::int64_t last = static_cast<std::int64_t>(kCoarseBins) - 1;
    return kFineBins + static_cast<std::size_t>(coarse < last ? coarse : last);
  }
  static std::int64_t bin_upper_us(std::size_t b) {
    if (b < kFineBins) return static_cast<std::int64_t>(b) + 1;
    return static_cast<std::int64_t>(kFineBins) + (static_cast<std::int64_t>(b - kFineBins) + 1) * kCoarseWidthUs;
  }

  const char* name_ = "";
  std::int64_t period_ns_ = 0;
  std::int64_t budget_ns_ = 0;
  std::uint64_t runs_ = 0;
  std::int64_t last_ns_ = 0;
  std::int64_t min_ns_ = std::numeric_limits<std::int64_t>::max();
  std::int64_t max_ns_ = 0;
  std::int64_t sum_ns_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t missed_ = 0;
  std::int64_t max_jitter_ns_ = 0;
  Histogram hist_{};       ///< execution times
  Histogram wake_hist_{};  ///< wake-up latencies
};

}  // namespace irbl
