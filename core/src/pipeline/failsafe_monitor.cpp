#include "irbl/pipeline/failsafe_monitor.hpp"

namespace irbl::pipeline {

const char* to_string(VehicleMode m) {
  switch (m) {
    case VehicleMode::kNominal: return "nominal";
    case VehicleMode::kHover: return "hover";
    case VehicleMode::kLand: return "land";
    case VehicleMode::kLanded: return "landed";
  }
  return "unknown";
}

const char* to_string(FailsafeReason r) {
  switch (r) {
    case FailsafeReason::kNone: return "none";
    case FailsafeReason::kDeadlineMisses: return "deadline_misses";
    case FailsafeReason::kLidarSilent: return "lidar_silent";
    case FailsafeReason::kImuSilent: return "imu_silent";
    case FailsafeReason::kOdometrySilent: return "odometry_silent";
    case FailsafeReason::kEscSilent: return "esc_silent";
    case FailsafeReason::kCommanded: return "commanded";
    case FailsafeReason::kSensorFault: return "sensor_fault";
  }
  return "unknown";
}

void FailsafeMonitor::enter(VehicleMode m, FailsafeReason r, std::uint8_t source, std::int64_t now_ns) {
  if (m == mode_) return;
  mode_ = m;
  mode_since_ns_ = now_ns;
  events_.push_overwrite(FailsafeEvent{now_ns, m, r, source});
  ++events_total_;
}

void FailsafeMonitor::on_group_cycle(std::size_t group, bool deadline_missed, std::int64_t now_ns) {
  if (group >= kMaxGroups) return;
  on_group_misses(group, deadline_missed ? consecutive_misses_[group] + 1 : 0, now_ns);
}

void FailsafeMonitor::on_group_misses(std::size_t group, std::uint32_t consecutive_misses, std::int64_t now_ns) {
  if (group >= kMaxGroups) return;
  consecutive_misses_[group] = consecutive_misses;
  if (consecutive_misses >= cfg_.max_consecutive_misses && mode_ == VehicleMode::kNominal) {
    enter(VehicleMode::kHover, FailsafeReason::kDeadlineMisses, static_cast<std::uint8_t>(group), now_ns);
  }
}

void FailsafeMonitor::on_sensor(Sensor s, std::int64_t stamp_ns) {
  const auto i = static_cast<std::size_t>(s);
  if (i < last_seen_.size() && stamp_ns > last_seen_[i]) last_seen_[i] = stamp_ns;
}

void FailsafeMonitor::arm(std::int64_t now_ns) {
  armed_ = true;
  for (std::int64_t& t : last_seen_) {
    if (t < now_ns) t = now_ns;
  }
}

void FailsafeMonitor::on_sensor_fault(Sensor s, std::int64_t now_ns) {
  if (mode_ == VehicleMode::kNominal) enter(VehicleMode::kHover, FailsafeReason::kSensorFault, static_cast<std::uint8_t>(s), now_ns);
}

void FailsafeMonitor::command_failsafe(std::int64_t now_ns) {
  if (mode_ == VehicleMode::kNominal) enter(VehicleMode::kHover, FailsafeReason::kCommanded, 0, now_ns);
}

VehicleMode FailsafeMonitor::update(std::int64_t now_ns) {
  if (armed_ && mode_ == VehicleMode::kNominal) {
    const std::int64_t limits[] = {cfg_.lidar_silence_ns, cfg_.imu_silence_ns, cfg_.odometry_silence_ns,
                                   cfg_.esc_silence_ns};
    const FailsafeReason reasons[] = {FailsafeReason::kLidarSilent, FailsafeReason::kImuSilent,
                                      FailsafeReason::kOdometrySilent, FailsafeReason::kEscSilent};
    for (std::size_t i = 0; i < last_seen_.size(); ++i) {
      if (limits[i] > 0 && now_ns - last_seen_[i] > limits[i]) {
        // Without the IMU or the ESC link a hover cannot be held: land at once. Otherwise hover
        // first (the position loop still works), then land.
        const bool land_now = reasons[i] == FailsafeReason::kImuSilent || reasons[i] == FailsafeReason::kEscSilent;
        enter(land_now ? VehicleMode::kLand : VehicleMode::kHover, reasons[i], static_cast<std::uint8_t>(i), now_ns);
        break;
      }
    }
  }
  if (mode_ == VehicleMode::kHover && now_ns - mode_since_ns_ >= cfg_.hover_before_land_ns) {
    enter(VehicleMode::kLand, FailsafeReason::kNone, 0, now_ns);
  }
  if (mode_ == VehicleMode::kLand && now_ns - mode_since_ns_ >= cfg_.land_duration_ns) {
    enter(VehicleMode::kLanded, FailsafeReason::kNone, 0, now_ns);
  }
  return mode_;
}

}  // namespace irbl::pipeline
