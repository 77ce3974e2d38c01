#pragma once
// --hal linux: the real robot. The Livox MID-360 over UDP (hal/linux LivoxReceiver: points and
// IMU, configured by the control client at init), odometry from the LiDAR-inertial odometry
// process over the documented UDP message (hal/linux UdpOdometrySource), and the DroneCAN ESCs
// over SocketCAN (hal/linux/can DroneCanEscBus). Everything is opened and checked here, at init:
// a sensor that does not answer refuses the start with a clear reason, never a half-started
// vehicle.
//
// Threading: the receiver has its own I/O thread; an odometry thread drains the UDP socket and
// fans each accepted sample out to the rate groups' readers (one lock-free TripleBuffer each); the
// ESC bus does its socket I/O inline in the attitude group right after send() (measured on the
// VM rig: p99 command latency 50-78 us inline against 1.9-2.4 ms with a separate I/O thread,
// whose second wake-up per cycle a loaded host delivers late).
#include <memory>
#include <string>

#include "flight_backend.hpp"
#include "flight_config.hpp"
#include "irbl/hal/clock.hpp"

namespace irbl::app {

struct LinuxBackendOptions {
  Vec3 goal = Vec3::Zero();        ///< mission goal in the odometry frame (required)
  /// The external odometry input (hal/odometry_udp): the config's [odometry], with the command
  /// line's --odom-bind / --odom-port applied.
  OdometryConfig odometry;
  bool setup_lidar = true;         ///< discovery + host address/ports + start sampling at init
  double first_odometry_timeout_s = 3.0;  ///< init waits this long for the first odometry
};

/// Null and `err` set when a device cannot be opened or does not answer.
std::unique_ptr<FlightBackend> make_linux_backend(const LinuxBackendOptions& opt, const FlightConfig& fc,
                                                  const hal::Clock& clock, std::string& err);

}  // namespace irbl::app
