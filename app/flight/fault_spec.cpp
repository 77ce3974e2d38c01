#include "fault_spec.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

#include "irbl/config/rate_groups.hpp"

namespace irbl::app {
namespace {

/// What a kind's /VALUE is: absent, optional or required, and its range.
struct ValueRule {
  enum class Need : std::uint8_t { kNone, kOptional, kRequired };
  Need need = Need::kNone;
  double lo = 0.0;          ///< lo < v (lo <= v when lo_closed)
  double hi = 0.0;          ///< v <= hi
  bool lo_closed = false;
  bool signed_nonzero = false;  ///< |v| in (0, hi]: a signed amount
  bool integer = false;
  double fallback = 0.0;    ///< kOptional: the value without /VALUE
  std::string_view placeholder;  ///< for the help text
  std::string_view error;   ///< follows the kind's name in the message for a bad value
};

enum class DurationRule : std::uint8_t { kOptional, kRequired, kForbidden };

struct KindEntry {
  std::string_view name;
  FaultKind kind;
  ValueRule value;
  DurationRule duration = DurationRule::kOptional;
  FaultExecutive executive = FaultExecutive::kAny;
  std::string_view help;
};

using Need = ValueRule::Need;
constexpr ValueRule kNoValue{};
constexpr ValueRule kRate{Need::kRequired, 0.0, 1.0, false, false, false, 0.0, "RATE", " needs /RATE in (0, 1]"};

// Every kind, its value and duration rules, its executive and its help line: the parser, the
// injector's checks and --help read this one table.
constexpr std::array<KindEntry, 20> kKinds{{
    {"lidar-silent", FaultKind::kLidarSilent, kNoValue, DurationRule::kOptional, FaultExecutive::kAny,
     "the LiDAR stops (resumes after DURATION)"},
    {"lidar-loss", FaultKind::kLidarLoss, kRate, DurationRule::kOptional, FaultExecutive::kAny,
     "LiDAR datagrams lost at RATE, independently"},
    {"lidar-burst", FaultKind::kLidarBurst, kRate, DurationRule::kOptional, FaultExecutive::kAny,
     "the same fraction lost in bursts of 20 datagrams"},
    {"lidar-reorder", FaultKind::kLidarReorder, kRate, DurationRule::kOptional, FaultExecutive::kAny,
     "LiDAR datagrams held back behind the next"},
    {"lidar-duplicate", FaultKind::kLidarDuplicate, kRate, DurationRule::kOptional, FaultExecutive::kAny,
     "LiDAR datagrams delivered twice"},
    {"lidar-corrupt", FaultKind::kLidarCorrupt, kRate, DurationRule::kOptional, FaultExecutive::kAny,
     "LiDAR datagrams with a flipped byte"},
    {"imu-silent", FaultKind::kImuSilent, kNoValue, DurationRule::kOptional, FaultExecutive::kAny, "the IMU stops"},
    {"odometry-silent", FaultKind::kOdometrySilent, kNoValue, DurationRule::kOptional, FaultExecutive::kAny,
     "the odometry stops"},
    {"odometry-nan", FaultKind::kOdometryNan, kNoValue, DurationRule::kOptional, FaultExecutive::kAny,
     "NaN positions (a diverged estimator)"},
    {"odometry-jump", FaultKind::kOdometryJump,
     {Need::kRequired, 0.0, 1000.0, false, true, false, 0.0, "METRES", " needs /METRES, non-zero, at most 1000"},
     DurationRule::kOptional, FaultExecutive::kAny, "the estimate jumps METRES and stays there"},
    {"odometry-stale", FaultKind::kOdometryStale,
     {Need::kRequired, 0.0, 3600.0, false, false, false, 0.0, "SECONDS", " needs /SECONDS in (0, 3600]"},
     DurationRule::kOptional, FaultExecutive::kAny, "odometry stamps SECONDS old at arrival"},
    {"odometry-rate", FaultKind::kOdometryRate,
     {Need::kRequired, 0.0, 10000.0, false, false, false, 0.0, "HZ", " needs /HZ in (0, 10000]"},
     DurationRule::kOptional, FaultExecutive::kAny, "at most HZ odometry messages per second"},
    {"odometry-corrupt", FaultKind::kOdometryCorrupt, kRate, DurationRule::kOptional, FaultExecutive::kAny,
     "odometry datagrams with a flipped byte"},
    {"odometry-duplicate", FaultKind::kOdometryDuplicate, kRate, DurationRule::kOptional, FaultExecutive::kAny,
     "odometry datagrams delivered twice"},
    {"esc-silent", FaultKind::kEscSilent,
     {Need::kOptional, 0.0, 7.0, true, false, true, -1.0, "MOTOR", "/M takes a motor index 0..7"},
     DurationRule::kOptional, FaultExecutive::kAny, "ESC telemetry lost (MOTOR's only); the motors still spin"},
    {"overrun", FaultKind::kOverrun,
     {Need::kOptional, 0.0, 1000.0, false, false, false, 2.0, "PERIODS",
      " RATE is the cycle's length in periods, in (0, 1000]"},
     DurationRule::kOptional, FaultExecutive::kLockstepOnly,
     "every cycle of GROUP (map, cell, position, attitude) runs PERIODS periods (default 2)"},
    {"can-bus-off", FaultKind::kCanBusOff, kNoValue, DurationRule::kOptional, FaultExecutive::kAny,
     "the CAN controller is bus-off, no frame in or out, until it restarts after DURATION"},
    {"can-enobufs", FaultKind::kCanEnobufs, kRate, DurationRule::kOptional, FaultExecutive::kAny,
     "CAN writes fail with ENOBUFS (kernel queue full) at RATE"},
    {"clock-step", FaultKind::kClockStep,
     {Need::kRequired, 0.0, 86400.0, false, true, false, 0.0, "SECONDS",
      " needs /SECONDS, non-zero (+ forward, - backward), at most 86400"},
     DurationRule::kForbidden, FaultExecutive::kAny,
     "the sensors' clock (LiDAR and odometry stamps) steps by SECONDS and stays stepped"},
    {"cpu-hog", FaultKind::kCpuHog, kNoValue, DurationRule::kRequired, FaultExecutive::kRealTimeOnly,
     "a SCHED_FIFO thread above the flight groups, on their CPU, spins for DURATION (at most 10 s)"},
}};

constexpr double kMaxHogSeconds = 10.0;

const KindEntry* find_kind(FaultKind k) {
  for (const KindEntry& e : kKinds) {
    if (e.kind == k) return &e;
  }
  return nullptr;
}

bool parse_number(std::string_view s, double& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size() && std::isfinite(out);
}

bool in_range(const ValueRule& r, double v) {
  if (r.integer && v != std::floor(v)) return false;
  if (r.signed_nonzero) return v != 0.0 && std::fabs(v) <= r.hi;
  return (r.lo_closed ? v >= r.lo : v > r.lo) && v <= r.hi;
}

}  // namespace

const char* to_string(FaultKind k) {
  const KindEntry* e = find_kind(k);
  return e ? e->name.data() : "?";
}

FaultExecutive fault_executive(FaultKind k) {
  const KindEntry* e = find_kind(k);
  return e ? e->executive : FaultExecutive::kAny;
}

std::string fault_kinds_help() {
  std::string out;
  for (const KindEntry& e : kKinds) {
    // Appended piecewise: GCC 12 at -O3 misreads operator+ chains on strings (-Wrestrict).
    std::string head(e.name);
    if (e.kind == FaultKind::kOverrun) head += "-GROUP";
    if (e.value.need != Need::kNone) {
      head += e.value.need == Need::kOptional ? "[/" : "/";
      head += e.value.placeholder;
      if (e.value.need == Need::kOptional) head += "]";
    }
    if (e.duration == DurationRule::kRequired) head += " +DURATION";
    if (e.duration == DurationRule::kForbidden) head += " (no DURATION)";
    if (head.size() < 34) head.resize(34, ' ');
    if (!out.empty()) out += "\n";
    out += "  ";
    out += head;
    out += " ";
    out += e.help;
    if (e.executive == FaultExecutive::kLockstepOnly) out += " [--lockstep]";
    if (e.executive == FaultExecutive::kRealTimeOnly) out += " [real time]";
  }
  return out;
}

std::string parse_fault_spec(std::string_view text, FaultSpec& out) {
  FaultSpec f;
  f.text = std::string(text);
  const std::string where = "--fault '" + f.text + "': ";
  const std::size_t at = text.find('@');
  if (at == std::string_view::npos) return where + "expected KIND@START[+DURATION][/VALUE]";
  std::string_view kind = text.substr(0, at);
  std::string_view rest = text.substr(at + 1);
  std::string_view value_text;
  const std::size_t slash = rest.find('/');
  const bool has_value = slash != std::string_view::npos;
  if (has_value) {
    value_text = rest.substr(slash + 1);
    rest = rest.substr(0, slash);
  }
  std::string_view duration_text;
  const std::size_t plus = rest.find('+');
  const bool has_duration = plus != std::string_view::npos;
  if (has_duration) {
    duration_text = rest.substr(plus + 1);
    rest = rest.substr(0, plus);
  }
  if (kind.starts_with("overrun-")) {
    f.group = std::string(kind.substr(8));
    bool known = false;
    for (const rates::GroupEntry& g : rates::kGroups) known = known || g.name == f.group;
    if (!known) return where + "no rate group '" + f.group + "' (map, cell, position, attitude)";
    kind = "overrun";
  }
  const KindEntry* entry = nullptr;
  for (const KindEntry& e : kKinds) {
    if (e.name == kind) entry = &e;
  }
  if (entry == nullptr || (entry->kind == FaultKind::kOverrun && f.group.empty())) {
    return where + "unknown fault '" + std::string(kind) + "' (irbl-flight --help lists them)";
  }
  f.kind = entry->kind;
  if (!parse_number(rest, f.start_s) || f.start_s < 0.0) return where + "START must be seconds >= 0";
  if (has_duration && (!parse_number(duration_text, f.duration_s) || f.duration_s <= 0.0)) {
    return where + "DURATION must be seconds > 0";
  }
  if (entry->duration == DurationRule::kForbidden && has_duration) {
    return where + std::string(kind) + " is a step: it takes no +DURATION";
  }
  if (entry->duration == DurationRule::kRequired &&
      (!has_duration || (f.kind == FaultKind::kCpuHog && f.duration_s > kMaxHogSeconds))) {
    return where + std::string(kind) + " needs +DURATION, at most 10 s";
  }
  const ValueRule& v = entry->value;
  if (v.need == Need::kNone) {
    if (has_value) return where + "this fault takes no /VALUE";
  } else if (has_value || v.need == Need::kRequired) {
    if (!parse_number(value_text, f.rate) || !in_range(v, f.rate)) return where + std::string(kind) + std::string(v.error);
  } else {
    f.rate = v.fallback;
  }
  if (f.kind == FaultKind::kEscSilent) {
    f.motor = has_value ? static_cast<int>(f.rate) : -1;
    f.rate = 0.0;
  }
  out = std::move(f);
  return {};
}

}  // namespace irbl::app
