#pragma once
// Neighbour detections (other robots seen by the LiDAR's reflective-marker returns) as positions
// in the world frame. On the robot they come from the core's marker detector + tracker run on
// LiDAR frames; the simulator's --perfect-sensing mode gives ground truth through this interface.
#include <cstdint>

#include "irbl/config/capacities.hpp"
#include "irbl/geometry/types.hpp"
#include "irbl/support/static_vector.hpp"

namespace irbl::hal {

struct NeighbourDetection {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double radius = 0.0;
};

using NeighbourDetections = StaticVector<NeighbourDetection, cap::kMaxNeighbours>;

class NeighbourSource {
 public:
  virtual ~NeighbourSource() = default;
  /// Fills `out` with the current detections (cleared first); false when the source has no data.
  virtual bool current(std::int64_t now_ns, NeighbourDetections& out) = 0;
};

}  // namespace irbl::hal
