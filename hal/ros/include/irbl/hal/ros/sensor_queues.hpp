#pragma once
// Fixed-capacity queues behind the HAL source interfaces, filled by a ROS backend (rosbag replay or
// live subscriptions) and read by the pipeline's groups. Storage is allocated once at
// construction; pushing never allocates. Single-threaded: the replay and the bridge convert and
// step in one thread (lockstep), so no lock is needed. Overflows are counted, never silent.
#include <array>
#include <cstdint>
#include <memory>

#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/odometry_source.hpp"
#include "irbl/hal/ros/sample_sink.hpp"
#include "irbl/support/ring_buffer.hpp"

namespace irbl::hal::rosbridge {

/// LiDAR frames in a small pool. A writer fills a free slot and commits it; acquire_frame() hands
/// out the newest committed frame (older unread ones are counted as stale and freed).
class QueuedLidar final : public LidarSource {
 public:
  static constexpr std::size_t kSlots = 4;
  QueuedLidar();
  /// A free slot to fill, or nullptr when every slot is in use (counted in frames_dropped()).
  LidarFrame* begin_write();
  void commit(LidarFrame* frame);
  /// Gives an uncommitted slot back (conversion failed).
  void abort(LidarFrame* frame);

  const LidarFrame* acquire_frame() override;
  void release_frame(const LidarFrame* frame) override;
  [[nodiscard]] std::int64_t last_frame_ns() const override { return last_frame_ns_; }
  [[nodiscard]] std::uint64_t frames_dropped() const { return frames_dropped_; }
  [[nodiscard]] std::uint64_t frames_stale() const { return frames_stale_; }
  [[nodiscard]] std::uint64_t frames_committed() const { return committed_; }

 private:
  enum class Slot : std::uint8_t { kFree, kWriting, kReady, kAcquired };
  std::unique_ptr<LidarFrame[]> frames_;  // ~400 kB each: heap at init, never after
  std::array<Slot, kSlots> state_{};
  std::array<std::uint64_t, kSlots> seq_{};
  std::uint64_t next_seq_ = 0, committed_ = 0, frames_dropped_ = 0, frames_stale_ = 0;
  std::int64_t last_frame_ns_ = 0;
};

class QueuedImu final : public ImuSource {
 public:
  static constexpr std::size_t kCapacity = 2048;  // > 2 s at 800 Hz
  void push(const ImuSample& s);
  bool poll(ImuSample& out) override;
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_ns_; }
  [[nodiscard]] std::uint64_t dropped() const { return ring_.overwritten(); }

 private:
  RingBuffer<ImuSample, kCapacity> ring_;
  std::int64_t last_ns_ = 0;
};

class QueuedOdometry final : public OdometrySource {
 public:
  static constexpr std::size_t kCapacity = 512;
  void push(const OdometrySample& s);
  /// The oldest unread sample (callers wanting the latest drain the queue).
  bool poll(OdometrySample& out) override;
  /// The oldest unread sample without taking it (false when empty).
  bool peek_oldest(OdometrySample* out) const {
    const OdometrySample* s = ring_.at(0);
    if (s) *out = *s;
    return s != nullptr;
  }
  [[nodiscard]] std::int64_t last_sample_ns() const override { return last_ns_; }
  [[nodiscard]] std::uint64_t dropped() const { return ring_.overwritten(); }

 private:
  RingBuffer<OdometrySample, kCapacity> ring_;
  std::int64_t last_ns_ = 0;
};

/// The three queues a ROS backend fills.
struct SensorQueues {
  QueuedLidar lidar;
  QueuedImu imu;
  QueuedOdometry odometry;
};

/// SampleSink over SensorQueues (what the bag reader and the live subscriptions fill).
class QueueSink final : public SampleSink {
 public:
  explicit QueueSink(SensorQueues& q) : q_(q) {}
  LidarFrame* begin_cloud() override { return q_.lidar.begin_write(); }
  void commit_cloud(LidarFrame* f) override { q_.lidar.commit(f); }
  void abort_cloud(LidarFrame* f) override { q_.lidar.abort(f); }
  void on_imu(const ImuSample& s) override { q_.imu.push(s); }
  void on_odometry(const OdometrySample& s) override { q_.odometry.push(s); }

 private:
  SensorQueues& q_;
};

}  // namespace irbl::hal::rosbridge
