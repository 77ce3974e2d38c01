// Preflight rows for real-time rights and CPU placement: SCHED_FIFO, mlockall, affinity, governor,
// isolated cores. The rights are probed by trying them (a temporary thread asks for SCHED_FIFO,
// mlockall(MCL_FUTURE) is taken and released), because rlimits alone do not tell (root and
// CAP_SYS_NICE / CAP_IPC_LOCK bypass them).
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "preflight.hpp"

namespace irbl::app::preflight {
namespace {

std::vector<int> pinned_cpus(const FlightConfig& c) {
  std::vector<int> cpus;
  for (const RateGroupSpec* g : {&c.attitude, &c.position, &c.cell, &c.map}) {
    if (g->cpu >= 0 && std::find(cpus.begin(), cpus.end(), g->cpu) == cpus.end()) cpus.push_back(g->cpu);
  }
  std::sort(cpus.begin(), cpus.end());
  return cpus;
}

std::string list(const std::vector<int>& v) {
  std::string s;
  for (int c : v) append_item(s, std::to_string(c));
  return s.empty() ? "none" : s;
}

std::string limit_text(rlim_t v) { return v == RLIM_INFINITY ? "unlimited" : std::to_string(v); }

CheckResult check_fifo(const FlightConfig& c) {
  int prio = 0;
  for (const RateGroupSpec* g : {&c.attitude, &c.position, &c.cell, &c.map}) prio = std::max(prio, g->priority);
  rlimit rl{};
  getrlimit(RLIMIT_RTPRIO, &rl);
  if (prio == 0) return {"sched_fifo", Status::kWarn, "no RT priority configured: groups run SCHED_OTHER"};
  int err = 0;
  std::thread t([&] {
    sched_param sp{};
    sp.sched_priority = prio;
    err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  });
  t.join();
  const std::string lim = std::string(" (RLIMIT_RTPRIO ") + limit_text(rl.rlim_cur) + ")";
  if (err != 0) {
    return {"sched_fifo", Status::kFail,
            std::string("SCHED_FIFO priority ") + std::to_string(prio) + " refused: " + std::strerror(err) + lim +
                "; the unit sets LimitRTPRIO=90"};
  }
  return {"sched_fifo", Status::kPass, std::string("SCHED_FIFO priority ") + std::to_string(prio) + " permitted" + lim};
}

// Root in the initial user namespace holds CAP_IPC_LOCK there and is not bound by the rlimit.
bool root_in_init_userns() {
  if (geteuid() != 0) return false;
  std::string map;
  if (!read_text("/proc/self/uid_map", map)) return false;
  unsigned inner = 1, outer = 1, count = 0;
  return std::sscanf(map.c_str(), "%u %u %u", &inner, &outer, &count) == 3 && inner == 0 && outer == 0 &&
         count == 4294967295u;
}

CheckResult check_mlock() {
  rlimit rl{};
  getrlimit(RLIMIT_MEMLOCK, &rl);
  const std::string lim = std::string("RLIMIT_MEMLOCK ") + limit_text(rl.rlim_cur);
  // MCL_FUTURE only: proves the right without faulting in this process (sanitizer shadow maps).
  if (mlockall(MCL_FUTURE) != 0) {
    const int e = errno;
    return {"mlockall", Status::kFail, std::string("mlockall refused: ") + std::strerror(e) + " (" + lim + ")"};
  }
  munlockall();
  if (rl.rlim_cur == RLIM_INFINITY) return {"mlockall", Status::kPass, std::string("permitted (") + lim + ")"};
  if (root_in_init_userns()) return {"mlockall", Status::kPass, std::string("permitted (root: ") + lim + " does not apply)"};
  // The flight binary locks all its memory at start: the pipeline alone is 80 MiB (global map
  // 46 MiB with its 16-bit inflation counts, local map, planner), plus arenas and stacks.
  constexpr rlim_t kMinLock = 128u << 20;
  if (rl.rlim_cur < kMinLock) {
    return {"mlockall", Status::kFail,
            lim + " bytes is too small to lock the flight binary's memory (>= 128 MiB); the unit sets LimitMEMLOCK=infinity"};
  }
  return {"mlockall", Status::kWarn, std::string("permitted but capped at ") + lim + " bytes; the unit sets LimitMEMLOCK=infinity"};
}

CheckResult check_affinity(const FlightConfig& c, const Environment& env) {
  const std::vector<int> want = pinned_cpus(c);
  std::string online_text;
  std::vector<int> online;
  if (!read_text(env.sys_root + "/sys/devices/system/cpu/online", online_text) || !parse_cpu_list(online_text, online)) {
    return {"cpu_affinity", Status::kFail, "cannot read /sys/devices/system/cpu/online"};
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return {"cpu_affinity", Status::kFail, "sched_getaffinity failed"};
  std::vector<int> allowed;
  for (int i = 0; i < CPU_SETSIZE; ++i) {
    if (CPU_ISSET(i, &set)) allowed.push_back(i);
  }
  for (int cpu : want) {
    if (std::find(online.begin(), online.end(), cpu) == online.end()) {
      return {"cpu_affinity", Status::kFail, std::string("config pins CPU ") + std::to_string(cpu) + " but online CPUs are " + online_text};
    }
    if (std::find(allowed.begin(), allowed.end(), cpu) == allowed.end()) {
      return {"cpu_affinity", Status::kFail,
              std::string("config pins CPU ") + std::to_string(cpu) + " outside this process's affinity " + list(allowed) +
                  " (unit CPUAffinity=)"};
    }
  }
  if (want.empty()) return {"cpu_affinity", Status::kWarn, std::string("no group pinned to a CPU (online ") + online_text + ")"};
  return {"cpu_affinity", Status::kPass, std::string("pinned CPUs ") + list(want) + " online and allowed (" + list(allowed) + ")"};
}

CheckResult check_governor(const FlightConfig& c, const Environment& env) {
  std::vector<int> cpus = pinned_cpus(c);
  if (cpus.empty()) cpus.push_back(0);
  std::string slow, missing;
  for (int cpu : cpus) {
    std::string g;
    const std::string path = env.sys_root + "/sys/devices/system/cpu/cpu" + std::to_string(cpu) + "/cpufreq/scaling_governor";
    if (!read_text(path, g)) {
      append_item(missing, std::to_string(cpu));
    } else if (g != "performance") {
      slow += slow.empty() ? "cpu" : ", cpu";
      slow += std::to_string(cpu) + "=" + g;
    }
  }
  if (!slow.empty()) return {"cpu_governor", Status::kWarn, slow + " (want performance: frequency changes add latency)"};
  if (!missing.empty()) return {"cpu_governor", Status::kWarn, std::string("no cpufreq for CPU ") + missing + " (VM or fixed clock)"};
  return {"cpu_governor", Status::kPass, std::string("performance on CPU ") + list(cpus)};
}

CheckResult check_isolated(const FlightConfig& c, const Environment& env) {
  const std::vector<int> want = pinned_cpus(c);
  std::string text;
  std::vector<int> iso;
  if (!read_text(env.sys_root + "/sys/devices/system/cpu/isolated", text) || !parse_cpu_list(text, iso)) {
    return {"isolated_cpus", Status::kWarn, "cannot read /sys/devices/system/cpu/isolated"};
  }
  if (want.empty()) return {"isolated_cpus", Status::kWarn, std::string("no group pinned, isolated: ") + (text.empty() ? "none" : text)};
  std::string shared;
  for (int cpu : want) {
    if (std::find(iso.begin(), iso.end(), cpu) == iso.end()) append_item(shared, std::to_string(cpu));
  }
  if (!shared.empty()) {
    return {"isolated_cpus", Status::kWarn,
            std::string("RT CPU ") + shared + " not isolated (isolated: " + (text.empty() ? "none" : text) + "; boot with isolcpus=" +
                list(want) + ")"};
  }
  return {"isolated_cpus", Status::kPass, std::string("RT CPUs ") + list(want) + " isolated"};
}

}  // namespace

std::vector<CheckResult> check_rt(const FlightConfig& cfg, const Environment& env) {
  return {check_fifo(cfg), check_mlock(), check_affinity(cfg, env), check_governor(cfg, env), check_isolated(cfg, env)};
}

}  // namespace irbl::app::preflight
