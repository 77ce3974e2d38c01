#include "fault_spec.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

#include "irbl/config/rate_groups.hpp"

namespace irbl::app {
namespace {

constexpr std::array<std::pair<std::string_view, FaultKind>, 16> kKinds{{
    {"lidar-silent", FaultKind::kLidarSilent},
    {"lidar-loss", FaultKind::kLidarLoss},
    {"lidar-burst", FaultKind::kLidarBurst},
    {"lidar-reorder", FaultKind::kLidarReorder},
    {"lidar-duplicate", FaultKind::kLidarDuplicate},
    {"lidar-corrupt", FaultKind::kLidarCorrupt},
    {"imu-silent", FaultKind::kImuSilent},
    {"odometry-silent", FaultKind::kOdometrySilent},
    {"odometry-nan", FaultKind::kOdometryNan},
    {"odometry-jump", FaultKind::kOdometryJump},
    {"odometry-stale", FaultKind::kOdometryStale},
    {"odometry-rate", FaultKind::kOdometryRate},
    {"odometry-corrupt", FaultKind::kOdometryCorrupt},
    {"odometry-duplicate", FaultKind::kOdometryDuplicate},
    {"esc-silent", FaultKind::kEscSilent},
    {"overrun", FaultKind::kOverrun},
}};

/// Kinds whose /VALUE is a rate in (0, 1].
bool takes_rate(FaultKind k) {
  switch (k) {
    case FaultKind::kLidarLoss:
    case FaultKind::kLidarBurst:
    case FaultKind::kLidarReorder:
    case FaultKind::kLidarDuplicate:
    case FaultKind::kLidarCorrupt:
    case FaultKind::kOdometryCorrupt:
    case FaultKind::kOdometryDuplicate:
      return true;
    default:
      return false;
  }
}

bool parse_number(std::string_view s, double& out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size() && std::isfinite(out);
}

}  // namespace

const char* to_string(FaultKind k) {
  for (const auto& [name, kind] : kKinds) {
    if (kind == k) return name.data();
  }
  return "?";
}

std::string parse_fault_spec(std::string_view text, FaultSpec& out) {
  FaultSpec f;
  f.text = std::string(text);
  const std::string where = "--fault '" + f.text + "': ";
  const std::size_t at = text.find('@');
  if (at == std::string_view::npos) return where + "expected KIND@START[+DURATION][/RATE]";
  std::string_view kind = text.substr(0, at);
  std::string_view rest = text.substr(at + 1);
  std::string_view rate_text;
  const std::size_t slash = rest.find('/');
  const bool has_rate = slash != std::string_view::npos;
  if (has_rate) {
    rate_text = rest.substr(slash + 1);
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
  bool found = false;
  for (const auto& [name, k] : kKinds) {
    if (name == kind) {
      f.kind = k;
      found = true;
    }
  }
  if (!found || (f.kind == FaultKind::kOverrun && f.group.empty())) {
    return where + "unknown fault '" + std::string(kind) + "' (irbl-flight --help lists them)";
  }
  if (!parse_number(rest, f.start_s) || f.start_s < 0.0) return where + "START must be seconds >= 0";
  if (has_duration && (!parse_number(duration_text, f.duration_s) || f.duration_s <= 0.0)) {
    return where + "DURATION must be seconds > 0";
  }
  if (takes_rate(f.kind)) {
    if (!parse_number(rate_text, f.rate) || f.rate <= 0.0 || f.rate > 1.0) {
      return where + std::string(kind) + " needs /RATE in (0, 1]";
    }
  } else if (f.kind == FaultKind::kOdometryJump) {
    if (!parse_number(rate_text, f.rate) || f.rate == 0.0 || std::fabs(f.rate) > 1000.0) {
      return where + "odometry-jump needs /METRES, non-zero, at most 1000";
    }
  } else if (f.kind == FaultKind::kOdometryStale) {
    if (!parse_number(rate_text, f.rate) || f.rate <= 0.0 || f.rate > 3600.0) {
      return where + "odometry-stale needs /SECONDS in (0, 3600]";
    }
  } else if (f.kind == FaultKind::kOdometryRate) {
    if (!parse_number(rate_text, f.rate) || f.rate <= 0.0 || f.rate > 10000.0) {
      return where + "odometry-rate needs /HZ in (0, 10000]";
    }
  } else if (f.kind == FaultKind::kOverrun) {
    f.rate = 2.0;
    if (has_rate && (!parse_number(rate_text, f.rate) || f.rate <= 0.0 || f.rate > 1000.0)) {
      return where + "overrun RATE is the cycle's length in periods, in (0, 1000]";
    }
  } else if (f.kind == FaultKind::kEscSilent && has_rate) {
    double m = 0.0;
    if (!parse_number(rate_text, m) || m < 0.0 || m > 7.0 || m != std::floor(m)) {
      return where + "esc-silent/M takes a motor index 0..7";
    }
    f.motor = static_cast<int>(m);
  } else if (has_rate) {
    return where + "this fault takes no /RATE";
  }
  out = std::move(f);
  return {};
}

}  // namespace irbl::app
