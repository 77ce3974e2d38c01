#pragma once
// SITL backend of irbl-flight --hal sim: one simulated robot in a generated world, in real time.
// A physics thread (non-RT, 400 Hz) advances the vehicle under the attitude group's latest
// command and publishes the true state as odometry; a LiDAR thread renders a frame every 100 ms
// into a fixed pool and hands it to the map group through an SPSC queue (the same hand-off the
// Livox driver uses). The sensor threads can be stopped on request (failsafe tests).
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "irbl/hal/clock.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/hal/sim/lidar_sim.hpp"
#include "irbl/hal/sim/world.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"
#include "irbl/support/spsc_queue.hpp"
#include "irbl/support/triple_buffer.hpp"
#include "sim_vehicle.hpp"

namespace irbl::app {

class SitlWorld final : public hal::LidarSource {
 public:
  /// One odometry reader (TripleBuffers have one reader each; every rate group gets its own).
  class OdometryChannel final : public hal::OdometrySource {
   public:
    bool poll(hal::OdometrySample& out) override;
    [[nodiscard]] std::int64_t last_sample_ns() const override { return last_ns_.load(); }

   private:
    friend class SitlWorld;
    TripleBuffer<hal::OdometrySample> buf_;
    std::atomic<std::int64_t> last_ns_{0};
  };
  static constexpr std::size_t kOdometryChannels = 4;

  SitlWorld(const hal::sim::World& world, const hal::Clock& clock, const simulator::VehicleState& start,
            const hal::sim::LidarConfig& lidar);
  ~SitlWorld() override;

  void start();
  void stop();
  /// The LiDAR goes silent from now on (the failsafe must notice).
  void stop_lidar() { lidar_enabled_.store(false); }

  // Attitude group -> physics: the command the vehicle flies.
  void command(const pipeline::PositionReference& ref);

  // hal::LidarSource
  const hal::LidarFrame* acquire_frame() override;
  void release_frame(const hal::LidarFrame* frame) override;
  [[nodiscard]] std::int64_t last_frame_ns() const override { return last_frame_ns_.load(); }
  /// Odometry for reader i (< kOdometryChannels).
  OdometryChannel& odometry(std::size_t i) { return odom_[i]; }
  /// Stops the odometry output (sensor-loss tests).
  void stop_odometry() { odom_enabled_.store(false); }

  /// True vehicle state; valid after stop().
  [[nodiscard]] const simulator::VehicleState& truth() const { return vehicle_->state(); }
  [[nodiscard]] std::uint64_t frames_dropped() const { return frames_dropped_.load(); }

 private:
  void physics_main();
  void lidar_main();

  const hal::sim::World& world_;
  const hal::Clock& clock_;
  std::unique_ptr<simulator::ReferenceVehicle> vehicle_;
  std::unique_ptr<hal::sim::LidarSim> lidar_;
  std::unique_ptr<hal::sim::LidarScan> scan_;
  static constexpr std::size_t kPool = cap::kLidarFramePool;
  std::unique_ptr<hal::LidarFrame[]> frames_;
  SpscQueue<std::uint8_t, 8> ready_;   // LiDAR thread -> map group: filled frame indices
  SpscQueue<std::uint8_t, 8> free_;    // map group -> LiDAR thread: released frame indices
  TripleBuffer<pipeline::PositionReference> cmd_;    // attitude group -> physics
  std::array<OdometryChannel, kOdometryChannels> odom_;
  TripleBuffer<simulator::VehicleState> lidar_pose_; // physics -> LiDAR thread
  std::atomic<std::int64_t> last_frame_ns_{0};
  std::atomic<std::uint64_t> frames_dropped_{0};
  std::atomic<bool> running_{false};
  std::atomic<bool> lidar_enabled_{true};
  std::atomic<bool> odom_enabled_{true};
  std::thread physics_, lidar_thread_;
};

}  // namespace irbl::app
