#include "fault_spec.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <utility>

#include "irbl/config/rate_groups.hpp"

namespace irbl::app {
namespace {

constexpr std::array<std::pair<std::string_view, FaultKind>, 7> kKinds{{
    {"lidar-silent", FaultKind::kLidarSilent},
    {"lidar-loss", FaultKind::kLidarLoss},
    {"imu-silent", FaultKind::kImuSilent},
    {"odometry-silent", FaultKind::kOdometrySilent},
    {"odometry-fault", FaultKind::kOdometryFault},
    {"esc-silent", FaultKind::kEscSilent},
    {"overrun", FaultKind::kOverrun},
}};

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
    return where + "unknown fault '" + std::string(kind) +
           "' (lidar-silent, lidar-loss, imu-silent, odometry-silent, odometry-fault, esc-silent, overrun-GROUP)";
  }
  if (!parse_number(rest, f.start_s) || f.start_s < 0.0) return where + "START must be seconds >= 0";
  if (has_duration && (!parse_number(duration_text, f.duration_s) || f.duration_s <= 0.0)) {
    return where + "DURATION must be seconds > 0";
  }
  if (f.kind == FaultKind::kLidarLoss) {
    if (!parse_number(rate_text, f.rate) || f.rate <= 0.0 || f.rate > 1.0) return where + "lidar-loss needs /RATE in (0, 1]";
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
