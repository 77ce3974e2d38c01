#pragma once
// FailsafeMonitor: the executive's watchdog logic, pure and deterministic so it is tested without
// threads. It watches rate-group deadline misses and sensor silence, and moves the vehicle mode
// Nominal -> Hover -> Land -> Landed. A failsafe is latched: once out of Nominal the vehicle does
// not resume the mission by itself (a flight stack never "un-failsafes" on a flaky sensor).
#include <array>
#include <cstdint>

#include "irbl/support/ring_buffer.hpp"

namespace irbl::pipeline {

enum class VehicleMode : std::uint8_t { kNominal = 0, kHover, kLand, kLanded };
enum class FailsafeReason : std::uint8_t {
  kNone = 0,
  kDeadlineMisses,  ///< a rate group missed too many deadlines in a row
  kLidarSilent,
  kImuSilent,
  kOdometrySilent,
  kEscSilent,
  kCommanded,       ///< operator/test request
  kSensorFault,     ///< a sensor reported bad data (odometry jump or NaN); source = Sensor index
};

const char* to_string(VehicleMode m);
const char* to_string(FailsafeReason r);

struct FailsafeEvent {
  std::int64_t stamp_ns = 0;
  VehicleMode mode = VehicleMode::kNominal;  ///< mode entered
  FailsafeReason reason = FailsafeReason::kNone;
  std::uint8_t source = 0;                   ///< rate group index or sensor index
};

struct FailsafeConfig {
  std::uint32_t max_consecutive_misses = 5;   ///< per rate group
  std::int64_t lidar_silence_ns = 500'000'000;
  std::int64_t imu_silence_ns = 50'000'000;
  std::int64_t odometry_silence_ns = 300'000'000;
  std::int64_t esc_silence_ns = 200'000'000;
  std::int64_t hover_before_land_ns = 3'000'000'000;
  std::int64_t land_duration_ns = 10'000'000'000;  ///< after this in Land the vehicle counts as landed
};

enum class Sensor : std::uint8_t { kLidar = 0, kImu, kOdometry, kEsc, kCount };

class FailsafeMonitor {
 public:
  static constexpr std::size_t kMaxGroups = 8;
  static constexpr std::size_t kEventLog = 32;

  explicit FailsafeMonitor(const FailsafeConfig& cfg = {}) : cfg_(cfg) {}

  /// A rate group finished a cycle; `deadline_missed` when it overran its period or budget.
  void on_group_cycle(std::size_t group, bool deadline_missed, std::int64_t now_ns);
  /// The executive's running count of consecutive missed deadlines of a group (polled from a
  /// faster group: the count only changes when the watched group runs).
  void on_group_misses(std::size_t group, std::uint32_t consecutive_misses, std::int64_t now_ns);
  /// A sensor produced data at `stamp_ns`. Sensors never heard from are not watched until
  /// arm() (then silence counts from the arm time).
  void on_sensor(Sensor s, std::int64_t stamp_ns);
  /// A sensor delivered data that must not be used (e.g. an odometry jump or NaN): hover, like
  /// silence, at once.
  void on_sensor_fault(Sensor s, std::int64_t now_ns);
  /// Starts watching every sensor from now.
  void arm(std::int64_t now_ns);
  /// Force a failsafe (operator command, preflight failure).
  void command_failsafe(std::int64_t now_ns);
  /// Advances timers; call once per attitude cycle.
  VehicleMode update(std::int64_t now_ns);

  [[nodiscard]] VehicleMode mode() const { return mode_; }
  [[nodiscard]] const RingBuffer<FailsafeEvent, kEventLog>& events() const { return events_; }
  [[nodiscard]] std::uint64_t events_total() const { return events_total_; }

 private:
  void enter(VehicleMode m, FailsafeReason r, std::uint8_t source, std::int64_t now_ns);

  FailsafeConfig cfg_;
  VehicleMode mode_ = VehicleMode::kNominal;
  std::int64_t mode_since_ns_ = 0;
  bool armed_ = false;
  std::array<std::uint32_t, kMaxGroups> consecutive_misses_{};
  std::array<std::int64_t, static_cast<std::size_t>(Sensor::kCount)> last_seen_{};
  RingBuffer<FailsafeEvent, kEventLog> events_;
  std::uint64_t events_total_ = 0;
};

}  // namespace irbl::pipeline
