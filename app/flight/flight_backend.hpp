#pragma once
// FlightBackend: what irbl-flight needs from a HAL backend (sim SITL, linux drivers, capture
// replay), as one object built at init. The rate-group tasks (flight_tasks.hpp) only see these
// HAL interfaces, so the same tasks and the same core pipeline run on every backend, the way
// ArduPilot's AP_HAL boards sit under the same vehicle code.
//
// Threading contract:
//  - odometry(i): reader i is polled by exactly one rate group (kOdometryReaders of them);
//  - lidar(): acquired and released by the map group only;
//  - imu(), esc(): used by the attitude group only;
//  - command_reference(): called by the attitude group only (reference-vehicle backends);
//  - start()/stop()/finished()/report(): the main thread, outside the RT groups;
//  - set_fault(): the main thread (real time) or the lockstep executive's thread.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "fault_spec.hpp"
#include "irbl/geometry/types.hpp"
#include "irbl/hal/esc_bus.hpp"
#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/hal/scheduler.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"

namespace irbl::app {

/// What the robot is asked to do, and where its global map sits.
struct FlightMission {
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
  Vec3 global_map_origin = Vec3::Zero();  ///< min corner of the global map (world frame)
  bool external_neighbours = false;       ///< true: nobody to see (single robot), skip marker detection
};

/// Readers of odometry: attitude, position, cell, map groups (the planner shares the map's).
inline constexpr std::size_t kOdometryReaders = 4;

class FlightBackend {
 public:
  virtual ~FlightBackend() = default;
  [[nodiscard]] virtual const char* name() const = 0;
  /// "reference" (position reference flown directly), "quadrotor" (motor level), "none" (open loop).
  [[nodiscard]] virtual const char* vehicle() const = 0;
  [[nodiscard]] virtual FlightMission mission() const = 0;

  virtual hal::LidarSource& lidar() = 0;
  virtual hal::OdometrySource& odometry(std::size_t reader) = 0;
  /// Motor-level backends give an IMU and an ESC bus: the attitude group then runs the SE(3)
  /// controller and mixer and sends ESC commands. Null: the backend flies the position reference.
  virtual hal::ImuSource* imu() { return nullptr; }
  virtual hal::EscBus* esc() { return nullptr; }
  /// Estimator-integrity faults of the odometry stream so far (NaN, impossible values, jumps, steps
  /// of the sender's clock): each new one is a sensor fault for the failsafe (hover, then land).
  /// Malformed, late or duplicate datagrams are counted drops, not faults; silence is the monitor's
  /// own timeout.
  [[nodiscard]] virtual std::uint64_t odometry_integrity_faults() const { return 0; }
  virtual void command_reference(const pipeline::PositionReference& ref) { (void)ref; }

  virtual void start() = 0;
  virtual void stop() = 0;
  /// True when the backend has nothing more to give (a replayed capture reached its end).
  [[nodiscard]] virtual bool finished() const { return false; }
  /// Fault injection (SITL, --fault): switches a sensor fault on or off. False when this backend
  /// cannot inject it (real hardware, or a fault of the executive such as an overrun).
  virtual bool set_fault(const FaultSpec& fault, bool active) {
    (void)fault;
    (void)active;
    return false;
  }
  /// Lockstep: the backend's world (physics, sensors) becomes tasks of `sched`, added before the
  /// flight groups, instead of start()'s threads. False when the backend is real hardware.
  virtual bool add_lockstep_tasks(hal::Scheduler& sched) {
    (void)sched;
    return false;
  }
  /// Backend-specific figures for the timing report (truth, drops, parser counters, ...).
  virtual void report(nlohmann::json& rep) const { (void)rep; }
};

}  // namespace irbl::app
