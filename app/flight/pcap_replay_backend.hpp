#pragma once
// --hal replay: open-loop flight on a MID-360 capture. The capture (pcap) is replayed
// at 1x through hal/replay's LivoxPcapReplay, i.e. the same parser and frame assembler as the live
// receiver, on a pump thread paced by the HAL clock; odometry comes from the capture's
// ground-truth trajectory (CSV t,x,y,z,qw,qx,qy,qz) sampled at the same capture time. The
// pipeline runs map, cell, MPC on it; nothing is flown (vehicle "none").
#include <memory>
#include <string>

#include "flight_backend.hpp"
#include "irbl/hal/clock.hpp"

namespace irbl::app {

struct PcapReplayOptions {
  std::string lidar_pcap;   ///< --lidar
  std::string trajectory;   ///< --trajectory
  std::string sensor_ip;    ///< accept only this source ("" = any)
  bool require_crc = false; ///< CRC-32 must be filled and match (default: zero CRC accepted, counted)
};

std::unique_ptr<FlightBackend> make_pcap_replay_backend(const PcapReplayOptions& opt, const hal::Clock& clock,
                                                        std::string& err);

}  // namespace irbl::app
