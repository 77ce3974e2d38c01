#pragma once
// Fixed-bin latency histogram (no allocation): 1 us bins up to 20 ms, then one overflow bin.
// Percentiles are read from the bins (resolution 1 us), which is what a long run needs.
#include <array>
#include <cstddef>
#include <cstdint>

namespace irbl::hal {

class LatencyHistogram {
 public:
  static constexpr std::size_t kBins = 20000;  // 1 us each
  void add(std::int64_t ns) {
    const std::int64_t us = ns < 0 ? 0 : ns / 1000;
    const std::size_t b = us >= static_cast<std::int64_t>(kBins) ? kBins : static_cast<std::size_t>(us);
    ++bins_[b];
    ++count_;
    if (ns > max_ns_) max_ns_ = ns;
  }
  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] std::int64_t max_ns() const { return max_ns_; }
  /// Upper edge (ns) of the bin holding the q-quantile, q in [0, 1]; -1 when empty.
  [[nodiscard]] std::int64_t quantile_ns(double q) const {
    if (count_ == 0) return -1;
    const auto want = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b <= kBins; ++b) {
      seen += bins_[b];
      if (seen >= want) return b == kBins ? max_ns_ : static_cast<std::int64_t>(b + 1) * 1000;
    }
    return max_ns_;
  }

 private:
  std::array<std::uint32_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace irbl::hal
