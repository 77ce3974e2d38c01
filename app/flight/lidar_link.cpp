#include "lidar_link.hpp"

#include <arpa/inet.h>

#include <cmath>

namespace irbl::app {

namespace lx = hal::linux_backend;

namespace {
bool parse_ipv4(const std::string& text, std::uint32_t& host_order) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  host_order = ntohl(a.s_addr);
  return true;
}
}  // namespace

std::string lidar_link_from_config(const FlightConfig& fc, LidarLink& out) {
  const LidarConfig& l = fc.lidar;
  out = LidarLink{};
  if (!parse_ipv4(l.host_ip, out.host_ip)) return "lidar.host_ip: not an IPv4 address";
  if (!parse_ipv4(l.sensor_ip, out.sensor_ip)) return "lidar.sensor_ip: not an IPv4 address";
  if (!l.multicast_group.empty() &&
      (!parse_ipv4(l.multicast_group, out.multicast_group) || (out.multicast_group >> 28) != 0xE)) {
    return "lidar.multicast_group: not an IPv4 multicast address (224.0.0.0/4)";
  }
  // The host listens on each sensor port + 1 (SDK2 convention, fact sheet A1), so + 1 must fit.
  for (auto [name, port] : {std::pair{"point_port", l.point_port}, std::pair{"imu_port", l.imu_port},
                            std::pair{"control_port", l.control_port}}) {
    if (port < 1 || port > 65534)
      return std::string("lidar.") + name + ": must be in [1, 65534] (the host port is + 1)";
  }
  out.ports.lidar_cmd = static_cast<std::uint16_t>(l.control_port);
  out.ports.host_cmd = static_cast<std::uint16_t>(l.control_port + 1);
  lx::LivoxReceiverConfig& rc = out.receiver;
  rc.host_ip = out.host_ip;
  rc.sensor_ip = out.sensor_ip;
  rc.multicast_group = out.multicast_group;
  rc.point_port = static_cast<std::uint16_t>(l.point_port + 1);
  rc.imu_port = static_cast<std::uint16_t>(l.imu_port + 1);
  rc.sensor_point_port = static_cast<std::uint16_t>(l.point_port);  // as SDK2: only from the sensor's own ports
  rc.sensor_imu_port = static_cast<std::uint16_t>(l.imu_port);
  rc.crc = l.require_crc ? hal::livox::CrcMode::kRequire : hal::livox::CrcMode::kAllowZero;
  out.discovery_timeout_ms = static_cast<int>(std::lround(l.discovery_timeout_s * 1000.0));
  return "";
}

lx::ControlError bring_up_lidar(const LidarLink& link, lx::DiscoveredSensor& found, std::string& message) {
  lx::LivoxControlClient ctl;
  lx::ControlError e = ctl.open(link.host_ip, link.ports, &message);
  if (e == lx::ControlError::kOk) {
    e = ctl.discover(link.discovery_target, link.discovery_timeout_ms, found, &message, link.sensor_ip,
                     link.discovery_resend_ms);
  }
  if (e == lx::ControlError::kOk) {
    // Points and IMU go to the group when there is one (SDK2 sets its multicast_ip there too).
    const std::uint32_t data_ip = link.multicast_group != 0 ? link.multicast_group : link.host_ip;
    e = ctl.set_host(link.sensor_ip, data_ip, link.receiver.point_port, link.receiver.imu_port, link.command_timeout_ms,
                     &message, link.receiver.sensor_point_port, link.receiver.sensor_imu_port);
  }
  if (e == lx::ControlError::kOk) e = ctl.start_sampling(link.sensor_ip, link.command_timeout_ms, &message);
  return e;
}

nlohmann::json lidar_report(const lx::LivoxReceiver& rx) {
  const auto& rc = rx.counters();
  const auto& pc = rx.decoder();
  const auto& ac = rx.assembler();
  return {{"datagrams", rc.datagrams.load()},
          {"foreign_sensor", rc.foreign_sensor.load()},
          {"wrong_port", rc.wrong_port.load()},
          {"truncated", rc.truncated.load()},
          {"rejected", rc.rejected.load()},
          {"points", pc.points},
          {"bad_crc", pc.bad_crc},
          {"bad_timestamp", pc.bad_timestamp},
          {"zero_crc", pc.zero_crc},
          {"gaps", pc.gaps},
          {"imu_queue_full", rc.imu_queue_full.load()},
          {"kernel_dropped", rc.kernel_dropped.load()},
          {"held_for_room", rc.held_for_room.load()},
          {"frames", ac.frames_published},
          {"frames_no_buffer", ac.frames_no_buffer},
          {"points_no_buffer", ac.points_no_buffer},
          {"points_late", ac.points_late},
          {"time_steps", ac.time_steps},
          {"packets_time_suspect", ac.packets_time_suspect}};
}

}  // namespace irbl::app
