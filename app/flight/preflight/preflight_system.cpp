// Preflight rows for the clock source and the log disk.
#include <sys/statvfs.h>
#include <time.h>
#include <unistd.h>

#include <string>

#include "preflight.hpp"

namespace irbl::app::preflight {
namespace {

CheckResult check_clocksource(const Environment& env) {
  timespec res{};
  clock_getres(CLOCK_MONOTONIC, &res);
  const long res_ns = res.tv_sec * 1000000000L + res.tv_nsec;
  if (res_ns > 1000) {
    return {"clocksource", Status::kFail, std::string("CLOCK_MONOTONIC resolution ") + std::to_string(res_ns) + " ns (no high-resolution timers)"};
  }
  std::string cs;
  if (!read_text(env.sys_root + "/sys/devices/system/clocksource/clocksource0/current_clocksource", cs)) {
    return {"clocksource", Status::kWarn, "cannot read current_clocksource"};
  }
  // TSC (x86) and the ARM generic timer are read in user space without a syscall; the others are
  // slower to read or a fallback after the kernel found the TSC unstable.
  if (cs == "tsc" || cs == "arch_sys_counter") return {"clocksource", Status::kPass, cs + ", resolution " + std::to_string(res_ns) + " ns"};
  if (cs == "jiffies") return {"clocksource", Status::kFail, "jiffies: no usable hardware clock source"};
  return {"clocksource", Status::kWarn, cs + " (not tsc/arch_sys_counter: slower clock reads)"};
}

CheckResult check_disk(const FlightConfig& cfg, const Environment& env) {
  std::string dir = cfg.deploy.log_dir;
  if (!env.log_path.empty()) {
    const auto slash = env.log_path.find_last_of('/');
    dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : env.log_path.substr(0, slash));
  }
  // The unit's LogsDirectory= creates the log folder: judge the nearest existing parent.
  std::string probe = dir;
  bool exists = true;
  struct statvfs st {};
  while (statvfs(probe.c_str(), &st) != 0) {
    exists = false;
    const auto slash = probe.find_last_of('/');
    if (slash == std::string::npos || probe == "/") return {"log_disk", Status::kFail, std::string("no file system for ") + dir};
    probe = slash == 0 ? "/" : probe.substr(0, slash);
  }
  if (exists && access(dir.c_str(), W_OK) != 0) return {"log_disk", Status::kFail, dir + " not writable by this user"};
  const unsigned long long free_mb =
      static_cast<unsigned long long>(st.f_bavail) * static_cast<unsigned long long>(st.f_frsize) / (1024ULL * 1024ULL);
  const auto min_mb = static_cast<unsigned long long>(cfg.deploy.min_free_disk_mb);
  const std::string where = exists ? dir : dir + " (not yet created; on " + probe + ")";
  const std::string text = std::to_string(free_mb) + " MB free for " + where + ", need " + std::to_string(min_mb) + " MB";
  if (free_mb < min_mb) return {"log_disk", Status::kFail, text};
  if (free_mb < 4 * min_mb) return {"log_disk", Status::kWarn, text + " (less than 4x)"};
  return {"log_disk", Status::kPass, text};
}

}  // namespace

std::vector<CheckResult> check_system(const FlightConfig& cfg, const Environment& env) {
  return {check_clocksource(env), check_disk(cfg, env)};
}

}  // namespace irbl::app::preflight
