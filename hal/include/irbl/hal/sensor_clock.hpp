#pragma once
// SensorClock: a sensor's clock mapped onto the HAL's, host = sensor + offset, and the steps of the
// sensor clock (a PTP or GPS time source re-syncing, a sensor reboot) detected and re-anchored
// instead of read as late or early data for ever.
//
// Each sample comes with its stamp and its arrival on the HAL clock. Its residual, arrival - (stamp
// + offset), is the latency: normal inside [-max_early, max_late]. A sample outside is suspect (the
// caller drops it, counted). `confirm` suspect samples in a row whose residuals agree within
// `agree_ns` are a step: the offset moves by it, keeping the latency seen before it, so the stamps
// continue on the HAL clock; the step is counted and its size kept. A lone late or corrupt stamp
// stays suspect and moves nothing. Pure, deterministic, no allocation; stamps are any int64 (off
// the wire): residuals that would overflow are suspect and never agree.
#include <cstdint>
#include <limits>

namespace irbl::hal {

struct SensorClockLimits {
  std::int64_t max_late_ns = 100'000'000;  ///< latency above this is suspect
  std::int64_t max_early_ns = 5'000'000;   ///< a stamp may lead its arrival by this (clock noise)
  std::int64_t agree_ns = 10'000'000;      ///< suspect residuals this close are one step
  std::uint32_t confirm = 3;               ///< suspect samples in a row that make a step
};

enum class SensorTime : std::uint8_t {
  kOk = 0,   ///< on the anchored clock (or the first sample, which anchors it)
  kSuspect,  ///< outside the latency window: drop it
  kStepped,  ///< the clock stepped: re-anchored (this sample is the step's last suspect)
};

class SensorClock {
 public:
  /// `anchored`: the offset is known (`offset_ns`, e.g. 0 for a sender on the HAL clock);
  /// otherwise the first sample anchors it at zero latency.
  explicit SensorClock(const SensorClockLimits& limits = {}, bool anchored = false, std::int64_t offset_ns = 0)
      : lim_(limits), anchored_(anchored), offset_ns_(offset_ns) {}

  SensorTime observe(std::int64_t stamp_ns, std::int64_t arrival_ns) {
    if (!anchored_) {
      std::int64_t off = 0;
      if (__builtin_sub_overflow(arrival_ns, stamp_ns, &off)) return suspect(false, 0);
      anchored_ = true;
      offset_ns_ = off;
      latency_ns_ = 0;
      pending_ = 0;
      return SensorTime::kOk;
    }
    std::int64_t mapped = 0, r = 0;
    if (__builtin_add_overflow(stamp_ns, offset_ns_, &mapped) || __builtin_sub_overflow(arrival_ns, mapped, &r)) {
      return suspect(false, 0);
    }
    if (r >= -lim_.max_early_ns && r <= lim_.max_late_ns) {
      latency_ns_ = r;
      pending_ = 0;
      return SensorTime::kOk;
    }
    return suspect(true, r);
  }

  /// The stamp on the HAL clock (saturating).
  [[nodiscard]] std::int64_t to_host(std::int64_t stamp_ns) const {
    std::int64_t out = 0;
    if (!__builtin_add_overflow(stamp_ns, offset_ns_, &out)) return out;
    return offset_ns_ > 0 ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
  }
  [[nodiscard]] bool anchored() const { return anchored_; }
  [[nodiscard]] std::int64_t offset_ns() const { return offset_ns_; }
  [[nodiscard]] std::uint64_t steps() const { return steps_; }
  /// The last step, stamp minus HAL time (> 0: the sensor clock jumped ahead); 0 before any.
  [[nodiscard]] std::int64_t last_step_ns() const { return last_step_ns_; }
  [[nodiscard]] std::uint64_t suspects() const { return suspects_; }

 private:
  SensorTime suspect(bool valid, std::int64_t r) {
    ++suspects_;
    std::int64_t d = 0;
    const bool agrees = valid && pending_ > 0 && !__builtin_sub_overflow(r, pending_r_, &d) && d <= lim_.agree_ns &&
                        d >= -lim_.agree_ns;
    pending_ = !valid ? 0 : agrees ? pending_ + 1 : 1;
    pending_r_ = r;
    if (pending_ < lim_.confirm || lim_.confirm == 0) return SensorTime::kSuspect;
    // The sample is latency_ns_ late, as those before the step were: the offset takes the rest.
    std::int64_t step = 0, off = 0;
    if (__builtin_sub_overflow(r, latency_ns_, &step) || __builtin_add_overflow(offset_ns_, step, &off) ||
        step == std::numeric_limits<std::int64_t>::min()) {
      pending_ = 0;
      return SensorTime::kSuspect;
    }
    offset_ns_ = off;
    last_step_ns_ = -step;
    ++steps_;
    pending_ = 0;
    return SensorTime::kStepped;
  }

  SensorClockLimits lim_;
  bool anchored_;
  std::int64_t offset_ns_;
  std::int64_t latency_ns_ = 0;  ///< residual of the last sample on the clock
  std::uint32_t pending_ = 0;    ///< suspect samples in a row that agree
  std::int64_t pending_r_ = 0;
  std::uint64_t steps_ = 0, suspects_ = 0;
  std::int64_t last_step_ns_ = 0;
};

}  // namespace irbl::hal
