#pragma once
// A parsed MID-360 IMU record as the HAL's ImuSample, on the host clock. One conversion for the
// live receiver and the capture replayer, so both feed the attitude estimator the same sample.
#include <cstdint>

#include "irbl/hal/imu_source.hpp"
#include "irbl/hal/livox/packet.hpp"

namespace irbl::hal::livox {

/// `time_offset_ns` maps the sensor clock to the host (or capture) clock: host = sensor + offset.
/// The parser already gives gyro in rad/s and accel in m/s^2 (spec A3 is in g; converted there).
[[nodiscard]] inline ImuSample to_imu_sample(const ImuRecord& r, std::int64_t time_offset_ns) {
  ImuSample s;
  s.stamp_ns = r.t_ns + time_offset_ns;
  s.gyro = Vec3(r.gyro[0], r.gyro[1], r.gyro[2]);
  s.accel = Vec3(r.accel[0], r.accel[1], r.accel[2]);
  return s;
}

}  // namespace irbl::hal::livox
