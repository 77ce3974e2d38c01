#pragma once
// irbl-sim run --trace FILE: one CSV row per robot per sensing window (100 ms) with what the
// pipeline decided: the A* path's moving waypoint, the cell's centroids and p^D, the eq. (5)/(7)
// rule states and the cell's flags. For tracing why a run detours or stalls; plain text, written
// from the simulator's main thread (StepRecorder), so it never touches the robots' RT step.
#include <cstdio>
#include <memory>
#include <string>

#include "step_recorder.hpp"

namespace irbl::simulator {

class TraceRecorder final : public StepRecorder {
 public:
  /// nullptr and *error set when the file cannot be opened.
  static std::unique_ptr<TraceRecorder> open(const std::string& path, std::string* error);
  ~TraceRecorder() override;
  /// Closes the file; false and *error set when a write or the close failed (disk full, ...).
  bool finish(std::string* error);
  TraceRecorder(const TraceRecorder&) = delete;
  TraceRecorder& operator=(const TraceRecorder&) = delete;
  void on_window(std::size_t robot, std::int64_t t0_ns, const RobotRecord& r) override;

 private:
  explicit TraceRecorder(std::FILE* f) : f_(f) {}
  std::FILE* f_;
};

}  // namespace irbl::simulator
