#pragma once
// A stand-in MID-360 for tests and the deployment preflight: answers discovery and the parameter
// commands on the control ports (fact sheet A1/A2c), and once sampling is started (or at once,
// with stream_immediately) streams a capture's point/IMU payloads from its own address to the
// host address/ports it was configured with, at the capture's timing times `speed`.
// Choice: the discovery ACK goes back to the requester (unicast) rather than broadcast, so the
// fake also works on loopback; its data is ret_code 0 then dev_type 9 (A1: MID-360 = 9).
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "irbl/hal/linux/livox_control_client.hpp"

namespace irbl::app {

struct FakeSensorConfig {
  std::uint32_t ip = 0;                     ///< bind address (host order); 0 = any
  hal::linux_backend::ControlPorts ports{};
  std::string pcap;                         ///< capture to stream ("" = control only)
  double speed = 1.0;                       ///< 0 = as fast as possible
  std::uint32_t host_ip = 0;                ///< initial destination (until set by cmd 0x0100)
  std::uint16_t host_point_port = 56301, host_imu_port = 56401;
  std::uint16_t src_point_port = 56300, src_imu_port = 56400;
  bool stream_immediately = false;
};

struct FakeSensorStats {
  std::atomic<std::uint64_t> discovery{0}, commands{0}, bad_frames{0}, sent{0};
  std::atomic<bool> sampling{false}, done_streaming{false};
};

class FakeSensor {
 public:
  ~FakeSensor();
  bool open(const FakeSensorConfig& cfg, std::string* error);
  void start();
  void stop();
  [[nodiscard]] const FakeSensorStats& stats() const { return stats_; }

 private:
  void control_loop();
  void stream();
  FakeSensorConfig cfg_;
  int fd_disc_ = -1, fd_cmd_ = -1, fd_point_ = -1, fd_imu_ = -1;
  std::atomic<std::uint32_t> host_ip_{0};
  std::atomic<std::uint16_t> point_port_{0}, imu_port_{0};
  std::atomic<bool> running_{false};
  std::thread control_, streamer_;
  FakeSensorStats stats_;
};

}  // namespace irbl::app
