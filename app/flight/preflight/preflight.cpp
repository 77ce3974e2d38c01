#include "preflight.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace irbl::app::preflight {

const char* to_string(Status s) {
  switch (s) {
    case Status::kPass: return "PASS";
    case Status::kWarn: return "WARN";
    case Status::kFail: return "FAIL";
  }
  return "FAIL";
}

const std::vector<std::string>& check_names() {
  static const std::vector<std::string> names{"config",       "sched_fifo",    "mlockall",        "cpu_affinity",
                                              "cpu_governor", "isolated_cpus", "lidar_link",      "lidar_discovery",
                                              "can_link",     "can_bitrate",   "esc_nodestatus",  "clocksource",
                                              "log_disk",     "odom_auth",     "odom_source",     "odom_bind",
                                              "lidar_bind"};
  return names;
}

bool read_text(const std::string& path, std::string& out) {
  std::ifstream f(path);
  if (!f) return false;
  std::ostringstream s;
  s << f.rdbuf();
  out = s.str();
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return true;
}

bool parse_cpu_list(const std::string& text, std::vector<int>& cpus) {
  cpus.clear();
  std::stringstream s(text);
  std::string part;
  while (std::getline(s, part, ',')) {
    if (part.empty()) continue;
    int a = -1, b = -1;
    char tail = 0;
    if (std::sscanf(part.c_str(), "%d-%d%c", &a, &b, &tail) == 2) {
    } else if (std::sscanf(part.c_str(), "%d%c", &a, &tail) == 1) {
      b = a;
    } else {
      return false;
    }
    if (a < 0 || b < a || b > 4095) return false;
    for (int c = a; c <= b; ++c) cpus.push_back(c);
  }
  return true;
}

std::vector<CheckResult> run(const Request& req) {
  std::vector<CheckResult> rows;
  FlightConfig cfg;
  if (req.config_path.empty()) {
    rows.push_back({"config", Status::kWarn, "no --config: built-in defaults"});
  } else {
    const std::string err = load_flight_config(req.config_path, cfg);
    if (err.empty()) {
      rows.push_back({"config", Status::kPass, req.config_path + " valid"});
    } else {
      cfg = FlightConfig{};
      rows.push_back({"config", Status::kFail, err + " (other checks use the defaults)"});
    }
  }
  for (auto* group : {&check_rt, &check_lidar, &check_can, &check_system, &check_inputs}) {
    // Skip a whole group when none of its rows is wanted (the LiDAR probe waits for answers).
    std::vector<CheckResult> g;
    if (req.only.empty()) {
      g = group(cfg, req.env);
    } else {
      static const std::vector<std::vector<std::string>> members{
          {"sched_fifo", "mlockall", "cpu_affinity", "cpu_governor", "isolated_cpus"},
          {"lidar_link", "lidar_discovery"},
          {"can_link", "can_bitrate", "esc_nodestatus"},
          {"clocksource", "log_disk"},
          {"odom_auth", "odom_source", "odom_bind", "lidar_bind"}};
      const std::size_t gi = group == &check_rt      ? 0
                             : group == &check_lidar ? 1
                             : group == &check_can   ? 2
                             : group == &check_system ? 3
                                                      : 4;
      bool wanted = false;
      for (const auto& m : members[gi]) wanted = wanted || std::find(req.only.begin(), req.only.end(), m) != req.only.end();
      if (wanted) g = group(cfg, req.env);
    }
    rows.insert(rows.end(), g.begin(), g.end());
  }
  if (!req.only.empty()) {
    std::erase_if(rows, [&](const CheckResult& r) {
      return std::find(req.only.begin(), req.only.end(), r.name) == req.only.end();
    });
  }
  return rows;
}

std::string format_table(const std::vector<CheckResult>& rows) {
  std::ostringstream o;
  char line[64];
  std::snprintf(line, sizeof line, "%-16s %-6s %s\n", "check", "result", "detail");
  o << line;
  int counts[3] = {0, 0, 0};
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%-16s %-6s ", r.name.c_str(), to_string(r.status));
    o << line << r.detail << "\n";
    ++counts[static_cast<int>(r.status)];
  }
  o << "preflight: " << counts[0] << " PASS, " << counts[1] << " WARN, " << counts[2] << " FAIL"
    << (counts[2] ? " -> NOT READY TO FLY\n" : " -> ready\n");
  return o.str();
}

int exit_code(const std::vector<CheckResult>& rows) {
  return std::any_of(rows.begin(), rows.end(), [](const CheckResult& r) { return r.status == Status::kFail; }) ? 1 : 0;
}

}  // namespace irbl::app::preflight

namespace irbl::app::preflight {

int run_cli(const std::string& config_path, const std::string& log_path, const std::string& only_csv,
            const std::string& sys_root) {
  Request req;
  req.config_path = config_path;
  req.env.log_path = log_path;
  req.env.sys_root = sys_root;
  std::stringstream s(only_csv);
  std::string name;
  while (std::getline(s, name, ',')) {
    if (name.empty()) continue;
    if (std::find(check_names().begin(), check_names().end(), name) == check_names().end()) {
      std::fprintf(stderr, "irbl-flight: --only: unknown check '%s'\n", name.c_str());
      return 2;
    }
    req.only.push_back(name);
  }
  const std::vector<CheckResult> rows = run(req);
  std::fputs(format_table(rows).c_str(), stdout);
  std::fflush(stdout);
  return exit_code(rows);
}

}  // namespace irbl::app::preflight
