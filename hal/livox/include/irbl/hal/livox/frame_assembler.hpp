#pragma once
// Frame assembly by time window (the MID-360's non-repetitive scan has no frame
// boundary, a frame is 100 ms of points). Windows are aligned to multiples of the window length
// in sensor time, so the same packets always give the same frames. Frames come from a fixed pool
// and travel producer -> consumer and back through two SPSC queues, so an I/O thread can
// assemble while an RT thread reads (acquire_frame/release_frame on the consumer side only).
// Nothing is lost silently: every dropped point or frame is counted. The sensor-to-HAL time offset
// is set by the caller (set_time_offset: replays), or anchored and kept by check_time() from each
// packet's arrival (the live receiver, the SITL), which re-anchors it when the sensor clock steps.
#include <array>
#include <bit>
#include <cstdint>
#include <span>

#include "irbl/config/capacities.hpp"
#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/livox/deskew.hpp"
#include "irbl/hal/livox/packet.hpp"
#include "irbl/hal/sensor_clock.hpp"
#include "irbl/support/spsc_queue.hpp"

namespace irbl::hal::livox {

struct AssemblerCounters {
  std::uint64_t frames_published = 0;
  std::uint64_t frames_no_buffer = 0;   ///< windows that found the pool empty (their points dropped)
  std::uint64_t points_no_buffer = 0;
  std::uint64_t points_frame_full = 0;  ///< beyond cap::kMaxScanPoints (also in frame->dropped)
  std::uint64_t points_late = 0;        ///< older than the open window (reordered across windows)
  std::uint64_t time_resets = 0;        ///< sensor time jumped back more than a second (no check_time)
  std::uint64_t time_steps = 0;         ///< sensor clock steps re-anchored by check_time
  std::int64_t last_time_step_ns = 0;   ///< the last one (> 0: the sensor clock jumped ahead)
  std::uint64_t packets_time_suspect = 0;  ///< packets check_time refused: stamp off its arrival
  std::uint64_t frames_superseded = 0;  ///< acquire_frame returned a newer one and recycled these
  std::uint64_t points_no_return = 0;   ///< (0, 0, 0) records: the sensor's "no return" (skipped)
};

class FrameAssembler {
 public:
  static constexpr std::size_t kPool = cap::kLidarFramePool;
  /// A packet is suspect more than 150 ms late (the receiver's batches and scheduling stay well
  /// inside; a LiDAR silent for 500 ms is a failsafe anyway) or 20 ms early; three in a row that
  /// agree within 20 ms are a step of the sensor clock.
  static constexpr SensorClockLimits kSensorClock{150'000'000, 20'000'000, 20'000'000, 3};
  /// `time_offset_ns` maps sensor time to the HAL clock in published stamps (set_time_offset).
  explicit FrameAssembler(std::int64_t window_ns = 100'000'000, DeskewHook* deskew = nullptr);
  FrameAssembler(const FrameAssembler&) = delete;
  FrameAssembler& operator=(const FrameAssembler&) = delete;

  // ---- producer side ----
  void add_points(std::span<const Point> pts);
  void add_packet(const ParsedPacket& pkt);
  void add_imu(const ImuRecord& imu);
  /// Publishes the open frame (end of capture, or before a long pause).
  void flush();
  void set_time_offset(std::int64_t offset_ns) { offset_ns_ = offset_ns; }
  /// A packet stamped `sensor_ns` arrived at `arrival_ns` (HAL clock), before add_packet(): the
  /// first one anchors the time offset; a step of the sensor clock publishes the open frame (its
  /// window is in the old time), re-anchors the offset and is counted (time_steps). False: the
  /// stamp is off its arrival and not (yet) a step; drop the packet (packets_time_suspect).
  bool check_time(std::int64_t sensor_ns, std::int64_t arrival_ns);
  /// Anchors the time offset on this packet if nothing has yet (then keeps it): for packets that
  /// must not move it (a stream read late on purpose), and for replays faster than real time.
  void anchor_time(std::int64_t sensor_ns, std::int64_t arrival_ns) {
    if (!clock_.anchored()) (void)check_time(sensor_ns, arrival_ns);
  }
  /// Skip exact (0, 0, 0) points (default on): a ray without a return carries zero coordinates
  /// (our reading of the stream; the fact sheet does not say), and it is no obstacle.
  void set_skip_no_return(bool skip) { skip_no_return_ = skip; }
  [[nodiscard]] std::int64_t time_offset() const { return offset_ns_; }
  /// Windows the producer can still fill before a point finds no buffer: the open window's frame
  /// and the free ones (a lower bound: the consumer only adds frames back).
  [[nodiscard]] std::size_t windows_available() const {
    return free_.size_approx() + (open_ && cur_ != nullptr ? 1 : 0);
  }

  // ---- consumer side ----
  /// Newest complete frame or nullptr; older complete frames are recycled (frames_superseded).
  const hal::LidarFrame* acquire_frame();
  /// Oldest complete frame or nullptr (replay and tests that must see every frame).
  const hal::LidarFrame* acquire_next_frame();
  void release_frame(const hal::LidarFrame* frame);

  [[nodiscard]] const AssemblerCounters& counters() const { return counters_; }
  [[nodiscard]] std::int64_t window_ns() const { return window_ns_; }

 private:
  static constexpr std::size_t kQueue = std::bit_ceil(kPool < 2 ? std::size_t{2} : kPool);
  void open_window(std::int64_t start);
  void publish();

  std::int64_t window_ns_;
  DeskewHook* deskew_;
  std::int64_t offset_ns_ = 0;
  SensorClock clock_{kSensorClock};
  bool skip_no_return_ = true;
  std::array<hal::LidarFrame, kPool> frames_{};
  SpscQueue<hal::LidarFrame*, kQueue> free_;   // consumer -> producer
  SpscQueue<hal::LidarFrame*, kQueue> ready_;  // producer -> consumer
  hal::LidarFrame* cur_ = nullptr;
  bool open_ = false;
  std::int64_t start_ = 0;  // open window [start_, start_ + window_ns_), sensor time
  AssemblerCounters counters_{};
};

}  // namespace irbl::hal::livox
