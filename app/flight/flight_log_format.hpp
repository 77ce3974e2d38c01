#pragma once
// The flight log's record kinds and the name of each one's values[0..11], as data. The flight tasks
// (flight_tasks.hpp) fill a record by field name (log_field, resolved at compile time) and
// irbl-logconv prints the names as CSV columns (--kind NAME) and lists the table (--kinds). The file
// framing around the records is hal/include/irbl/hal/flight_log_format.hpp.
//
// LogRecord::seq counts each producer's records (the attitude task's kinds share one counter), so
// a gap in it is a record its ring dropped.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <type_traits>

#include "irbl/hal/log_sink.hpp"

namespace irbl::app {

enum class LogKind : std::uint16_t { kMap = 1, kCell = 2, kModeChange = 3, kMotors = 4 };

inline constexpr std::size_t kLogValueCount = std::extent_v<decltype(hal::LogRecord::values)>;

struct LogKindInfo {
  LogKind kind;
  std::string_view name;                                ///< the kind's name in irbl-logconv
  /// values[i]'s name; nullptr: unused (const char*, not string_view: GCC 12 cannot check a
  /// partly initialised string_view array at compile time).
  std::array<const char*, kLogValueCount> fields;
};

inline constexpr std::array<LogKindInfo, 4> kLogKinds{{
    // Each map step. overflow_*: steps so far in which that capacity of the map group overflowed
    // (pipeline/capacity_overflows.hpp).
    {LogKind::kMap,
     "map",
     {"points_in", "map_hits", "occupied_found", "markers", "overflow_scan_points", "overflow_marker_points",
      "overflow_marker_detections", "overflow_neighbour_tracks", "overflow_obstacle_points"}},
    // Each cell step: c_B, its projection onto W, the CellStatus, the sample count, beta, and the
    // cell's capacity overflows as above.
    {LogKind::kCell,
     "cell",
     {"c_b_x", "c_b_y", "c_b_z", "proj_w_x", "proj_w_y", "proj_w_z", "status", "samples", "beta",
      "overflow_cell_neighbours", "overflow_ciri_faces", "overflow_polytope_faces"}},
    // Each change of the vehicle mode: the new pipeline::VehicleMode.
    {LogKind::kModeChange, "mode_change", {"mode"}},
    // Every kMotorsLogPeriodNs on motor-level vehicles: the throttle sent to each motor (0..1), the
    // motor count, the vehicle mode. The densest record: it bounds how stale the log's end can be
    // after a crash.
    {LogKind::kMotors,
     "motors",
     {"throttle0", "throttle1", "throttle2", "throttle3", "throttle4", "throttle5", "throttle6", "throttle7",
      "motor_count", "mode"}},
}};

/// The table's entry for a record's kind; nullptr for a kind it does not know.
constexpr const LogKindInfo* find_log_kind(std::uint16_t kind) {
  for (const LogKindInfo& k : kLogKinds) {
    if (static_cast<std::uint16_t>(k.kind) == kind) return &k;
  }
  return nullptr;
}

/// The entry named `name`; nullptr when there is none.
constexpr const LogKindInfo* find_log_kind(std::string_view name) {
  for (const LogKindInfo& k : kLogKinds) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

/// Called only when log_field finds no such field: not constexpr, so the build fails there.
void log_field_not_in_table();

/// values[] index of `field` in records of `kind`. Compile time only: a name missing from the
/// table is a build error.
consteval std::size_t log_field(LogKind kind, std::string_view field) {
  for (const LogKindInfo& k : kLogKinds) {
    if (k.kind != kind) continue;
    for (std::size_t i = 0; i < k.fields.size() && k.fields[i]; ++i) {
      if (k.fields[i] == field) return i;
    }
  }
  log_field_not_in_table();
  return 0;
}

/// The table's own rules: one entry per kind, unique kind names, unique field names per kind,
/// and the used fields first (values[0..n-1]).
constexpr bool log_kinds_well_formed() {
  for (std::size_t a = 0; a < kLogKinds.size(); ++a) {
    if (kLogKinds[a].name.empty()) return false;
    for (std::size_t b = a + 1; b < kLogKinds.size(); ++b) {
      if (kLogKinds[a].kind == kLogKinds[b].kind || kLogKinds[a].name == kLogKinds[b].name) return false;
    }
    const auto& f = kLogKinds[a].fields;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (!f[i]) {
        for (std::size_t j = i; j < f.size(); ++j) {
          if (f[j]) return false;
        }
        break;
      }
      if (std::string_view(f[i]).empty()) return false;
      for (std::size_t j = i + 1; j < f.size() && f[j]; ++j) {
        if (std::string_view(f[i]) == f[j]) return false;
      }
    }
  }
  return true;
}
static_assert(log_kinds_well_formed(), "kLogKinds: duplicate kind or name, empty or duplicate field, or a gap");

/// Number of named fields of a kind (its columns in irbl-logconv --kind).
constexpr std::size_t log_field_count(const LogKindInfo& k) {
  std::size_t n = 0;
  while (n < k.fields.size() && k.fields[n]) ++n;
  return n;
}

}  // namespace irbl::app
