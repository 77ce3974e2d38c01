#include "flight_stack.hpp"

#include <cmath>

namespace irbl::app {

std::string FlightStack::init(FlightBackend& backend, const FlightConfig& fc, const FlightLogSinks& log) {
  backend_ = &backend;
  fc_ = fc;
  log_ = log;
  const FlightMission mission = backend.mission();
  pipeline::PipelineConfig pc = pipeline_config(fc, mission.goal);
  pc.external_neighbours = mission.external_neighbours;
  pc.global_map.origin = mission.global_map_origin;
  pipe_ = std::make_unique<pipeline::RobotPipeline>(pc, sensor_mount(fc.lidar));
  if (const char* e = pipe_->configure_error()) return std::string("pipeline: ") + e;
  pipe_->commit_memory();  // every page written before the rate groups start, mlockall() or not
  failsafe_ = std::make_unique<pipeline::FailsafeMonitor>(fc.failsafe);
  return {};
}

bool FlightStack::wire(hal::Scheduler& sched) {
  if (!pipe_) return false;
  auto ns = [](double us) { return static_cast<std::int64_t>(us * 1e3); };
  auto period = [](const RateGroupSpec& g) { return static_cast<std::int64_t>(1e9 / g.rate_hz); };
  const std::array<const RateGroupSpec*, rates::kGroupCount> spec{&fc_.map, &fc_.cell, &fc_.position,
                                                                  &fc_.attitude};
  for (std::size_t i = 0; i < rates::kGroupCount; ++i) {
    const RateGroupSpec& g = *spec[i];
    // The planner shares the map thread: that group's budget holds both.
    const double budget_us = g.budget_us + (i == static_cast<std::size_t>(rates::GroupId::kMap) ? fc_.planner.budget_us : 0.0);
    groups_[i] = sched.add_group({rates::kGroups[i].name.data(), period(g), ns(budget_us), g.priority, g.cpu});
    if (groups_[i] < 0) return false;
  }
  // A motor command older than one attitude period plus the ESC bus latency is stale.
  const std::int64_t esc_deadline_ns = 2 * period(fc_.attitude);
  FlightBackend& b = *backend_;
  map_ = std::make_unique<MapTask>(*pipe_, b.lidar(), b.odometry(3), log_.map);
  plan_ = std::make_unique<PlanTask>(*pipe_, *map_);
  cell_ = std::make_unique<CellTask>(*pipe_, b.odometry(2), log_.cell);
  pos_ = std::make_unique<PositionTask>(*pipe_, b.odometry(1), state_);
  att_ = std::make_unique<AttitudeTask>(*pipe_, b, b.odometry(0), sched, *failsafe_, state_, log_.attitude,
                                        esc_deadline_ns);
  const auto planner_divider = static_cast<std::uint32_t>(std::lround(fc_.map.rate_hz / fc_.planner.rate_hz));
  auto g = [&](rates::GroupId id) { return groups_[static_cast<std::size_t>(id)]; };
  return sched.add_task(g(rates::GroupId::kMap), *map_, "map", 1, ns(fc_.map.budget_us)) &&
         sched.add_task(g(rates::GroupId::kMap), *plan_, "planner", planner_divider < 1 ? 1 : planner_divider,
                        ns(fc_.planner.budget_us)) &&
         sched.add_task(g(rates::GroupId::kCell), *cell_, "cell", 1, ns(fc_.cell.budget_us)) &&
         sched.add_task(g(rates::GroupId::kPosition), *pos_, "position", 1, ns(fc_.position.budget_us)) &&
         sched.add_task(g(rates::GroupId::kAttitude), *att_, "attitude", 1, ns(fc_.attitude.budget_us));
}

int FlightStack::group_index(std::string_view name) const {
  for (std::size_t i = 0; i < rates::kGroupCount; ++i) {
    if (rates::kGroups[i].name == name) return groups_[i];
  }
  return -1;
}

}  // namespace irbl::app
