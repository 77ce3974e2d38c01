#pragma once
// The flight binary's LiDAR link (--hal linux), apart from the rest of the backend so it can be
// tested on loopback against the fake sensor: the flight config mapped onto the control client and
// the receiver, the bring-up at init (discovery as Livox-SDK2 does it, host address and ports,
// sampling), and the receiver's counters for the run report.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "flight_config.hpp"
#include "irbl/hal/linux/livox_control_client.hpp"
#include "irbl/hal/linux/livox_receiver.hpp"

namespace irbl::app {

struct LidarLink {
  std::uint32_t host_ip = 0, sensor_ip = 0;  ///< host order
  std::uint32_t multicast_group = 0;         ///< 0: the sensor streams to host_ip
  hal::linux_backend::ControlPorts ports;    ///< discovery (A1 56000), command ports from the config
  hal::linux_backend::LivoxReceiverConfig receiver;
  std::uint32_t discovery_target = 0xFFFFFFFFu;  ///< SDK2 broadcasts to 255.255.255.255
  int discovery_timeout_ms = 10000;
  int discovery_resend_ms = 1000;  ///< SDK2's period
  int command_timeout_ms = 1000;   ///< per 0x0100 request
};

/// From `[lidar]`: host and sensor addresses, the multicast group, the sensor's point/IMU/command ports (the host's are
/// each + 1), the CRC mode and the discovery timeout. "" or an error naming the key.
std::string lidar_link_from_config(const FlightConfig& fc, LidarLink& out);

/// Init-time bring-up: discovery of `link.sensor_ip`, repeated until it answers or the timeout,
/// then keys 0x0006/0x0007 (our host ports, the configured sensor ports) and work mode sampling.
/// kOk, or the typed failure with `message` naming what failed.
hal::linux_backend::ControlError bring_up_lidar(const LidarLink& link, hal::linux_backend::DiscoveredSensor& found,
                                                std::string& message);

/// The "lidar" object of the run report: receive path, parser and assembler counters.
nlohmann::json lidar_report(const hal::linux_backend::LivoxReceiver& rx);

}  // namespace irbl::app
