#pragma once
// FlightStack: the per-robot pipeline, the failsafe monitor and the rate-group tasks of
// irbl-flight, wired onto any hal::Scheduler in the order of the rate-group table
// (config/rate_groups.hpp). The RT executive flies it in real time; the lockstep executive on
// simulated time, deterministically (SITL with --lockstep, the failsafe tests).
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "flight_backend.hpp"
#include "flight_config.hpp"
#include "flight_tasks.hpp"
#include "irbl/hal/log_sink.hpp"
#include "irbl/hal/scheduler.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"

namespace irbl::app {

/// The log channels of the recording groups (null: not logged).
struct FlightLogSinks {
  hal::LogSink* map = nullptr;
  hal::LogSink* cell = nullptr;
  hal::LogSink* attitude = nullptr;
};

class FlightStack {
 public:
  /// Builds the pipeline for the backend's mission. Empty on success, else the error.
  std::string init(FlightBackend& backend, const FlightConfig& fc, const FlightLogSinks& log = {});
  /// Adds the four rate groups (table order) and the five tasks to `sched`. False if it refuses.
  bool wire(hal::Scheduler& sched);

  /// Index of a group in the scheduler (after wire()), -1 for an unknown name.
  [[nodiscard]] int group_index(std::string_view name) const;
  [[nodiscard]] pipeline::RobotPipeline& pipeline() { return *pipe_; }
  [[nodiscard]] const pipeline::FailsafeMonitor& failsafe() const { return *failsafe_; }
  [[nodiscard]] FlightState& state() { return state_; }
  [[nodiscard]] std::uint64_t esc_commands_rejected() const { return att_ ? att_->esc_rejected : 0; }

 private:
  FlightBackend* backend_ = nullptr;
  FlightConfig fc_;
  FlightLogSinks log_;
  std::unique_ptr<pipeline::RobotPipeline> pipe_;
  std::unique_ptr<pipeline::FailsafeMonitor> failsafe_;
  FlightState state_;
  std::unique_ptr<MapTask> map_;
  std::unique_ptr<PlanTask> plan_;
  std::unique_ptr<CellTask> cell_;
  std::unique_ptr<PositionTask> pos_;
  std::unique_ptr<AttitudeTask> att_;
  std::array<int, rates::kGroupCount> groups_{-1, -1, -1, -1};
};

}  // namespace irbl::app
