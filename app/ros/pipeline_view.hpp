#pragma once
// C++20 side: reads a RobotPipeline's inspection accessors into the ROS-free RobotView (Fig. 6)
// after its steps ran (same thread, or after the step threads joined).
#include <cstddef>
#include <cstdint>

#include "fig6_view.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"

namespace irbl::rosapp {

/// W_i is the last cell step's samples of B that lie in the FoV at `pose` (decimated to at most
/// `max_w_points` by a fixed stride, for display).
RobotView view_of(const pipeline::RobotPipeline& pipe, const pipeline::PoseEstimate& pose, std::size_t robot,
                  std::int64_t stamp_ns, std::size_t max_w_points = 3000);

}  // namespace irbl::rosapp
