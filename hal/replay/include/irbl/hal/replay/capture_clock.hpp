#pragma once
#include <cstdint>

#include "irbl/hal/clock.hpp"

namespace irbl::hal::replay {

/// Time taken from the capture being replayed (pcap/candump record stamps). A record stamped
/// earlier than the current time is counted as out of order and does not move the clock back.
class CaptureClock final : public Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override { return now_ns_; }
  void on_record(std::int64_t stamp_ns);
  [[nodiscard]] std::uint64_t out_of_order() const { return out_of_order_; }

 private:
  std::int64_t now_ns_ = 0;
  bool started_ = false;
  std::uint64_t out_of_order_ = 0;
};

}  // namespace irbl::hal::replay
