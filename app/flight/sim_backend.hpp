#pragma once
// --hal sim: SITL backend. One simulated robot in a generated (or loaded) world, flown in real
// time by SitlWorld's physics and LiDAR threads. The default vehicle is the quadrotor model behind
// an in-process IMU and the robot's DroneCAN ESC bus over an in-process CAN transport to simulated
// ESC nodes (sitl_can.hpp), so the attitude group runs Mahony + SE(3) + mixer and the CAN path as on
// the robot.
#include <cstdint>
#include <memory>
#include <string>

#include "flight_backend.hpp"
#include "irbl/geometry/types.hpp"
#include "irbl/hal/clock.hpp"

namespace irbl::app {

struct SimBackendOptions {
  std::string scenario = "forest";  ///< world generator when no world file is given
  std::string world_file;           ///< world JSON (irbl-sim-world), overrides the scenario
  std::uint64_t seed = 1;           ///< world and LiDAR noise seed
  double delta = 0.4;               ///< robot radius the world is generated for (m)
  bool quadrotor = true;            ///< motor-level quadrotor (IMU + ESC bus); false: reference vehicle
  /// The simulated LiDAR sits where the flight config says (lidar.pitch_deg, roll_deg, offset,
  /// window), so the pipeline's sensor mount is the true one.
  double lidar_pitch_deg = 0.0;     ///< like f_a: positive = forward axis up
  double lidar_roll_deg = 0.0;      ///< about body +x (180: upside down)
  double lidar_window_min_deg = -7.0;
  double lidar_window_max_deg = 52.0;
  Vec3 lidar_offset = Vec3::Zero();
};

/// Builds the SITL backend; null and `err` set on a bad scenario or world file.
std::unique_ptr<FlightBackend> make_sim_backend(const SimBackendOptions& opt, const hal::Clock& clock,
                                                std::string& err);

}  // namespace irbl::app
