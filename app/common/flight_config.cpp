#include "flight_config.hpp"

#define TOML_HEADER_ONLY 1  // Debian's toml++ is host-only as a library; header mode cross-builds
#define TOML_EXCEPTIONS 0
#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>
#include <string_view>

namespace irbl::app {
namespace {

constexpr double kMaxDurationMs = 1e9;  // 11.6 days: far beyond any flight, far inside int64 ns

// Reads typed values from one TOML table and records the first error with its full key.
class Reader {
 public:
  Reader(const toml::table& t, std::string prefix, std::string& err) : t_(t), prefix_(std::move(prefix)), err_(err) {}

  void number(const char* key, double& v) {
    const toml::node* n = t_.get(key);
    if (!n || !err_.empty()) return;
    if (auto d = n->value<double>()) {
      v = *d;
    } else {
      fail(key, "must be a number");
    }
  }
  void integer(const char* key, int& v) {
    const toml::node* n = t_.get(key);
    if (!n || !err_.empty()) return;
    if (auto i = n->value<std::int64_t>()) {
      // No wrap-around: 4294967376 must not pass as priority 80.
      if (*i < std::numeric_limits<int>::min() || *i > std::numeric_limits<int>::max()) {
        return fail(key, "out of range");
      }
      v = static_cast<int>(*i);
    } else {
      fail(key, "must be an integer");
    }
  }
  void size(const char* key, std::size_t& v) {
    int i = static_cast<int>(v);
    integer(key, i);
    if (err_.empty() && t_.get(key)) {
      if (i < 0) {
        fail(key, "must be >= 0");
      } else {
        v = static_cast<std::size_t>(i);
      }
    }
  }
  void boolean(const char* key, bool& v) {
    const toml::node* n = t_.get(key);
    if (!n || !err_.empty()) return;
    if (auto b = n->value<bool>()) {
      v = *b;
    } else {
      fail(key, "must be true or false");
    }
  }
  void string(const char* key, std::string& v) {
    const toml::node* n = t_.get(key);
    if (!n || !err_.empty()) return;
    if (auto s = n->value<std::string>()) {
      v = *s;
    } else {
      fail(key, "must be a string");
    }
  }
  void vec3(const char* key, Vec3& v) {
    const toml::node* n = t_.get(key);
    if (!n || !err_.empty()) return;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) return fail(key, "must be an array of 3 numbers");
    for (std::size_t i = 0; i < 3; ++i) {
      auto d = (*a)[i].value<double>();
      if (!d) return fail(key, "must be an array of 3 numbers");
      v[static_cast<Eigen::Index>(i)] = *d;
    }
  }
  void ms(const char* key, std::int64_t& ns) {
    double v = static_cast<double>(ns) / 1e6;
    number(key, v);
    if (!err_.empty()) return;
    // Converted to int64 ns: NaN, infinities and values past the range must be refused first.
    if (!(v >= 0.0 && v <= kMaxDurationMs)) return fail(key, "must be a duration in [0, 1e9] ms");
    ns = static_cast<std::int64_t>(v * 1e6);
  }
  /// Keys not in `allowed` are errors.
  void only(std::initializer_list<const char*> allowed) {
    if (!err_.empty()) return;
    for (const auto& [k, node] : t_) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || k.str() == a;
      if (!ok) {
        err_ = prefix_ + std::string(k.str()) + ": unknown key";
        return;
      }
    }
  }
  void fail(const char* key, const std::string& why) {
    if (err_.empty()) err_ = prefix_ + key + ": " + why;
  }

 private:
  const toml::table& t_;
  std::string prefix_;
  std::string& err_;
};

void read_group(const toml::table& root, const char* name, RateGroupSpec& g, std::string& err) {
  const toml::table* t = root["rates"][name].as_table();
  if (!t) return;
  Reader r(*t, std::string("rates.") + name + ".", err);
  r.only({"rate_hz", "budget_us", "priority", "cpu"});
  r.number("rate_hz", g.rate_hz);
  r.number("budget_us", g.budget_us);
  r.integer("priority", g.priority);
  r.integer("cpu", g.cpu);
}

bool fov_preset(const std::string& s, cell::FieldOfView& f) {
  if (s == "lim") f = cell::FieldOfView::lim();
  else if (s == "half") f = cell::FieldOfView::half();
  else if (s == "full") f = cell::FieldOfView::full();
  else if (s == "2d") f = cell::FieldOfView::planar_2d();
  else return false;
  return true;
}

std::string parse_table(const toml::table& root, FlightConfig& c) {
  std::string err;
  Reader top(root, "", err);
  top.only({"rates", "cell", "lidar", "map", "esc", "failsafe", "mission", "deploy"});
  if (const toml::table* rates = root["rates"].as_table()) {
    Reader(*rates, "rates.", err).only({"attitude", "position", "cell", "map", "planner"});
  }
  read_group(root, "attitude", c.attitude, err);
  read_group(root, "position", c.position, err);
  read_group(root, "cell", c.cell, err);
  read_group(root, "map", c.map, err);
  read_group(root, "planner", c.planner, err);

  if (const toml::table* t = root["cell"].as_table()) {
    cell::CellParams& p = c.cell_params;
    Reader r(*t, "cell.", err);
    r.only({"d_u", "beta_d", "cwvd_epsilon", "rotation_offset", "rotate_counter_clockwise", "d1", "d2", "d3", "d4",
            "r_s", "k_beta", "k_wp", "delta", "obstacle_margin", "sample_spacing", "min_samples", "fov", "mode", "ciri_max_iterations",
            "ciri_min_volume_gain", "ciri_line_seed", "ciri_back_extent", "p_bar_reset_tolerance", "escape_clearance", "escape_max_step", "hold_brake_lead",
            "neighbour_escape_reach", "unmet_step_cap", "blind_neighbour_lead_s", "blind_neighbour_lead_max",
            "blind_neighbour_margin_deg"});
    r.number("d_u", p.d_u);
    r.number("beta_d", p.beta_d);
    r.number("cwvd_epsilon", p.cwvd_epsilon);
    r.number("rotation_offset", p.rotation_offset);
    r.boolean("rotate_counter_clockwise", p.rotate_counter_clockwise);
    r.number("d1", p.d1);
    r.number("d2", p.d2);
    r.number("d3", p.d3);
    r.number("d4", p.d4);
    r.number("r_s", p.r_s);
    r.number("k_beta", p.k_beta);
    r.number("k_wp", p.k_wp);
    r.number("delta", p.delta);
    r.number("obstacle_margin", p.obstacle_margin);
    r.number("sample_spacing", p.sample_spacing);
    r.size("min_samples", p.min_samples);
    r.size("ciri_max_iterations", p.ciri_max_iterations);
    r.number("ciri_min_volume_gain", p.ciri_min_volume_gain);
    r.boolean("ciri_line_seed", p.ciri_line_seed);
    r.number("ciri_back_extent", p.ciri_back_extent);
    r.number("p_bar_reset_tolerance", p.p_bar_reset_tolerance);
    r.number("escape_clearance", p.escape_clearance);
    r.number("escape_max_step", p.escape_max_step);
    r.number("hold_brake_lead", p.hold_brake_lead);
    r.number("neighbour_escape_reach", p.neighbour_escape_reach);
    r.number("unmet_step_cap", p.unmet_step_cap);
    r.number("blind_neighbour_lead_s", c.blind_neighbour_lead_s);
    r.number("blind_neighbour_lead_max", c.blind_neighbour_lead_max);
    r.number("blind_neighbour_margin_deg", c.blind_neighbour_margin_deg);
    if (const toml::node* f = t->get("fov"); f && err.empty()) {
      if (auto s = f->value<std::string>()) {
        if (!fov_preset(*s, p.fov)) r.fail("fov", "must be lim, half, full, 2d or [fx, fz, fa] (got \"" + *s + "\")");
      } else {
        Vec3 v(p.fov.fx_deg, p.fov.fz_deg, p.fov.fa_deg);
        r.vec3("fov", v);
        p.fov = cell::FieldOfView{v.x(), v.y(), v.z()};
      }
    }
    if (const toml::node* m = t->get("mode"); m && err.empty()) {
      auto s = m->value<std::string>();
      if (s && *s == "irbl") p.mode = cell::CellMode::kIrbl3D;
      else if (s && *s == "rbl2d") p.mode = cell::CellMode::kRbl2D;
      else r.fail("mode", "must be \"irbl\" or \"rbl2d\"");
    }
  }
  if (const toml::table* t = root["lidar"].as_table()) {
    LidarConfig& l = c.lidar;
    Reader r(*t, "lidar.", err);
    r.only({"pitch_deg", "roll_deg", "window_min_deg", "window_max_deg", "cell_within_window", "offset", "host_ip",
            "sensor_ip", "point_port", "imu_port", "control_port", "require_crc", "discovery_timeout_s"});
    r.number("pitch_deg", l.pitch_deg);
    r.number("roll_deg", l.roll_deg);
    r.number("window_min_deg", l.window_min_deg);
    r.number("window_max_deg", l.window_max_deg);
    r.boolean("cell_within_window", l.cell_within_window);
    r.vec3("offset", l.offset);
    r.string("host_ip", l.host_ip);
    r.string("sensor_ip", l.sensor_ip);
    r.integer("point_port", l.point_port);
    r.integer("imu_port", l.imu_port);
    r.integer("control_port", l.control_port);
    r.boolean("require_crc", l.require_crc);
    r.number("discovery_timeout_s", l.discovery_timeout_s);
  }
  if (const toml::table* t = root["esc"].as_table()) {
    EscConfig& e = c.esc;
    Reader r(*t, "esc.", err);
    r.only({"interface", "motor_count", "esc_index", "node_id"});
    r.string("interface", e.interface);
    r.integer("motor_count", e.motor_count);
    r.integer("node_id", e.node_id);
    if (const toml::node* n = t->get("esc_index"); n && err.empty()) {
      const toml::array* a = n->as_array();
      if (!a || a->size() > e.esc_index.size()) {
        r.fail("esc_index", "must be an array of at most 8 integers");
      } else {
        for (std::size_t i = 0; i < a->size(); ++i) {
          auto v = (*a)[i].value<std::int64_t>();
          if (!v) {
            r.fail("esc_index", "must be an array of integers");
            break;
          }
          if (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max()) {  // no wrap-around
            r.fail("esc_index", "entry out of range");
            break;
          }
          e.esc_index[i] = static_cast<int>(*v);
        }
      }
    }
  }
  if (const toml::table* t = root["failsafe"].as_table()) {
    pipeline::FailsafeConfig& f = c.failsafe;
    Reader r(*t, "failsafe.", err);
    r.only({"max_consecutive_misses", "lidar_silence_ms", "imu_silence_ms", "odometry_silence_ms", "esc_silence_ms",
            "hover_before_land_ms", "land_duration_ms"});
    int misses = static_cast<int>(f.max_consecutive_misses);
    r.integer("max_consecutive_misses", misses);
    if (misses < 1) r.fail("max_consecutive_misses", "must be >= 1");
    f.max_consecutive_misses = static_cast<std::uint32_t>(misses < 1 ? 1 : misses);
    r.ms("lidar_silence_ms", f.lidar_silence_ns);
    r.ms("imu_silence_ms", f.imu_silence_ns);
    r.ms("odometry_silence_ms", f.odometry_silence_ns);
    r.ms("esc_silence_ms", f.esc_silence_ns);
    r.ms("hover_before_land_ms", f.hover_before_land_ns);
    r.ms("land_duration_ms", f.land_duration_ns);
  }
  if (const toml::table* t = root["map"].as_table()) {
    Reader r(*t, "map.", err);
    r.only({"early_stop_free_beams"});
    r.boolean("early_stop_free_beams", c.map_early_stop_free_beams);
  }
  if (const toml::table* t = root["mission"].as_table()) {
    Reader r(*t, "mission.", err);
    r.only({"goal"});
    r.vec3("goal", c.goal);
    c.goal_set = t->contains("goal");
  }
  if (const toml::table* t = root["deploy"].as_table()) {  // preflight + systemd unit
    DeployConfig& d = c.deploy;
    Reader r(*t, "deploy.", err);
    r.only({"lidar_interface", "can_bitrate", "log_dir", "min_free_disk_mb", "discovery_timeout_s", "can_listen_s"});
    r.string("lidar_interface", d.lidar_interface);
    r.integer("can_bitrate", d.can_bitrate);
    r.string("log_dir", d.log_dir);
    r.integer("min_free_disk_mb", d.min_free_disk_mb);
    r.number("discovery_timeout_s", d.discovery_timeout_s);
    r.number("can_listen_s", d.can_listen_s);
  }
  if (!err.empty()) return err;
  return validate_flight_config(c);
}

std::string check_group(const char* name, const RateGroupSpec& g) {
  std::ostringstream o;
  if (!(std::isfinite(g.rate_hz) && g.rate_hz > 0 && g.rate_hz <= 2000)) {
    o << "rates." << name << ".rate_hz: must be in (0, 2000] (got " << g.rate_hz << ")";
  } else if (!(std::isfinite(g.budget_us) && g.budget_us > 0 && g.budget_us <= 1e6 / g.rate_hz)) {
    o << "rates." << name << ".budget_us: must be in (0, period = " << 1e6 / g.rate_hz << " us] (got " << g.budget_us
      << ")";
  } else if (g.priority < 0 || g.priority > 99) {
    o << "rates." << name << ".priority: must be in [0, 99] (got " << g.priority << ")";
  } else if (g.cpu < -1 || g.cpu > 1023) {
    o << "rates." << name << ".cpu: must be -1 or a CPU index (got " << g.cpu << ")";
  }
  return o.str();
}

// toml++ 3.3.0 (Debian bookworm) reaches __builtin_unreachable() when it asks whether some
// non-ASCII code points are whitespace (github.com/marzer/tomlplusplus/issues/190): undefined
// behaviour on a stray character after a value. The config's keys and values are ASCII, so such
// characters are refused outside comments before toml++ sees the text. Returns the 1-based line
// of the first one, 0 when there is none.
std::size_t first_non_ascii_line(std::string_view t) {
  enum class In { kCode, kComment, kBasic, kLiteral, kMultiBasic, kMultiLiteral };
  In in = In::kCode;
  std::size_t line = 1;
  auto at = [&](std::size_t i, std::string_view s) { return t.substr(i, s.size()) == s; };
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (static_cast<unsigned char>(c) >= 0x80) {
      if (in != In::kComment) return line;
      continue;
    }
    if (c == '\n') {
      ++line;
      if (in != In::kMultiBasic && in != In::kMultiLiteral) in = In::kCode;  // comments and one-line strings end
      continue;
    }
    switch (in) {
      case In::kCode:
        if (c == '#') {
          in = In::kComment;
        } else if (at(i, "\"\"\"") || at(i, "'''")) {
          in = c == '"' ? In::kMultiBasic : In::kMultiLiteral;
          i += 2;
        } else if (c == '"' || c == '\'') {
          in = c == '"' ? In::kBasic : In::kLiteral;
        }
        break;
      case In::kBasic:
      case In::kMultiBasic:
        if (c == '\\' && i + 1 < t.size() && static_cast<unsigned char>(t[i + 1]) < 0x80) {
          if (t[++i] == '\n') ++line;  // an escaped character (a line-ending backslash included)
        } else if (in == In::kBasic ? c == '"' : at(i, "\"\"\"")) {
          i += in == In::kBasic ? 0 : 2;
          in = In::kCode;
        }
        break;
      case In::kLiteral:
      case In::kMultiLiteral:
        if (in == In::kLiteral ? c == '\'' : at(i, "'''")) {
          i += in == In::kLiteral ? 0 : 2;
          in = In::kCode;
        }
        break;
      case In::kComment:
        break;
    }
  }
  return 0;
}

std::string non_ascii_error(std::size_t line) {
  return "line " + std::to_string(line) + ": non-ASCII character outside a comment (keys and values are ASCII)";
}

// toml++ quotes the offending text in its description ("expected 'true', saw 't\n'"): escape
// control characters, so the error stays the one line the header promises (logs, preflight rows).
std::string one_line(std::string_view text) {
  std::string s;
  for (const char c : text) {
    if (c == '\n') {
      s += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      s += hex;
    } else {
      s += c;
    }
  }
  return s;
}

}  // namespace

std::string validate_flight_config(const FlightConfig& c) {
  for (auto [name, g] : {std::pair{"attitude", &c.attitude}, std::pair{"position", &c.position},
                         std::pair{"cell", &c.cell}, std::pair{"map", &c.map}, std::pair{"planner", &c.planner}}) {
    std::string e = check_group(name, *g);
    if (!e.empty()) return e;
  }
  const cell::ParamCheck pc = c.cell_params.validate();
  if (!pc.ok()) return std::string("cell.") + cell::to_string(pc.field) + ": " + cell::to_string(pc.error);
  if (std::abs(c.cell.rate_hz - c.cell_params.cell_rate_hz) > 1e-9) {
    return "rates.cell.rate_hz: must equal the cell parameters' rate (" + std::to_string(c.cell_params.cell_rate_hz) + ")";
  }
  if (c.esc.motor_count < 1 || c.esc.motor_count > 8) {
    return "esc.motor_count: must be in [1, 8] (got " + std::to_string(c.esc.motor_count) + ")";
  }
  for (int i = 0; i < c.esc.motor_count; ++i) {
    if (c.esc.esc_index[static_cast<std::size_t>(i)] < 0 || c.esc.esc_index[static_cast<std::size_t>(i)] > 19) {
      return "esc.esc_index: entry " + std::to_string(i) + " must be in [0, 19] (RawCommand holds 20 ESCs)";
    }
  }
  if (c.esc.node_id < 1 || c.esc.node_id > 127) return "esc.node_id: must be in [1, 127]";
  for (auto [name, port] : {std::pair{"point_port", c.lidar.point_port}, std::pair{"imu_port", c.lidar.imu_port},
                            std::pair{"control_port", c.lidar.control_port}}) {
    if (port < 1 || port > 65535) return std::string("lidar.") + name + ": must be a UDP port in [1, 65535]";
  }
  if (!(c.lidar.discovery_timeout_s > 0 && c.lidar.discovery_timeout_s <= 120)) {
    return "lidar.discovery_timeout_s: must be in (0, 120]";
  }
  if (!std::isfinite(c.lidar.pitch_deg) || std::abs(c.lidar.pitch_deg) > 90) return "lidar.pitch_deg: must be in [-90, 90]";
  if (!std::isfinite(c.lidar.roll_deg) || std::abs(c.lidar.roll_deg) > 180) return "lidar.roll_deg: must be in [-180, 180]";
  if (!std::isfinite(c.lidar.window_min_deg) || !std::isfinite(c.lidar.window_max_deg) ||
      c.lidar.window_min_deg < -90 || c.lidar.window_max_deg > 90 || c.lidar.window_min_deg >= c.lidar.window_max_deg) {
    return "lidar.window_min_deg/window_max_deg: must satisfy -90 <= min < max <= 90";
  }
  if (c.lidar.cell_within_window &&
      !cell::SensorBand::from_mount(sensor_mount(c.lidar).q, c.lidar.window_min_deg, c.lidar.window_max_deg).valid()) {
    return "lidar.cell_within_window: the mounted window sees no elevation at every azimuth (set it false or fix "
           "pitch_deg/roll_deg)";
  }
  if (!c.goal.allFinite()) return "mission.goal: must be finite";
  if (c.deploy.lidar_interface.empty() || c.deploy.lidar_interface.size() > 15) {
    return "deploy.lidar_interface: must be an interface name of 1 to 15 characters";
  }
  if (c.esc.interface.empty() || c.esc.interface.size() > 15) return "esc.interface: must be an interface name of 1 to 15 characters";
  if (c.deploy.can_bitrate < 10000 || c.deploy.can_bitrate > 1000000) return "deploy.can_bitrate: must be in [10000, 1000000]";
  if (c.deploy.log_dir.empty() || c.deploy.log_dir[0] != '/') return "deploy.log_dir: must be an absolute path";
  if (c.deploy.min_free_disk_mb < 0) return "deploy.min_free_disk_mb: must be >= 0";
  if (!(c.deploy.discovery_timeout_s > 0 && c.deploy.discovery_timeout_s <= 10)) return "deploy.discovery_timeout_s: must be in (0, 10]";
  if (!(c.deploy.can_listen_s > 0 && c.deploy.can_listen_s <= 10)) return "deploy.can_listen_s: must be in (0, 10]";
  return {};
}

pipeline::SensorMount sensor_mount(const LidarConfig& lidar) {
  pipeline::SensorMount m;
  m.q = Eigen::Quaterniond(Eigen::AngleAxisd(-lidar.pitch_deg * std::numbers::pi / 180.0, Vec3::UnitY()) *
                           Eigen::AngleAxisd(lidar.roll_deg * std::numbers::pi / 180.0, Vec3::UnitX()));
  m.t = lidar.offset;
  return m;
}

pipeline::PipelineConfig pipeline_config(const FlightConfig& fc, const Vec3& goal) {
  pipeline::PipelineConfig pc;
  pc.cell = fc.cell_params;
  // The pipeline turns the window by the mount into the cell's band (cell::SensorBand).
  pc.sensor_elevation_min_deg = fc.lidar.window_min_deg;
  pc.sensor_elevation_max_deg = fc.lidar.window_max_deg;
  pc.cell_within_sensor_window = fc.lidar.cell_within_window;
  pc.local_map.early_stop_free_beams = fc.map_early_stop_free_beams;
  pc.blind_neighbour_lead_s = fc.blind_neighbour_lead_s;
  pc.blind_neighbour_lead_max = fc.blind_neighbour_lead_max;
  pc.blind_neighbour_margin_deg = fc.blind_neighbour_margin_deg;
  pc.goal = goal;
  pipeline::set_robot_radius(pc, fc.cell_params.delta);
  pc.waypoint.r_s = pc.cell.r_s;  // the waypoint never leaves the sensing ball
  pc.waypoint.lookahead = std::min(pc.waypoint.lookahead, pc.cell.r_s);
  return pc;
}

std::string parse_flight_config(const std::string& toml_text, FlightConfig& out) {
  if (const std::size_t line = first_non_ascii_line(toml_text)) return "config: " + non_ascii_error(line);
  toml::parse_result res = toml::parse(toml_text);
  if (!res) {
    std::ostringstream o;
    o << "config: TOML syntax error at line " << res.error().source().begin.line << ": "
      << one_line(res.error().description());
    return o.str();
  }
  return parse_table(res.table(), out);
}

std::string load_flight_config(const std::string& path, FlightConfig& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return path + ": cannot open";
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (const std::size_t line = first_non_ascii_line(text)) return path + ": " + non_ascii_error(line);
  toml::parse_result res = toml::parse(text, path);
  if (!res) {
    std::ostringstream o;
    o << path << ": " << one_line(res.error().description()) << " (line " << res.error().source().begin.line << ")";
    return o.str();
  }
  std::string e = parse_table(res.table(), out);
  return e.empty() ? e : path + ": " + e;
}

}  // namespace irbl::app
