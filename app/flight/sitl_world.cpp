#include "sitl_world.hpp"

#include <chrono>

namespace irbl::app {
namespace {
constexpr std::int64_t kPhysicsPeriodNs = 2'500'000;  // 400 Hz
constexpr std::int64_t kLidarPeriodNs = 100'000'000;  // 10 Hz frames

void sleep_until_ns(const hal::Clock& clock, std::int64_t t) {
  const std::int64_t now = clock.now_ns();
  if (t > now) std::this_thread::sleep_for(std::chrono::nanoseconds(t - now));
}
}  // namespace

bool SitlWorld::OdometryChannel::poll(hal::OdometrySample& out) {
  if (!buf_.update()) return false;
  out = buf_.read();
  return true;
}

SitlWorld::SitlWorld(const hal::sim::World& world, const hal::Clock& clock, const simulator::VehicleState& start,
                     const hal::sim::LidarConfig& lidar)
    : world_(world),
      clock_(clock),
      vehicle_(std::make_unique<simulator::ReferenceVehicle>(start)),
      lidar_(std::make_unique<hal::sim::LidarSim>(lidar)),
      scan_(std::make_unique<hal::sim::LidarScan>()),
      frames_(std::make_unique<hal::LidarFrame[]>(kPool)) {
  for (std::uint8_t i = 0; i < kPool; ++i) (void)free_.try_push(i);
  lidar_pose_.write_slot() = start;
  lidar_pose_.publish();
}

SitlWorld::~SitlWorld() { stop(); }

void SitlWorld::start() {
  if (running_.exchange(true)) return;
  physics_ = std::thread([this] { physics_main(); });
  lidar_thread_ = std::thread([this] { lidar_main(); });
}

void SitlWorld::stop() {
  running_.store(false);
  if (physics_.joinable()) physics_.join();
  if (lidar_thread_.joinable()) lidar_thread_.join();
}

void SitlWorld::command(const pipeline::PositionReference& ref) {
  cmd_.write_slot() = ref;
  cmd_.publish();
}

void SitlWorld::physics_main() {
  std::int64_t next = clock_.now_ns();
  while (running_.load()) {
    next += kPhysicsPeriodNs;
    sleep_until_ns(clock_, next);
    cmd_.update();
    vehicle_->step(1e-9 * kPhysicsPeriodNs, cmd_.read());
    const simulator::VehicleState& s = vehicle_->state();
    const std::int64_t now = clock_.now_ns();
    if (odom_enabled_.load()) {
      for (OdometryChannel& ch : odom_) {
        hal::OdometrySample& o = ch.buf_.write_slot();
        o.stamp_ns = now;
        o.position = s.p;
        o.velocity = s.v;
        o.attitude = s.q;
        ch.buf_.publish();
        ch.last_ns_.store(now);
      }
    }
    lidar_pose_.write_slot() = s;
    lidar_pose_.publish();
  }
}

void SitlWorld::lidar_main() {
  std::int64_t next = clock_.now_ns();
  while (running_.load()) {
    next += kLidarPeriodNs;
    sleep_until_ns(clock_, next);
    if (!lidar_enabled_.load()) continue;
    lidar_pose_.update();
    const simulator::VehicleState s = lidar_pose_.read();
    std::uint8_t slot = 0;
    if (free_.try_pop(slot) != ContainerStatus::kOk) {  // map group holds every frame: drop, count
      frames_dropped_.fetch_add(1);
      continue;
    }
    const std::int64_t now = clock_.now_ns();
    (void)lidar_->scan(world_, s.p, s.q, {}, now, scan_.get());
    hal::sim::to_hal_frame(*scan_, &frames_[slot]);
    frames_[slot].stamp_ns = now;
    if (ready_.try_push(slot) != ContainerStatus::kOk) {
      frames_dropped_.fetch_add(1);
      (void)free_.try_push(slot);
      continue;
    }
    last_frame_ns_.store(now);
  }
}

const hal::LidarFrame* SitlWorld::acquire_frame() {
  std::uint8_t slot = 0;
  const hal::LidarFrame* newest = nullptr;
  // Keep only the newest frame; older ones go straight back to the pool (counted as dropped).
  while (ready_.try_pop(slot) == ContainerStatus::kOk) {
    if (newest) {
      release_frame(newest);
      frames_dropped_.fetch_add(1);
    }
    newest = &frames_[slot];
  }
  return newest;
}

void SitlWorld::release_frame(const hal::LidarFrame* frame) {
  const auto slot = static_cast<std::uint8_t>(frame - frames_.get());
  (void)free_.try_push(slot);
}

}  // namespace irbl::app
