#pragma once
// SITL backend of irbl-flight --hal sim: one simulated robot in a generated world. The physics tick
// (attitude rate) advances the vehicle under the attitude group's latest command and publishes the
// true state as odometry; the LiDAR tick (map rate) renders a frame. Both reach the flight code
// over the real wire path (sitl_links.hpp: MID-360 datagrams into the Livox decoder and frame
// assembler, odometry datagrams into the stream check), where link faults are injected. In real time
// two threads run the ticks (start()); under the lockstep executive they are tasks of a world group
// that runs before the flight groups (add_tasks()). Each sensor can be silenced and resumed.
// Two vehicles:
//   kReference  flies the position reference exactly (command());
//   kQuadrotor  the core's rigid-body quadrotor model, with a noisy IMU (hal::ImuSource), driven
//               by the robot's DroneCAN ESC bus (hal::DroneCanEscBus, run inline by the attitude
//               group) over an in-process CAN transport to simulated ESC nodes (sitl_can.hpp): the
//               attitude group runs the real Mahony + SE(3) + mixer chain and CAN path, exactly as
//               on the robot, and the CAN faults (bus-off, ENOBUFS) meet the bus's own code.
// The reference vehicle has no ESC bus (it flies the position reference).
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "irbl/control/quadrotor_model.hpp"
#include "irbl/hal/clock.hpp"
#include "irbl/hal/esc_bus.hpp"
#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/linux/dronecan_esc_bus.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/hal/scheduler.hpp"
#include "irbl/models/lidar_sim.hpp"
#include "irbl/models/sim_rng.hpp"
#include "irbl/models/sim_vehicle.hpp"
#include "irbl/models/world.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"
#include "irbl/support/spsc_queue.hpp"
#include "irbl/support/triple_buffer.hpp"
#include "inline_esc_bus.hpp"
#include "sitl_can.hpp"
#include "sitl_links.hpp"

namespace irbl::app {

enum class SitlVehicle : std::uint8_t { kReference = 0, kQuadrotor };

/// What the vehicle did, from the true state (physics thread; read after stop()).
struct SitlFlightStats {
  double min_obstacle_distance = 1e9;  ///< closest approach of the centre to an obstacle surface (m)
  double min_height = 1e9;             ///< lowest z above the ground (m)
  double max_tilt_deg = 0.0;           ///< largest angle between body z and world z
  double path_length = 0.0;            ///< distance flown (m)
  double max_physics_gap_ms = 0.0;     ///< longest gap between physics ticks (scheduling stalls)
  std::int64_t max_physics_gap_at_ns = 0;  ///< clock time at the end of that gap
};

class SitlWorld final : public hal::LidarSource {
 public:
  /// IMU of the quadrotor (physics thread -> attitude group, SPSC: one sample per physics tick).
  class Imu final : public hal::ImuSource {
   public:
    bool poll(hal::ImuSample& out) override { return q_.try_pop(out) == ContainerStatus::kOk; }
    [[nodiscard]] std::int64_t last_sample_ns() const override { return last_ns_.load(); }

   private:
    friend class SitlWorld;
    SpscQueue<hal::ImuSample, 64> q_;
    std::atomic<std::int64_t> last_ns_{0};
    std::atomic<std::uint64_t> overflows_{0};
  };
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

  SitlWorld(const models::World& world, const hal::Clock& clock, const models::VehicleState& start,
            const models::LidarConfig& lidar, SitlVehicle vehicle = SitlVehicle::kReference, std::uint64_t seed = 1);
  ~SitlWorld() override;

  /// Real time: the physics and LiDAR threads on the backend's clock.
  void start();
  void stop();
  /// Lockstep: the physics and LiDAR ticks as tasks of a world group of `sched`, before the flight
  /// groups are added (so at each instant the world moves first). False when the scheduler refuses.
  bool add_tasks(hal::Scheduler& sched);
  /// One physics step (the vehicle, IMU, ESC telemetry, odometry) at the clock's time.
  void physics_tick();
  /// One LiDAR frame at the clock's time.
  void lidar_tick();

  // Fault injection: each sensor stops (false) and resumes (true).
  void set_lidar(bool on) { lidar_enabled_.store(on); }
  void set_odometry(bool on) { odom_enabled_.store(on); }
  void set_imu(bool on) { imu_enabled_.store(on); }
  /// One motor's ESC stops reporting (it still spins on its commands). Quadrotor only.
  void set_esc_motor_reporting(std::size_t motor, bool on) {
    if (escs_) escs_->set_reporting(motor, on);
  }
  /// The CAN transport's faults (quadrotor only): the controller bus-off, ENOBUFS on writes.
  void set_can_bus_off(bool on) {
    if (can_) can_->set_bus_off(on);
  }
  void set_can_enobufs(double rate) {
    if (can_) can_->set_enobufs(rate);
  }
  SitlLidarLink& lidar_link() { return lidar_link_; }
  SitlOdometryLink& odometry_link() { return odom_link_; }
  [[nodiscard]] const SitlLidarLink& lidar_link() const { return lidar_link_; }
  [[nodiscard]] const SitlOdometryLink& odometry_link() const { return odom_link_; }

  // Attitude group -> physics: the command the vehicle flies.
  void command(const pipeline::PositionReference& ref);

  // hal::LidarSource
  const hal::LidarFrame* acquire_frame() override;
  void release_frame(const hal::LidarFrame* frame) override;
  [[nodiscard]] std::int64_t last_frame_ns() const override { return last_frame_ns_.load(); }
  /// Odometry for reader i (< kOdometryChannels).
  OdometryChannel& odometry(std::size_t i) { return odom_[i]; }
  [[nodiscard]] SitlVehicle vehicle() const { return kind_; }
  /// True when the physics thread runs SCHED_FIFO (needs root, CAP_SYS_NICE or RLIMIT_RTPRIO).
  [[nodiscard]] bool physics_realtime() const { return physics_rt_; }
  Imu& imu() { return imu_; }
  /// The attitude group's ESC bus (quadrotor only).
  hal::EscBus& esc() { return *esc_view_; }
  /// The bus, its transport and the ESC nodes (null on the reference vehicle).
  [[nodiscard]] const hal::DroneCanEscBus* esc_bus() const { return esc_bus_.get(); }
  [[nodiscard]] const SitlCanTransport* can() const { return can_.get(); }
  [[nodiscard]] const SitlEscNodes* esc_nodes() const { return escs_.get(); }
  /// Commands the bus dropped past their deadline (never sent late).
  [[nodiscard]] std::uint64_t esc_stale_dropped() const { return esc_bus_ ? esc_bus_->stats().dropped_stale : 0; }
  [[nodiscard]] std::uint64_t imu_overflows() const { return imu_.overflows_.load(); }

  /// True vehicle state; valid after stop().
  [[nodiscard]] const models::VehicleState& truth() const { return truth_; }
  /// Valid after stop().
  [[nodiscard]] const SitlFlightStats& flight_stats() const { return stats_; }
  /// Frames the map group never took (no free frame, or superseded by a newer one).
  [[nodiscard]] std::uint64_t frames_dropped() const {
    const auto& c = lidar_link_.assembler_counters();
    return c.frames_no_buffer + c.frames_superseded;
  }

 private:
  struct Tick final : hal::Task {
    SitlWorld& w;
    void (SitlWorld::*tick)();
    Tick(SitlWorld& world, void (SitlWorld::*t)()) : w(world), tick(t) {}
    void run(std::int64_t) override { (w.*tick)(); }
  };

  void physics_main();
  void lidar_main();
  void step_quadrotor(double dt, std::int64_t now);
  void update_stats(const models::VehicleState& s);

  SitlVehicle kind_;
  models::VehicleState truth_;
  SitlFlightStats stats_;
  Vec3 prev_p_ = Vec3::Zero();
  bool have_prev_ = false;
  bool physics_rt_ = false;
  std::int64_t prev_tick_ns_ = 0;
  control::QuadrotorModel quad_;
  models::SimRng imu_rng_;
  Imu imu_;
  std::unique_ptr<SitlCanTransport> can_;
  std::unique_ptr<SitlEscNodes> escs_;
  std::unique_ptr<hal::DroneCanEscBus> esc_bus_;
  std::unique_ptr<InlineEscBus> esc_view_;
  std::array<double, cap::kMaxMotors> motor_cmd_{};

  const models::World& world_;
  const hal::Clock& clock_;
  std::unique_ptr<models::ReferenceVehicle> vehicle_;
  std::unique_ptr<models::LidarSim> lidar_;
  std::unique_ptr<models::LidarScan> scan_;
  SitlLidarLink lidar_link_;   // LiDAR tick -> map group (the assembler's frame pool and queues)
  SitlOdometryLink odom_link_;  // physics tick -> the odometry channels
  TripleBuffer<pipeline::PositionReference> cmd_;  // attitude group -> physics
  std::array<OdometryChannel, kOdometryChannels> odom_;
  TripleBuffer<models::VehicleState> lidar_pose_;  // physics -> LiDAR thread
  std::atomic<std::int64_t> last_frame_ns_{0};
  std::atomic<bool> running_{false};
  std::atomic<bool> lidar_enabled_{true};
  std::atomic<bool> odom_enabled_{true};
  std::atomic<bool> imu_enabled_{true};
  Tick physics_task_{*this, &SitlWorld::physics_tick};
  Tick lidar_task_{*this, &SitlWorld::lidar_tick};
  std::thread physics_, lidar_thread_;
};

}  // namespace irbl::app
