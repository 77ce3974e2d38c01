#pragma once
// Faults injected into a SITL flight, one --fault SPEC each: KIND@START[+DURATION][/RATE]
// (seconds after the start; no duration: to the end).
//   lidar-silent, imu-silent, odometry-silent, esc-silent   the sensor stops, and resumes after it
//                          (esc-silent: the ESCs' telemetry; the motors still follow commands)
//   esc-silent/M           only motor M's ESC stops reporting (from 0 s: a motor that never reported)
//   lidar-loss/R           LiDAR frames lost at rate R (0..1)
//   odometry-fault         one estimator-integrity fault at START (a diverged estimator)
//   overrun-GROUP/R        every cycle of the group (map, cell, position, attitude) runs R of its
//                          periods (default 2): deadline misses (lockstep executive only)
// e.g. --fault lidar-loss@3+2/0.3 --fault overrun-cell@4+0.5
#include <cstdint>
#include <string>
#include <string_view>

namespace irbl::app {

enum class FaultKind : std::uint8_t {
  kLidarSilent,
  kLidarLoss,
  kImuSilent,
  kOdometrySilent,
  kOdometryFault,
  kEscSilent,
  kOverrun,
};

struct FaultSpec {
  FaultKind kind = FaultKind::kLidarSilent;
  double start_s = 0.0;
  double duration_s = -1.0;  ///< < 0: until the end
  double rate = 0.0;         ///< loss rate, or the overrun in periods
  int motor = -1;            ///< esc-silent: one motor's ESC (-1: the whole bus)
  std::string group;         ///< overrun: the rate group's name
  std::string text;          ///< as given (for reports)

  [[nodiscard]] bool active_at(double t_s) const {
    return t_s >= start_s && (duration_s < 0.0 || t_s < start_s + duration_s);
  }
};

const char* to_string(FaultKind k);
/// Parses one spec; empty string on success, else what is wrong with it.
std::string parse_fault_spec(std::string_view text, FaultSpec& out);

}  // namespace irbl::app
