#include "irbl/hal/replay/capture_clock.hpp"

namespace irbl::hal::replay {

void CaptureClock::on_record(std::int64_t stamp_ns) {
  if (started_ && stamp_ns < now_ns_) {
    ++out_of_order_;
    return;
  }
  started_ = true;
  now_ns_ = stamp_ns;
}

}  // namespace irbl::hal::replay
