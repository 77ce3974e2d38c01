// PipelineConfig::validate(): the defaults pass; each group of fields it owns fails with its own
// message, and the pipeline built on such a config reports the same one and flies nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "irbl/pipeline/robot_pipeline.hpp"

namespace {

using irbl::pipeline::PipelineConfig;

TEST(PipelineConfig, DefaultsValidAndEachGroupNamed) {
  EXPECT_EQ(PipelineConfig{}.validate(), nullptr);
  const struct {
    std::function<void(PipelineConfig&)> spoil;
    const char* message;
  } cases[] = {
      {[](PipelineConfig& c) { c.cell.d_u = -1.0; }, "cell parameters invalid"},
      {[](PipelineConfig& c) { c.goal.x() = std::nan(""); }, "goal invalid"},
      {[](PipelineConfig& c) { c.closing_speed_bound = 60.0; }, "neighbour margin invalid"},
      {[](PipelineConfig& c) { c.sensor_elevation_min_deg = 60.0; }, "sensor window or blind coast invalid"},
      {[](PipelineConfig& c) { c.planner_floor_margin = 10.0; }, "planner altitude margins invalid"},
      {[](PipelineConfig& c) { c.cell_slab_min_half_height = 0.0; }, "cell slab half height invalid"},
      {[](PipelineConfig& c) { c.obstacle_query_motion = -1.0; }, "obstacle query motion allowance invalid"},
      {[](PipelineConfig& c) { c.landing_speed = 0.0; }, "failsafe landing speed or ground height invalid"},
      {[](PipelineConfig& c) { c.ground_z = INFINITY; }, "failsafe landing speed or ground height invalid"},
      {[](PipelineConfig& c) { c.odometry_dead_reckon_after_s = 0.0; }, "dead reckoning parameters invalid"},
      {[](PipelineConfig& c) { c.drag_per_mass.y() = -0.1; }, "dead reckoning parameters invalid"},
      {[](PipelineConfig& c) { c.drag_velocity_time_s = std::nan(""); }, "dead reckoning parameters invalid"},
  };
  for (const auto& cs : cases) {
    PipelineConfig c;
    cs.spoil(c);
    const char* e = c.validate();
    ASSERT_NE(e, nullptr) << cs.message;
    EXPECT_EQ(std::string(e), cs.message);
  }
  PipelineConfig bad;
  bad.landing_speed = -1.0;
  auto pipe = std::make_unique<irbl::pipeline::RobotPipeline>(bad, irbl::pipeline::SensorMount{});
  ASSERT_NE(pipe->configure_error(), nullptr);
  EXPECT_EQ(std::string(pipe->configure_error()), "failsafe landing speed or ground height invalid");
}

}  // namespace
