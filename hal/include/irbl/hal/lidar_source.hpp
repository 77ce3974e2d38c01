#pragma once
// LiDAR point source: frames of bounded size, handed over from a fixed pool. A frame is 100 ms of
// points (the MID-360's non-repetitive scan has no natural frame boundary).
#include <cstdint>

#include "irbl/config/capacities.hpp"

namespace irbl::hal {

struct LidarPoint {
  float x = 0, y = 0, z = 0;     ///< metres, sensor frame
  std::uint8_t reflectivity = 0; ///< 0..255 (markers on robots return high values)
  std::uint8_t tag = 0;          ///< sensor-specific quality tag
  std::uint16_t reserved = 0;
  std::int32_t dt_ns = 0;        ///< point time relative to the frame stamp
};

struct LidarFrame {
  std::int64_t stamp_ns = 0;     ///< frame start (sensor time mapped to the HAL clock)
  std::uint32_t count = 0;       ///< valid points in `points`
  std::uint32_t dropped = 0;     ///< points that did not fit (counted, never silently lost)
  LidarPoint points[cap::kMaxScanPoints];
};

class LidarSource {
 public:
  virtual ~LidarSource() = default;
  /// Non-blocking: the newest complete frame, or nullptr. The frame stays valid until release().
  virtual const LidarFrame* acquire_frame() = 0;
  virtual void release_frame(const LidarFrame* frame) = 0;
  /// Time of the last frame received (0 when none yet): the executive's silence watchdog reads it.
  [[nodiscard]] virtual std::int64_t last_frame_ns() const = 0;
};

}  // namespace irbl::hal
