#pragma once
// One LiDAR return as the estimation code sees it: position (in whatever frame the caller works
// in: world after odometry, or sensor), Livox-scale reflectivity (0..150 diffuse, 151..255
// retro-reflective) and capture time.
#include <cstdint>

#include "irbl/geometry/types.hpp"

namespace irbl::estimation {

struct ScanPoint {
  Vec3 p = Vec3::Zero();
  double reflectivity = 0.0;
  std::int64_t t_ns = 0;
};

}  // namespace irbl::estimation
