#pragma once
// Motion de-skew hook: the frame assembler calls it on every finished frame before handing it
// over, and feeds it every IMU record. The MID-360 scans continuously (no frame boundary), so a
// 100 ms frame taken while the vehicle turns is smeared by the rotation during those 100 ms.
#include <cstddef>
#include <cstdint>

#include "irbl/hal/lidar_source.hpp"
#include "irbl/hal/livox/packet.hpp"

namespace irbl::hal::livox {

class DeskewHook {
 public:
  virtual ~DeskewHook() = default;
  /// Sensor-clock IMU record (same clock as the points).
  virtual void on_imu(const ImuRecord& imu) = 0;
  /// `frame.stamp_ns` is still sensor time here; points carry dt_ns from it.
  virtual void deskew(hal::LidarFrame& frame) = 0;
};

/// Rotation-only de-skew with the gyro: the mean angular rate w of the IMU records inside the
/// frame window (the newest record when none falls inside) rotates each point, measured dt after
/// the frame start, into the sensor attitude at the frame start: p0 = exp([w]x dt) p.
/// Translation is not corrected (it needs velocity, which the IMU alone does not give).
class GyroDeskew final : public DeskewHook {
 public:
  explicit GyroDeskew(std::int64_t window_ns = 100'000'000) : window_ns_(window_ns) {}
  void on_imu(const ImuRecord& imu) override;
  void deskew(hal::LidarFrame& frame) override;
  [[nodiscard]] std::uint64_t frames_without_imu() const { return frames_without_imu_; }

 private:
  static constexpr std::size_t kRing = 64;  // > 200 Hz x 0.1 s (A4: IMU 200 Hz default)
  ImuRecord ring_[kRing]{};
  std::size_t head_ = 0, size_ = 0;
  std::int64_t window_ns_;
  std::uint64_t frames_without_imu_ = 0;
};

}  // namespace irbl::hal::livox
