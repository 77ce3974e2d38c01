#pragma once
// Faults injected into a SITL flight, one --fault SPEC each: KIND@START[+DURATION][/VALUE]
// (seconds after the start; no duration: to the end). The link faults act on the datagrams of
// the SITL's real wire path (sitl_links.hpp).
//   lidar-silent, imu-silent, odometry-silent   the sensor stops, and resumes after it
//   esc-silent[/M]         the ESCs' telemetry (or motor M's only; from 0 s: it never reported);
//                          the motors still follow their commands
//   lidar-loss/R           LiDAR datagrams lost at rate R (0..1), independently
//   lidar-burst/R          the same fraction lost in bursts of 20 datagrams
//   lidar-reorder/R, lidar-duplicate/R, lidar-corrupt/R   per datagram (corrupt: a flipped byte)
//   odometry-nan           NaN positions (a diverged estimator)
//   odometry-jump/M        the estimate jumps M metres and stays there
//   odometry-stale/S       stamps S seconds old at arrival
//   odometry-rate/HZ       at most HZ odometry messages per second
//   odometry-corrupt/R, odometry-duplicate/R   per datagram
//   overrun-GROUP[/P]      every cycle of the group (map, cell, position, attitude) runs P of its
//                          periods (default 2): deadline misses (lockstep executive only)
// e.g. --fault lidar-loss@3+2/0.3 --fault overrun-cell@4+0.5
#include <cstdint>
#include <string>
#include <string_view>

namespace irbl::app {

enum class FaultKind : std::uint8_t {
  kLidarSilent,
  kLidarLoss,
  kLidarBurst,
  kLidarReorder,
  kLidarDuplicate,
  kLidarCorrupt,
  kImuSilent,
  kOdometrySilent,
  kOdometryNan,
  kOdometryJump,
  kOdometryStale,
  kOdometryRate,
  kOdometryCorrupt,
  kOdometryDuplicate,
  kEscSilent,
  kOverrun,
};

struct FaultSpec {
  FaultKind kind = FaultKind::kLidarSilent;
  double start_s = 0.0;
  double duration_s = -1.0;  ///< < 0: until the end
  double rate = 0.0;         ///< the /VALUE: a rate, metres, seconds, Hz or periods by kind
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
