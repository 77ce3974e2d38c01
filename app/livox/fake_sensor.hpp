#pragma once
// A stand-in MID-360 for tests, the deployment preflight and Livox-SDK2 hosts. On its control
// ports it behaves as FakeSensorControl says (discovery ACK with serial, IP and command port;
// 0x0100 configuration; 0x0101 queries; 0x0102 pushes from its push port to the configured push
// address), and while sampling (key 0x001A, or at once with stream_immediately) it streams a
// capture's point/IMU payloads from its point/IMU ports to the configured host addresses, in the
// configured point data type, at the capture's timing times `speed`.
// Choice: the discovery ACK goes back to the requester (unicast) rather than broadcast, so the
// fake also works on loopback and without a broadcast route; Livox-SDK2 takes it either way.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "fake_sensor_control.hpp"
#include "irbl/hal/linux/livox_control_client.hpp"

namespace irbl::app {

struct FakeSensorConfig {
  std::uint32_t ip = 0;                     ///< bind address (host order); 0 = any
  hal::linux_backend::ControlPorts ports{};
  std::string pcap;                         ///< capture to stream ("" = control only)
  double speed = 1.0;                       ///< 0 = as fast as possible
  std::uint32_t host_ip = 0;                ///< initial destination (until set by cmd 0x0100)
  std::uint16_t host_point_port = 56301, host_imu_port = 56401, host_push_port = 56201;
  std::uint16_t src_point_port = 56300, src_imu_port = 56400, src_push_port = 56200;
  bool stream_immediately = false;
  std::string sn = "IRBLFAKE000001";        ///< serial number (at most 15 characters are sent)
  int push_period_ms = 1000;                ///< 0x0102 period; 0 = no pushes
  int boot_delay_ms = 0;                    ///< silent this long after start() (a MID-360 takes seconds to boot)
};

struct FakeSensorStats {
  std::atomic<std::uint64_t> discovery{0}, commands{0}, queries{0}, bad_frames{0}, sent{0}, pushes{0};
  std::atomic<bool> sampling{false}, done_streaming{false};
};

class FakeSensor {
 public:
  ~FakeSensor();
  bool open(const FakeSensorConfig& cfg, std::string* error);
  void start();
  void stop();
  [[nodiscard]] const FakeSensorStats& stats() const { return stats_; }
  /// A copy of the parameters the hosts have set (thread-safe).
  [[nodiscard]] FakeSensorParams params() const;

 private:
  void control_loop();
  void stream();
  void send_push(std::uint64_t now_ns);
  FakeSensorConfig cfg_;
  int fd_disc_ = -1, fd_cmd_ = -1, fd_push_ = -1, fd_point_ = -1, fd_imu_ = -1;
  mutable std::mutex mu_;
  FakeSensorControl control_;  // guarded by mu_
  std::atomic<bool> running_{false};
  std::thread control_thread_, streamer_;
  FakeSensorStats stats_;
};

}  // namespace irbl::app
