#pragma once
// Faults injected into a SITL flight, one --fault SPEC each: KIND@START[+DURATION][/VALUE]
// (seconds after the start; no duration: to the end). The link faults act on the datagrams and
// frames of the SITL's real wire paths (sitl_links.hpp, sitl_can.hpp).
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
//   can-bus-off            the flight computer's CAN controller goes bus-off: an error frame, no
//                          frame in or out, until it restarts at the end (a restart error frame)
//   can-enobufs/R          a fraction R of the CAN writes fail with ENOBUFS (kernel queue full)
//   clock-step/S           the sensors' clock steps by S seconds (LiDAR packet and odometry
//                          stamps; + forward, - backward), as a PTP or GPS re-sync does; a step,
//                          so no DURATION
//   overrun-GROUP[/P]      every cycle of the group (map, cell, position, attitude) runs P of its
//                          periods (default 2): deadline misses (lockstep executive only)
//   cpu-hog                a SCHED_FIFO thread above the flight groups, on their CPU, spins for the
//                          DURATION, which it needs (real time only: in lockstep, overrun-GROUP
//                          stands for it)
// e.g. --fault lidar-loss@3+2/0.3 --fault overrun-cell@4+0.5 --fault can-bus-off@3+0.5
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
  kCanBusOff,
  kCanEnobufs,
  kClockStep,
  kCpuHog,
};

/// Which executive can inject a kind.
enum class FaultExecutive : std::uint8_t { kAny = 0, kLockstepOnly, kRealTimeOnly };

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
/// The executive a kind needs (overruns: lockstep; the CPU hog: real time).
FaultExecutive fault_executive(FaultKind k);
/// Parses one spec; empty string on success, else what is wrong with it.
std::string parse_fault_spec(std::string_view text, FaultSpec& out);
/// One line per kind (KIND[/VALUE] and what it does), from the same table the parser reads.
std::string fault_kinds_help();

}  // namespace irbl::app
