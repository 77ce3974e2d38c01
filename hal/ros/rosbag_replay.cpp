#include "irbl/hal/ros/rosbag_replay.hpp"

#include <algorithm>

namespace irbl::hal::rosbridge {

RosbagReplay::RosbagReplay()
    : queues_(std::make_unique<SensorQueues>()), sink_(std::make_unique<QueueSink>(*queues_)) {}

std::string RosbagReplay::pump_until(std::int64_t t_ns) {
  const std::int64_t before = reader_.next_time_ns();
  std::string err = reader_.pump_until(t_ns, *sink_);
  // The clock follows the record time of what was taken (at most t_ns).
  if (reader_.next_time_ns() != before || reader_.at_end()) clock_.on_record(std::min(t_ns, reader_.end_ns()));
  return err;
}

}  // namespace irbl::hal::rosbridge
