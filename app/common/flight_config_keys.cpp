#include "flight_config_keys.hpp"

#define TOML_HEADER_ONLY 1  // Debian's toml++ is host-only as a library; header mode cross-builds
#define TOML_EXCEPTIONS 0
#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <sstream>
#include <string_view>
#include <variant>

namespace irbl::app {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxDurationMs = 1e9;  // 11.6 days: far beyond any flight, far inside int64 ns

template <class T>
using Ref = T& (*)(FlightConfig&);
/// A duration in ms in the file, int64 ns in the config.
struct DurationMs {
  Ref<std::int64_t> ns;
};
/// A key with its own reading and printing (presets, enums, arrays).
struct Custom {
  std::string (*read)(const toml::node& n, FlightConfig& c);  ///< "" or the reason
  std::string (*show)(const FlightConfig& c);
  std::string_view type;
};
using Binding = std::variant<Ref<double>, Ref<int>, Ref<std::size_t>, Ref<bool>, Ref<std::string>, Ref<Vec3>,
                             DurationMs, Custom>;

/// Closed or open interval; the default is "any value".
struct Range {
  double min = -kInf, max = kInf;
  bool min_open = false, max_open = false;
  [[nodiscard]] bool any() const { return min == -kInf && max == kInf; }
  [[nodiscard]] bool holds(double v) const {
    return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
};
constexpr Range in(double lo, double hi) { return {lo, hi, false, false}; }
constexpr Range above(double lo, double hi = kInf) { return {lo, hi, true, false}; }  // (lo, hi]
constexpr Range at_least(double lo) { return {lo, kInf, false, false}; }

struct Key {
  std::string_view name;
  Binding bind;
  Range range;
  std::string_view doc;
};

struct Section {
  std::string_view name;  ///< "cell", "rates.attitude", ...
  std::span<const Key> keys;
};

#define IRBL_KEY(key, member, range, doc) \
  Key { key, Binding{+[](FlightConfig& c) -> decltype((c.member)) { return c.member; }}, range, doc }
#define IRBL_MS(key, member, range, doc) \
  Key { key, Binding{DurationMs{+[](FlightConfig& c) -> std::int64_t& { return c.member; }}}, range, doc }

std::string fmt(double v) {
  char b[40];
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {
    std::snprintf(b, sizeof b, "%.0f", v);  // whole numbers in full: 1000000, not 1e+06
  } else {
    std::snprintf(b, sizeof b, "%g", v);
  }
  return b;
}

std::string show_vec3(const Vec3& v) {
  // Appended piecewise: GCC 12's -Wrestrict misfires on "literal" + std::string at -O3 (cross builds).
  std::string s = "[";
  s += fmt(v.x());
  s += ", ";
  s += fmt(v.y());
  s += ", ";
  s += fmt(v.z());
  s += "]";
  return s;
}

bool read_vec3(const toml::node& n, Vec3& v) {
  const toml::array* a = n.as_array();
  if (!a || a->size() != 3) return false;
  Vec3 out;
  for (std::size_t i = 0; i < 3; ++i) {
    auto d = (*a)[i].value<double>();
    if (!d) return false;
    out[static_cast<Eigen::Index>(i)] = *d;
  }
  v = out;
  return true;
}

// ---- the keys that are not one plain value ---------------------------------------------------------
std::string read_fov(const toml::node& n, FlightConfig& c) {
  cell::FieldOfView& f = c.cell_params.fov;
  if (auto s = n.value<std::string>()) {
    if (*s == "lim") f = cell::FieldOfView::lim();
    else if (*s == "half") f = cell::FieldOfView::half();
    else if (*s == "full") f = cell::FieldOfView::full();
    else if (*s == "2d") f = cell::FieldOfView::planar_2d();
    else return "must be lim, half, full, 2d or [fx, fz, fa] (got \"" + *s + "\")";
    return {};
  }
  Vec3 v;
  if (!read_vec3(n, v)) return "must be lim, half, full, 2d or an array of 3 numbers [fx, fz, fa]";
  f = cell::FieldOfView{v.x(), v.y(), v.z()};
  return {};
}
std::string show_fov(const FlightConfig& c) {
  const cell::FieldOfView& f = c.cell_params.fov;
  return show_vec3(Vec3(f.fx_deg, f.fz_deg, f.fa_deg)) + " (half)";
}
std::string read_mode(const toml::node& n, FlightConfig& c) {
  auto s = n.value<std::string>();
  if (s && *s == "irbl") c.cell_params.mode = cell::CellMode::kIrbl3D;
  else if (s && *s == "rbl2d") c.cell_params.mode = cell::CellMode::kRbl2D;
  else return "must be \"irbl\" or \"rbl2d\"";
  return {};
}
std::string show_mode(const FlightConfig& c) {
  return c.cell_params.mode == cell::CellMode::kRbl2D ? "\"rbl2d\"" : "\"irbl\"";
}
std::string read_esc_index(const toml::node& n, FlightConfig& c) {
  std::array<int, 8>& idx = c.esc.esc_index;
  const toml::array* a = n.as_array();
  if (!a || a->size() > idx.size()) return "must be an array of at most 8 integers";
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto v = (*a)[i].value<std::int64_t>();
    if (!v) return "must be an array of integers";
    if (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max()) return "entry out of range";
    idx[i] = static_cast<int>(*v);  // no wrap-around: checked above
  }
  return {};
}
std::string show_esc_index(const FlightConfig& c) {
  std::string s = "[";
  for (std::size_t i = 0; i < c.esc.esc_index.size(); ++i) s += (i ? ", " : "") + std::to_string(c.esc.esc_index[i]);
  return s + "]";
}
std::string read_misses(const toml::node& n, FlightConfig& c) {
  auto v = n.value<std::int64_t>();
  if (!v) return "must be an integer";
  if (*v < 1 || *v > 1000) return "must be in [1, 1000]";
  c.failsafe.max_consecutive_misses = static_cast<std::uint32_t>(*v);
  return {};
}
std::string show_misses(const FlightConfig& c) { return std::to_string(c.failsafe.max_consecutive_misses); }
std::string read_goal(const toml::node& n, FlightConfig& c) {
  if (!read_vec3(n, c.goal)) return "must be an array of 3 numbers";
  c.goal_set = true;
  return {};
}
std::string show_goal(const FlightConfig& c) { return show_vec3(c.goal) + " (unset: --goal)"; }

// ---- the tables ------------------------------------------------------------------------------------
#define IRBL_RATES(group)                                                                                     \
  IRBL_KEY("rate_hz", group.rate_hz, above(0, 2000), "task rate (Hz)"),                                       \
      IRBL_KEY("budget_us", group.budget_us, above(0), "execution budget per run (us, at most the period)"), \
      IRBL_KEY("priority", group.priority, in(0, 99), "SCHED_FIFO priority where permitted (0: normal)"),     \
      IRBL_KEY("cpu", group.cpu, in(-1, 1023), "pinned CPU (-1: any)")

const Key kAttitude[] = {IRBL_RATES(attitude)};
const Key kPosition[] = {IRBL_RATES(position)};
const Key kCellRate[] = {IRBL_RATES(cell)};
const Key kMapRate[] = {IRBL_RATES(map)};
const Key kPlanner[] = {IRBL_RATES(planner)};

const Key kCell[] = {
    IRBL_KEY("d_u", cell_params.d_u, {}, "eq. (6): margin between c_B and the boundary of B (m)"),
    IRBL_KEY("beta_d", cell_params.beta_d, {}, "eq. (5): nominal spreading factor beta^D"),
    IRBL_KEY("cwvd_epsilon", cell_params.cwvd_epsilon, {}, "eqs. (1)-(3): epsilon (<= 0.5 for disjoint cells)"),
    IRBL_KEY("rotation_offset", cell_params.rotation_offset, {}, "eq. (7): varepsilon (rad)"),
    IRBL_KEY("rotate_counter_clockwise", cell_params.rotate_counter_clockwise, {}, "eq. (7): the shared sense of R"),
    IRBL_KEY("d1", cell_params.d1, {}, "eq. (5) (m)"),
    IRBL_KEY("d2", cell_params.d2, {}, "eq. (5) (m)"),
    IRBL_KEY("d3", cell_params.d3, {}, "eq. (7) (m)"),
    IRBL_KEY("d4", cell_params.d4, {}, "eq. (7) (m)"),
    IRBL_KEY("r_s", cell_params.r_s, {}, "radius of the sensing ball S (m)"),
    IRBL_KEY("k_beta", cell_params.k_beta, {}, "eq. (5) gain (1/s)"),
    IRBL_KEY("k_wp", cell_params.k_wp, {}, "eq. (7) gain (1/s)"),
    IRBL_KEY("delta", cell_params.delta, {}, "robot radius delta (m)"),
    IRBL_KEY("obstacle_margin", cell_params.obstacle_margin, {}, "clearance to obstacle points beyond delta (m)"),
    IRBL_KEY("sample_spacing", cell_params.sample_spacing, {}, "grid spacing h of B's samples (m)"),
    IRBL_KEY("min_samples", cell_params.min_samples, {}, "refine h while B has fewer samples"),
    Key{"fov", Binding{Custom{read_fov, show_fov, "preset or [fx, fz, fa]"}}, {}, "field of view: lim, half, full, 2d or degrees"},
    Key{"mode", Binding{Custom{read_mode, show_mode, "string"}}, {}, "\"irbl\" (3D cell) or \"rbl2d\" (the planar baseline)"},
    IRBL_KEY("ciri_max_iterations", cell_params.ciri_max_iterations, {}, "CIRI outer iterations"),
    IRBL_KEY("ciri_min_volume_gain", cell_params.ciri_min_volume_gain, {}, "CIRI stops below this MVIE volume gain"),
    IRBL_KEY("ciri_line_seed", cell_params.ciri_line_seed, {}, "CIRI's first ellipsoid grown along the seeds"),
    IRBL_KEY("ciri_back_extent", cell_params.ciri_back_extent, {}, "how far behind p CIRI may inflate (m)"),
    IRBL_KEY("p_bar_reset_tolerance", cell_params.p_bar_reset_tolerance, {}, "eq. (7) reset: p_bar within this fraction"),
    IRBL_KEY("escape_clearance", cell_params.escape_clearance, {}, "obstacle escape: the clearance sought (m)"),
    IRBL_KEY("escape_max_step", cell_params.escape_max_step, {}, "obstacle escape: largest step of p^D (m)"),
    IRBL_KEY("hold_brake_lead", cell_params.hold_brake_lead, {}, "hold: braking lead of p^D (s)"),
    IRBL_KEY("neighbour_escape_reach", cell_params.neighbour_escape_reach, {}, "escape from a too-close neighbour (m)"),
    IRBL_KEY("unmet_step_cap", cell_params.unmet_step_cap, {}, "step cap when d_u cannot be met (m)"),
    IRBL_KEY("blind_neighbour_lead_s", blind_neighbour_lead_s, {}, "separation taken alone from a blind neighbour (s)"),
    IRBL_KEY("blind_neighbour_lead_max", blind_neighbour_lead_max, {}, "its upper bound (m)"),
    IRBL_KEY("blind_neighbour_margin_deg", blind_neighbour_margin_deg, {}, "band margin of a blind neighbour (deg)"),
};

const Key kLidar[] = {
    IRBL_KEY("pitch_deg", lidar.pitch_deg, in(-90, 90), "sensor pitch in the body (deg; f_a of the paper's FoV)"),
    IRBL_KEY("roll_deg", lidar.roll_deg, in(-180, 180), "sensor roll about body +x (deg; 180: upside down)"),
    IRBL_KEY("window_min_deg", lidar.window_min_deg, in(-90, 90), "sensor's vertical window, lower edge (deg)"),
    IRBL_KEY("window_max_deg", lidar.window_max_deg, in(-90, 90), "upper edge (deg)"),
    IRBL_KEY("cell_within_window", lidar.cell_within_window, {}, "W stays inside the elevations the window sees"),
    IRBL_KEY("offset", lidar.offset, {}, "sensor origin in the body frame (m)"),
    IRBL_KEY("host_ip", lidar.host_ip, {}, "our address on the LiDAR's network"),
    IRBL_KEY("sensor_ip", lidar.sensor_ip, {}, "the MID-360's address"),
    IRBL_KEY("multicast_group", lidar.multicast_group, {},
             "\"\" or a group (224.0.0.0/4) the points and IMU are streamed to, for a second consumer"),
    IRBL_KEY("point_port", lidar.point_port, in(1, 65535), "UDP port of the point datagrams"),
    IRBL_KEY("imu_port", lidar.imu_port, in(1, 65535), "UDP port of the IMU datagrams"),
    IRBL_KEY("control_port", lidar.control_port, in(1, 65535), "UDP port of the control frames"),
    IRBL_KEY("require_crc", lidar.require_crc, {}, "refuse point datagrams without a matching CRC-32"),
    IRBL_KEY("discovery_timeout_s", lidar.discovery_timeout_s, above(0, 120), "--hal linux: discovery wait (s)"),
};

const Key kOdometry[] = {
    IRBL_KEY("bind_ip", odometry.bind_ip, {}, "--hal linux: address the odometry messages arrive on (--odom-bind wins)"),
    IRBL_KEY("port", odometry.port, in(1, 65535), "their UDP port (--odom-port wins)"),
    IRBL_KEY("source_ip", odometry.source_ip, {}, "the only sender address taken (\"0.0.0.0\": any; preflight WARNs)"),
    IRBL_KEY("source_port", odometry.source_port, in(0, 65535), "the only sender port taken (0: any)"),
    IRBL_KEY("key_file", odometry.key_file, {},
             "HMAC-SHA256 key, 32 raw bytes, mode 0600: only signed messages are taken (\"\": none; preflight WARNs)"),
};

const Key kMap[] = {
    IRBL_KEY("early_stop_free_beams", map_early_stop_free_beams, {}, "stop a free beam at the first known cell"),
};

const Key kEsc[] = {
    IRBL_KEY("interface", esc.interface, {}, "SocketCAN interface of the ESC bus"),
    IRBL_KEY("motor_count", esc.motor_count, in(1, 8), "motors"),
    Key{"esc_index", Binding{Custom{read_esc_index, show_esc_index, "array of integers"}}, {},
        "DroneCAN RawCommand slot of motor i (0..19, no repeats)"},
    IRBL_KEY("node_id", esc.node_id, in(1, 127), "our DroneCAN node ID"),
};

const Key kFailsafe[] = {
    Key{"max_consecutive_misses", Binding{Custom{read_misses, show_misses, "integer"}}, {},
        "deadline misses in a row of a group before hover (1..1000)"},
    IRBL_MS("lidar_silence_ms", failsafe.lidar_silence_ns, in(0, kMaxDurationMs), "LiDAR silence before hover (ms)"),
    IRBL_MS("imu_silence_ms", failsafe.imu_silence_ns, in(0, kMaxDurationMs), "IMU silence before land (ms)"),
    IRBL_MS("odometry_silence_ms", failsafe.odometry_silence_ns, in(0, kMaxDurationMs), "odometry silence before hover (ms)"),
    IRBL_MS("esc_silence_ms", failsafe.esc_silence_ns, in(0, kMaxDurationMs), "ESC telemetry silence before land (ms)"),
    IRBL_MS("hover_before_land_ms", failsafe.hover_before_land_ns, in(0, kMaxDurationMs), "hover, then land (ms)"),
    IRBL_MS("land_duration_ms", failsafe.land_duration_ns, in(0, kMaxDurationMs), "land, then landed (motors idle) (ms)"),
};

const Key kMission[] = {
    Key{"goal", Binding{Custom{read_goal, show_goal, "array of 3 numbers"}}, {}, "--hal linux: the goal (m)"},
};

const Key kDeploy[] = {
    IRBL_KEY("lidar_interface", deploy.lidar_interface, {}, "Ethernet port of the LiDAR (holds lidar.host_ip)"),
    IRBL_KEY("can_bitrate", deploy.can_bitrate, in(10000, 1000000), "expected ESC bus bitrate (bit/s)"),
    IRBL_KEY("log_dir", deploy.log_dir, {}, "flight logs and timing reports (absolute path)"),
    IRBL_KEY("min_free_disk_mb", deploy.min_free_disk_mb, at_least(0), "preflight FAILs below this (MB)"),
    IRBL_KEY("discovery_timeout_s", deploy.discovery_timeout_s, above(0, 10), "preflight: discovery answer wait (s)"),
    IRBL_KEY("can_listen_s", deploy.can_listen_s, above(0, 10), "preflight: listening for ESC NodeStatus (s)"),
};

const Section kSections[] = {
    {"rates.attitude", kAttitude}, {"rates.position", kPosition}, {"rates.cell", kCellRate}, {"rates.map", kMapRate},
    {"rates.planner", kPlanner},   {"cell", kCell},               {"lidar", kLidar},        {"odometry", kOdometry},
    {"map", kMap},                 {"esc", kEsc},                 {"failsafe", kFailsafe},  {"mission", kMission},
    {"deploy", kDeploy},
};

#undef IRBL_RATES
#undef IRBL_MS
#undef IRBL_KEY

std::string type_of(const Binding& b) {
  struct V {
    std::string operator()(Ref<double>) const { return "number"; }
    std::string operator()(Ref<int>) const { return "integer"; }
    std::string operator()(Ref<std::size_t>) const { return "integer >= 0"; }
    std::string operator()(Ref<bool>) const { return "true/false"; }
    std::string operator()(Ref<std::string>) const { return "string"; }
    std::string operator()(Ref<Vec3>) const { return "array of 3 numbers"; }
    std::string operator()(DurationMs) const { return "number (ms)"; }
    std::string operator()(Custom c) const { return std::string(c.type); }
  };
  return std::visit(V{}, b);
}

std::string show(const Binding& b, const FlightConfig& cfg) {
  FlightConfig c = cfg;  // the accessors take a mutable config
  struct V {
    FlightConfig& c;
    std::string operator()(Ref<double> r) const { return fmt(r(c)); }
    std::string operator()(Ref<int> r) const { return std::to_string(r(c)); }
    std::string operator()(Ref<std::size_t> r) const { return std::to_string(r(c)); }
    std::string operator()(Ref<bool> r) const { return r(c) ? "true" : "false"; }
    std::string operator()(Ref<std::string> r) const { return "\"" + r(c) + "\""; }
    std::string operator()(Ref<Vec3> r) const { return show_vec3(r(c)); }
    std::string operator()(DurationMs d) const { return fmt(static_cast<double>(d.ns(c)) / 1e6); }
    std::string operator()(Custom x) const { return x.show(c); }
  };
  return std::visit(V{c}, b);
}

std::string show_range(const Range& r) {
  if (r.any()) return "";
  if (r.max == kInf) return std::string(r.min_open ? "> " : ">= ") + fmt(r.min);
  return std::string(r.min_open ? "(" : "[") + fmt(r.min) + ", " + fmt(r.max) + (r.max_open ? ")" : "]");
}

/// The numeric value a range is checked on (NaN for keys without one).
double numeric(const Binding& b, FlightConfig& c) {
  if (auto* r = std::get_if<Ref<double>>(&b)) return (*r)(c);
  if (auto* r = std::get_if<Ref<int>>(&b)) return (*r)(c);
  if (auto* r = std::get_if<Ref<std::size_t>>(&b)) return static_cast<double>((*r)(c));
  if (auto* d = std::get_if<DurationMs>(&b)) return static_cast<double>(d->ns(c)) / 1e6;
  return std::nan("");
}

/// Reads one key; "" or the reason (without the key).
std::string read_key(const Key& k, const toml::node& n, FlightConfig& c) {
  struct V {
    const toml::node& n;
    FlightConfig& c;
    std::string operator()(Ref<double> r) const {
      auto d = n.value<double>();
      if (!d) return "must be a number";
      r(c) = *d;
      return {};
    }
    std::string operator()(Ref<int> r) const {
      auto i = n.value<std::int64_t>();
      if (!i) return "must be an integer";
      // No wrap-around: 4294967376 must not pass as priority 80.
      if (*i < std::numeric_limits<int>::min() || *i > std::numeric_limits<int>::max()) return "out of range";
      r(c) = static_cast<int>(*i);
      return {};
    }
    std::string operator()(Ref<std::size_t> r) const {
      auto i = n.value<std::int64_t>();
      if (!i) return "must be an integer";
      if (*i < 0 || *i > std::numeric_limits<int>::max()) return "must be in [0, 2147483647]";
      r(c) = static_cast<std::size_t>(*i);
      return {};
    }
    std::string operator()(Ref<bool> r) const {
      auto b = n.value<bool>();
      if (!b) return "must be true or false";
      r(c) = *b;
      return {};
    }
    std::string operator()(Ref<std::string> r) const {
      auto s = n.value<std::string>();
      if (!s) return "must be a string";
      r(c) = *s;
      return {};
    }
    std::string operator()(Ref<Vec3> r) const { return read_vec3(n, r(c)) ? "" : "must be an array of 3 numbers"; }
    std::string operator()(DurationMs d) const {
      auto v = n.value<double>();
      if (!v) return "must be a number";
      // Converted to int64 ns: NaN, infinities and values past the range must be refused first.
      if (!(*v >= 0.0 && *v <= kMaxDurationMs)) return "must be a duration in [0, 1e9] ms";
      d.ns(c) = static_cast<std::int64_t>(*v * 1e6);
      return {};
    }
    std::string operator()(Custom x) const { return x.read(n, c); }
  };
  return std::visit(V{n, c}, k.bind);
}

std::string check_range(std::string_view section, const Key& k, FlightConfig& c) {
  if (k.range.any()) return {};
  const double v = numeric(k.bind, c);
  if (std::isnan(v) && std::holds_alternative<Custom>(k.bind)) return {};
  if (k.range.holds(v)) return {};
  return std::string(section) + "." + std::string(k.name) + ": must be " +
         (k.range.max == kInf ? show_range(k.range) : "in " + show_range(k.range)) + " (got " + fmt(v) + ")";
}

}  // namespace

std::string read_config_sections(const void* toml_root, FlightConfig& c) {
  const toml::table& root = *static_cast<const toml::table*>(toml_root);
  // Unknown sections first, then each section's unknown keys, then the values in table order.
  for (const auto& [name, node] : root) {
    const std::string_view n = name.str();
    bool known = n == "rates";
    for (const Section& s : kSections) known = known || s.name == n;
    if (!known) return std::string(n) + ": unknown key";
    if (n == "rates") {
      const toml::table* rt = node.as_table();
      if (!rt) return "rates: must be a table";
      for (const auto& [g, gnode] : *rt) {
        bool group = false;
        for (const Section& s : kSections) group = group || s.name == "rates." + std::string(g.str());
        if (!group) return "rates." + std::string(g.str()) + ": unknown key";
      }
    }
  }
  for (const Section& s : kSections) {
    const std::string prefix(s.name);
    const toml::node* node = s.name.starts_with("rates.")
                                 ? root["rates"][std::string(s.name.substr(6))].node()
                                 : root[std::string(s.name)].node();
    if (!node) continue;
    const toml::table* t = node->as_table();
    if (!t) return prefix + ": must be a table";
    for (const auto& [key, value] : *t) {
      bool known = false;
      for (const Key& k : s.keys) known = known || k.name == key.str();
      if (!known) return prefix + "." + std::string(key.str()) + ": unknown key";
    }
    for (const Key& k : s.keys) {
      const toml::node* n = t->get(k.name);
      if (!n) continue;
      if (std::string why = read_key(k, *n, c); !why.empty()) return prefix + "." + std::string(k.name) + ": " + why;
    }
  }
  return {};
}

std::string check_config_ranges(const FlightConfig& cfg) {
  FlightConfig c = cfg;
  for (const Section& s : kSections) {
    for (const Key& k : s.keys) {
      if (std::string e = check_range(s.name, k, c); !e.empty()) return e;
    }
  }
  return {};
}

std::string config_reference_markdown() {
  const FlightConfig defaults;
  std::ostringstream o;
  o << "# Flight configuration reference\n\n"
       "Generated by `irbl-flight --config-reference` from the key tables of "
       "`app/common/flight_config_keys.cpp`; `make config-reference` rewrites this file and a test checks it is "
       "current. Every key is optional (the default is used); an unknown key or section is an error, as is a "
       "value outside its range. `deploy/flight.toml` is the packaged example.\n";
  for (const Section& s : kSections) {
    o << "\n## [" << s.name << "]\n\n| key | type | default | range | meaning |\n|---|---|---|---|---|\n";
    for (const Key& k : s.keys) {
      o << "| `" << k.name << "` | " << type_of(k.bind) << " | `" << show(k.bind, defaults) << "` | "
        << show_range(k.range) << " | " << k.doc << " |\n";
    }
  }
  o << "\nBeyond the single keys: `rates.*.budget_us` at most the group's period; `rates.cell.rate_hz` equal to "
       "the cell's own rate; the cell parameters as `cell::CellParams::validate()` checks them; "
       "`lidar.window_min_deg` < `window_max_deg`, and with `cell_within_window` a window that sees some elevation "
       "at every azimuth; `esc.esc_index` entries in [0, 19] for the motors in use, none repeated; interface names "
       "of 1 to 15 characters; `deploy.log_dir` absolute; `mission.goal` finite; `odometry.bind_ip` and `source_ip` "
       "IPv4 addresses; `odometry.key_file` empty or absolute.\n";
  return o.str();
}

}  // namespace irbl::app
