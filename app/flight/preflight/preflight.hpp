#pragma once
// Preflight self-test of the flight computer: `irbl-flight --preflight --config FILE`
// prints one PASS/WARN/FAIL row per check and exits non-zero when any row FAILs. Every check
// reads the machine through an Environment, so tests point it at fake sysfs trees and network
// namespaces instead of real hardware.
#include <cstdint>
#include <string>
#include <vector>

#include "flight_config.hpp"

namespace irbl::app::preflight {

enum class Status { kPass, kWarn, kFail };
const char* to_string(Status s);

struct CheckResult {
  std::string name;
  Status status = Status::kFail;
  std::string detail;
};

struct Environment {
  /// Prefix for every /sys and /proc read ("" = the real machine; tests use fake trees).
  std::string sys_root;
  /// Log file the flight will write (--log); its directory is checked for free space. Empty:
  /// the config's deploy.log_dir.
  std::string log_path;
  /// Livox discovery port, on both sides (A1: 56000); tests move it off the real one.
  std::uint16_t livox_discovery_port = 56000;
};

struct Request {
  std::string config_path;         ///< empty: built-in defaults (reported as WARN)
  std::vector<std::string> only;   ///< run only these checks (empty: all)
  Environment env;
};

/// Names of all checks, in table order.
const std::vector<std::string>& check_names();
/// Runs the checks. Never throws for a machine problem: every problem is a row.
std::vector<CheckResult> run(const Request& req);
/// The table as printed by --preflight.
std::string format_table(const std::vector<CheckResult>& rows);
/// 1 when any row is FAIL, else 0.
int exit_code(const std::vector<CheckResult>& rows);

// ---- the checks (one file each group; each returns one or more rows) ---------------------------
std::vector<CheckResult> check_rt(const FlightConfig& cfg, const Environment& env);      // preflight_rt.cpp
std::vector<CheckResult> check_lidar(const FlightConfig& cfg, const Environment& env);   // preflight_lidar.cpp
std::vector<CheckResult> check_can(const FlightConfig& cfg, const Environment& env);     // preflight_can.cpp
std::vector<CheckResult> check_system(const FlightConfig& cfg, const Environment& env);  // preflight_system.cpp
std::vector<CheckResult> check_inputs(const FlightConfig& cfg, const Environment& env);  // preflight_inputs.cpp

// ---- inputs: who can reach them (pure decisions on injected interface data) -------------------
struct NetAddress {
  std::string ifname;
  std::uint32_t ip = 0;  ///< host order
};
struct NetView {
  std::vector<NetAddress> addresses;  ///< this machine's IPv4 addresses
  std::vector<std::string> routed;    ///< interfaces with a default route or a route via a gateway
};
/// The routed interfaces of /proc/net/route text (a default route, or the gateway flag).
std::vector<std::string> routed_interfaces(const std::string& proc_net_route);
/// getifaddrs() + routed_interfaces(sys_root/proc/net/route).
NetView read_net_view(const Environment& env);
/// Row `name` for an input (`what`, e.g. "odometry.bind_ip") bound to `bind_ip`: WARN when bound
/// to 0.0.0.0 or to an address of a routed interface, PASS on loopback or an unrouted interface,
/// FAIL when no interface holds it (the flight could not bind it).
CheckResult exposure_row(const std::string& name, const std::string& what, const std::string& bind_ip,
                         const NetView& net);
/// odom_auth: WARN without odometry.key_file (unauthenticated), FAIL when the key would be refused
/// at start (`key_error` non-zero: KeyFileError, `detail` its text), PASS otherwise.
CheckResult odometry_auth_row(const std::string& key_file, int key_error, const std::string& key_error_text,
                              const std::string& detail);
/// odom_source: WARN when odometry.source_ip takes any sender ("0.0.0.0"), PASS otherwise.
CheckResult odometry_source_row(const std::string& source_ip, int source_port);

/// Reads a whole small file (sysfs attribute); false when absent. Trailing newline stripped.
bool read_text(const std::string& path, std::string& out);
/// Appends `item` to a comma-separated list.
inline void append_item(std::string& list, const std::string& item) {
  if (!list.empty()) list += ',';
  list += item;
}
/// CPU list syntax of sysfs ("0-3,5"); false on a malformed list.
bool parse_cpu_list(const std::string& text, std::vector<int>& cpus);

}  // namespace irbl::app::preflight

namespace irbl::app::preflight {
/// `irbl-flight --preflight`: runs, prints the table to stdout, returns the exit code.
/// `only_csv`: comma-separated check names ("" = all).
int run_cli(const std::string& config_path, const std::string& log_path, const std::string& only_csv,
            const std::string& sys_root);
}  // namespace irbl::app::preflight
