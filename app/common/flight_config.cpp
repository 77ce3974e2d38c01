#include "flight_config.hpp"

#include "flight_config_keys.hpp"

#include <arpa/inet.h>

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

std::string parse_table(const toml::table& root, FlightConfig& c) {
  if (std::string err = read_config_sections(&root, c); !err.empty()) return err;
  return validate_flight_config(c);
}

/// What the key table cannot say: a group's budget against its own period.
std::string check_budget(const char* name, const RateGroupSpec& g) {
  if (g.budget_us > 1e6 / g.rate_hz) {
    std::ostringstream o;
    o << "rates." << name << ".budget_us: must be in (0, period = " << 1e6 / g.rate_hz << " us] (got " << g.budget_us
      << ")";
    return o.str();
  }
  return {};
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
  // Single keys: the key table's ranges; then what involves several keys.
  if (std::string e = check_config_ranges(c); !e.empty()) return e;
  for (auto [name, g] : {std::pair{"attitude", &c.attitude}, std::pair{"position", &c.position},
                         std::pair{"cell", &c.cell}, std::pair{"map", &c.map}, std::pair{"planner", &c.planner}}) {
    if (std::string e = check_budget(name, *g); !e.empty()) return e;
  }
  const cell::ParamCheck pc = c.cell_params.validate();
  if (!pc.ok()) return std::string("cell.") + cell::to_string(pc.field) + ": " + cell::to_string(pc.error);
  if (std::abs(c.cell.rate_hz - c.cell_params.cell_rate_hz) > 1e-9) {
    return "rates.cell.rate_hz: must equal the cell parameters' rate (" + std::to_string(c.cell_params.cell_rate_hz) + ")";
  }
  for (int i = 0; i < c.esc.motor_count; ++i) {
    const int slot = c.esc.esc_index[static_cast<std::size_t>(i)];
    if (slot < 0 || slot > 19) {
      return "esc.esc_index: entry " + std::to_string(i) + " must be in [0, 19] (RawCommand holds 20 ESCs)";
    }
    for (int j = 0; j < i; ++j) {
      if (c.esc.esc_index[static_cast<std::size_t>(j)] == slot) {
        return "esc.esc_index: motors " + std::to_string(j) + " and " + std::to_string(i) + " share RawCommand slot " +
               std::to_string(slot);
      }
    }
  }
  if (c.lidar.window_min_deg >= c.lidar.window_max_deg) {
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
  if (c.deploy.log_dir.empty() || c.deploy.log_dir[0] != '/') return "deploy.log_dir: must be an absolute path";
  for (auto [name, ip] : {std::pair{"bind_ip", &c.odometry.bind_ip}, std::pair{"source_ip", &c.odometry.source_ip}}) {
    in_addr a{};
    if (inet_pton(AF_INET, ip->c_str(), &a) != 1) {
      return std::string("odometry.") + name + ": must be an IPv4 address (got \"" + *ip + "\")";
    }
  }
  if (!c.odometry.key_file.empty() && c.odometry.key_file[0] != '/') {
    return "odometry.key_file: must be an absolute path (or \"\" for none)";
  }
  if (const char* e = pipeline_config(c, c.goal).validate()) return std::string("pipeline: ") + e;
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
