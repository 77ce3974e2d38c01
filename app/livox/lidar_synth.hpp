#pragma once
// Capture synthesiser: a simulated flight (hal/sim LidarSim in a world, along a trajectory) as
// the byte stream a MID-360 would put on the wire: type-1 point packets of 96 points at the
// sensor's 200,000 points/s (every ray, (0,0,0) when it has no return; udp_cnt back to 0 at each
// 100 ms frame), IMU packets at 200 Hz from the trajectory's smooth fit (smooth_trajectory.hpp),
// framed as Ethernet/IPv4/UDP from the sensor's address to the host's, written to a pcap with
// the send time of every packet. Deterministic: same inputs, same bytes.
#include <cstdint>
#include <string>

#include "irbl/hal/livox/point_checksum.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

namespace irbl::app {

struct SynthConfig {
  std::string world_path, trajectory_path, out_path, truth_path;  ///< truth "" -> out + ".truth.json"
  double points_per_second = 200000.0;  ///< fact sheet A4 (third-party figure)
  double imu_rate_hz = 200.0;           ///< A4: default IMU rate 200 Hz
  std::int64_t sensor_boot_ns = 5'000'000'000;        ///< sensor clock = trajectory t + this
  std::int64_t pcap_epoch_ns = 1'765'000'000'000'000'000;  ///< pcap time = epoch + trajectory t
  bool perfect = false;                 ///< no range noise / dropouts
  bool crc = true;
  std::uint64_t seed = 1;
  hal::replay::UdpEndpoints point_ep, imu_ep;  ///< filled by default_endpoints()
};

/// Sensor 192.168.1.12 -> host 192.168.1.5 (fact sheet A1 example addresses), ports 56300->56301
/// and 56400->56401, locally administered MACs 02:00:00:00:00:0c -> 02:00:00:00:00:05.
void default_endpoints(SynthConfig& cfg);

struct SynthResult {
  hal::livox::PointChecksum truth;  ///< points with a return, as encoded (mm)
  std::uint64_t point_packets = 0, imu_packets = 0, rays = 0, frames = 0;
  std::int64_t first_record_ns = 0, last_record_ns = 0;
};

bool synthesize(const SynthConfig& cfg, SynthResult* result, std::string* error);

}  // namespace irbl::app
