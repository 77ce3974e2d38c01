#pragma once
#include <cstdint>

#include "irbl/geometry/types.hpp"

namespace irbl::hal {

struct ImuSample {
  std::int64_t stamp_ns = 0;
  Vec3 gyro = Vec3::Zero();   ///< rad/s, body frame
  Vec3 accel = Vec3::Zero();  ///< m/s^2, body frame (specific force)
};

class ImuSource {
 public:
  virtual ~ImuSource() = default;
  /// Non-blocking: the oldest unread sample, false when none.
  virtual bool poll(ImuSample& out) = 0;
  [[nodiscard]] virtual std::int64_t last_sample_ns() const = 0;
};

}  // namespace irbl::hal
