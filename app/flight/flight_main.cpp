// irbl-flight: the flight binary. Wires a HAL backend to the per-robot pipeline under the RT
// executive (one periodic thread per rate group), or under the lockstep executive on simulated time
// (--hal sim --lockstep), watches deadlines and sensors with the failsafe monitor, and writes a
// timing report.
//   irbl-flight --hal sim --scenario forest --duration 20 --timing-report FILE
//   irbl-flight --hal sim --lockstep --duration 20 --fault lidar-silent@5 --timing-report FILE
#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstring>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "build_info.hpp"
#include "cpu_hog.hpp"
#include "flight_backend.hpp"
#include "flight_config.hpp"
#include "flight_config_keys.hpp"
#include "fault_injector.hpp"
#include "fault_spec.hpp"
#include "flight_stack.hpp"
#include "irbl/hal/alloc_count.hpp"
#include "irbl/hal/sim/lockstep_executive.hpp"
#include "lockstep_flight.hpp"
#include "irbl/hal/sim/sim_clock.hpp"
#include "irbl/hal/linux/file_log_writer.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
#include "irbl/hal/linux/rt_executive.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"
#include "preflight/preflight.hpp"
#include "sd_notify.hpp"
#include "sim_backend.hpp"
#ifdef IRBL_FLIGHT_HAS_LINUX_DRIVERS
#include "linux_backend.hpp"  // --hal linux: Livox + UDP odometry + DroneCAN over SocketCAN
#endif
#ifdef IRBL_FLIGHT_HAS_PCAP_REPLAY
#include "pcap_replay_backend.hpp"  // --hal replay
#endif
#ifdef IRBL_HAVE_ROS
#include "rosbag_backend.hpp"  // --hal replay --rosbag (ROS 1 builds only)
#endif

using namespace irbl;
using hal::linux_backend::RtExecutive;
using namespace irbl::app;

namespace {

nlohmann::json perf_json(const PerfCounter& pc) {
  return {{"name", pc.name()},
          {"period_us", static_cast<double>(pc.period_ns()) / 1e3},
          {"budget_us", static_cast<double>(pc.budget_ns()) / 1e3},
          {"runs", pc.runs()},
          {"p50_us", static_cast<double>(pc.percentile_ns(0.5)) / 1e3},
          {"p99_us", static_cast<double>(pc.percentile_ns(0.99)) / 1e3},
          {"max_us", static_cast<double>(pc.max_ns()) / 1e3},
          {"mean_us", static_cast<double>(pc.mean_ns()) / 1e3},
          {"overruns", pc.overruns()},
          {"missed_wakeups", pc.missed_wakeups()},
          {"wake_p50_us", static_cast<double>(pc.wake_percentile_ns(0.5)) / 1e3},
          {"wake_p99_us", static_cast<double>(pc.wake_percentile_ns(0.99)) / 1e3},
          {"max_jitter_us", static_cast<double>(pc.max_jitter_ns()) / 1e3}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"irbl-flight: the iRBL flight binary (RT executive + pipeline on a HAL backend)"};
  std::string hal_name = "sim", config_path, scenario = "forest", report_path, log_path, world_file;
  int robots = 1;
  double duration = 20.0;
  bool lockstep = false;
  std::vector<std::string> fault_texts;
  std::uint64_t seed = 1;
  bool version = false;
  std::string vehicle = "quadrotor";
  cli.add_flag("--version", version, "print build identity and capacities, then exit");
  bool config_reference = false;
  cli.add_flag("--config-reference", config_reference, "print every flight-config key (Markdown), then exit");
  cli.add_option("--hal", hal_name, "backend: sim (SITL), linux (real drivers), replay (captures)")
      ->check(CLI::IsMember({"sim", "linux", "replay"}));
  cli.add_option("--config", config_path, "flight configuration (TOML)");
  cli.add_option("--scenario", scenario, "sim: world generator (single, crossing, crossing-obstacles, forest)");
  cli.add_option("--world", world_file, "sim: load the world JSON instead");
  cli.add_option("--vehicle", vehicle, "sim: quadrotor (motor level: IMU, SE(3), mixer, ESC bus) or reference")
      ->check(CLI::IsMember({"quadrotor", "reference"}));
  cli.add_option("--robots", robots, "sim: robots (SITL flies robot 0 under the executive)")->check(CLI::Range(1, 1));
  cli.add_option("--seed", seed, "sim: world seed");
  cli.add_option("--duration", duration, "seconds to run")->check(CLI::Range(0.5, 86400.0));
  cli.add_option("--timing-report", report_path, "write the JSON timing report here");
  cli.add_option("--log", log_path, "binary flight log (convert with irbl-logconv)");
  cli.add_flag("--lockstep", lockstep,
               "sim: run on simulated time under the lockstep executive (deterministic, as fast as it computes)");
  const std::string fault_help =
      "sim: inject KIND@START[+DURATION][/VALUE] (seconds after the start; no DURATION: to the end), "
      "repeatable. Kinds:\n" + fault_kinds_help();
  cli.add_option("--fault", fault_texts, fault_help);
  // ---- preflight self-test ----
  bool preflight = false;
  std::string preflight_only, sys_root;
  cli.add_flag("--preflight", preflight,
               "check this machine against --config, print a PASS/WARN/FAIL table; exit 1 on FAIL");
  cli.add_option("--only", preflight_only, "preflight: comma-separated checks to run (default: all)");
  cli.add_option("--sys-root", sys_root, "preflight: read /sys from this prefix (tests with fake trees)");
  std::string replay_lidar, replay_trajectory;  // --hal replay
  cli.add_option("--lidar", replay_lidar, "replay: MID-360 capture (pcap)");
  cli.add_option("--trajectory", replay_trajectory, "replay: ground-truth trajectory CSV (open-loop odometry)");
#ifdef IRBL_HAVE_ROS
  RosbagBackendOptions rosbag_opt;
  add_rosbag_options(cli, rosbag_opt);  // registers --goal X,Y,Z (used by --hal linux too)
  std::string& goal_text = rosbag_opt.goal;
#else
  std::string goal_text;
  cli.add_option("--goal", goal_text, "linux: mission goal X,Y,Z in the odometry frame (m)");
#endif
  std::string odom_bind;
  int odom_port = 0;
  bool no_lidar_setup = false;
  cli.add_option("--odom-bind", odom_bind,
                 "linux: address the external odometry messages arrive on (default: odometry.bind_ip)");
  cli.add_option("--odom-port", odom_port, "linux: UDP port of the external odometry messages (default: odometry.port)")
      ->check(CLI::Range(1, 65535));
  cli.add_flag("--no-lidar-setup", no_lidar_setup, "linux: the MID-360 is already configured and streaming to us");
  CLI11_PARSE(cli, argc, argv);
  const std::string identity = app::build_info_text("irbl-flight");
  if (version) {
    std::fputs(identity.c_str(), stdout);
    return 0;
  }
  if (config_reference) {
    std::fputs(app::config_reference_markdown().c_str(), stdout);
    return 0;
  }
  if (preflight) return app::preflight::run_cli(config_path, log_path, preflight_only, sys_root);
  app::FlightConfig fc;
  if (!config_path.empty()) {
    const std::string err = app::load_flight_config(config_path, fc);
    if (!err.empty()) {
      std::fprintf(stderr, "irbl-flight: config error: %s\n", err.c_str());
      return 2;
    }
  }

  std::vector<FaultSpec> faults;
  bool cpu_hog = false;
  for (const std::string& t : fault_texts) {
    FaultSpec f;
    if (std::string e = parse_fault_spec(t, f); !e.empty()) {
      std::fprintf(stderr, "irbl-flight: %s\n", e.c_str());
      return 2;
    }
    if (fault_executive(f.kind) == FaultExecutive::kLockstepOnly && !lockstep) {
      std::fprintf(stderr, "irbl-flight: --fault %s: overruns are injected by the lockstep executive (--lockstep)\n",
                   t.c_str());
      return 2;
    }
    if (fault_executive(f.kind) == FaultExecutive::kRealTimeOnly && lockstep) {
      std::fprintf(stderr,
                   "irbl-flight: --fault %s: a CPU hog needs real time (no --lockstep; there overrun-GROUP stands "
                   "for it)\n",
                   t.c_str());
      return 2;
    }
    cpu_hog = cpu_hog || f.kind == FaultKind::kCpuHog;
    faults.push_back(std::move(f));
  }
  if (cpu_hog && fc.attitude.cpu < 0) {
    std::fprintf(stderr, "irbl-flight: --fault cpu-hog: the flight groups have no CPU to hog: pin them "
                         "([rates.attitude] cpu in --config)\n");
    return 2;
  }
  if ((lockstep || !faults.empty()) && hal_name != "sim") {
    std::fprintf(stderr, "irbl-flight: --lockstep and --fault need --hal sim\n");
    return 2;
  }

  // ---- init: everything is allocated here, before the executive starts -----------------------
  hal::linux_backend::MonotonicClock wall_clock;
  hal::sim::SimClock sim_clock;
  (void)sim_clock.advance(1'000'000'000);  // simulated time starts at 1 s: a stamp of 0 means "never"
  const hal::Clock& clock = lockstep ? static_cast<const hal::Clock&>(sim_clock) : wall_clock;
  std::string err;
  std::unique_ptr<FlightBackend> backend;
  if (hal_name == "sim") {
    SimBackendOptions so;
    so.scenario = scenario;
    so.world_file = world_file;
    so.seed = seed;
    so.delta = fc.cell_params.delta;
    so.quadrotor = vehicle == "quadrotor";
    so.lidar_pitch_deg = fc.lidar.pitch_deg;
    so.lidar_roll_deg = fc.lidar.roll_deg;
    so.lidar_window_min_deg = fc.lidar.window_min_deg;
    so.lidar_window_max_deg = fc.lidar.window_max_deg;
    so.lidar_offset = fc.lidar.offset;
    backend = make_sim_backend(so, clock, err);
#ifdef IRBL_FLIGHT_HAS_LINUX_DRIVERS
  } else if (hal_name == "linux") {
    LinuxBackendOptions lo;
    double gx = 0, gy = 0, gz = 0;
    if (goal_text.empty() && fc.goal_set) {  // the config's [mission] goal, e.g. for the packaged unit
      gx = fc.goal.x();
      gy = fc.goal.y();
      gz = fc.goal.z();
    } else if (std::sscanf(goal_text.c_str(), "%lf,%lf,%lf", &gx, &gy, &gz) != 3) {
      err = "--hal linux needs --goal X,Y,Z or [mission] goal in the config (got '" + goal_text + "')";
    }
    if (err.empty()) {
      lo.goal = Vec3(gx, gy, gz);
      lo.odometry = fc.odometry;
      if (!odom_bind.empty()) lo.odometry.bind_ip = odom_bind;
      if (odom_port != 0) lo.odometry.port = odom_port;
      lo.setup_lidar = !no_lidar_setup;
      backend = make_linux_backend(lo, fc, clock, err);
    }
#endif
#ifdef IRBL_HAVE_ROS
  } else if (hal_name == "replay" && !rosbag_opt.bag.empty()) {
    backend = make_rosbag_backend(rosbag_opt, clock, err);
#endif
#ifdef IRBL_FLIGHT_HAS_PCAP_REPLAY
  } else if (hal_name == "replay") {
    PcapReplayOptions ro;
    ro.lidar_pcap = replay_lidar;
    ro.trajectory = replay_trajectory;
    backend = make_pcap_replay_backend(ro, clock, err);
#endif
  } else {
    // Every backend registers above (one factory each); a name not built in ends here.
    err = "--hal " + hal_name + " is not available in this build";
  }
  if (!backend) {
    std::fprintf(stderr, "irbl-flight: %s\n", err.c_str());
    return 2;
  }
  hal::linux_backend::FileLogWriter logw;
  FlightLogSinks log_sinks;
  if (!log_path.empty()) {
    // A file size limit (RLIMIT_FSIZE) must fail the log's writes (EFBIG, counted), not kill the flight.
    std::signal(SIGXFSZ, SIG_IGN);
    err = logw.open(log_path, identity);
    if (!err.empty()) {
      std::fprintf(stderr, "irbl-flight: log: %s\n", err.c_str());
      return 1;
    }
    log_sinks.map = logw.add_channel();
    log_sinks.cell = logw.add_channel();
    log_sinks.attitude = logw.add_channel();
  }
  auto stack = std::make_unique<FlightStack>();
  if (err = stack->init(*backend, fc, log_sinks); !err.empty()) {
    std::fprintf(stderr, "irbl-flight: %s\n", err.c_str());
    return 2;
  }

  // The executive: RT threads on the wall clock, or lockstep on simulated time with the world
  // (physics, sensors) and the fault injector as groups ahead of the flight groups.
  RtExecutive rt_exec;
  hal::sim::LockstepExecutive lockstep_exec(sim_clock);
  hal::Scheduler& exec = lockstep ? static_cast<hal::Scheduler&>(lockstep_exec) : rt_exec;
  const std::int64_t start_ns = clock.now_ns();
  // The CPU hog: one SCHED_FIFO priority above every flight group, on the attitude group's CPU.
  const int hog_priority =
      std::min(99, std::max({fc.map.priority, fc.cell.priority, fc.position.priority, fc.attitude.priority}) + 1);
  CpuHog hog(fc.attitude.cpu, hog_priority);
  FaultInjector injector(*backend, faults, start_ns, &hog);
  err = lockstep ? wire_lockstep(lockstep_exec, *backend, *stack, injector)
                 : (stack->wire(rt_exec) ? std::string() : std::string("the RT executive refused the groups"));
  if (!err.empty()) {
    std::fprintf(stderr, "irbl-flight: executive setup failed: %s\n", err.c_str());
    return 1;
  }
  rt_exec.set_thread_start_hook(&hal::alloc::mark_rt_thread);
  const FlightState& fs = stack->state();

  // ---- run ---------------------------------------------------------------------------------------
  std::fputs(identity.c_str(), stderr);
  if (!log_path.empty()) logw.start();
  backend->start();
  hal::linux_backend::RtSetupReport setup;
  if (!lockstep) {
    // Let the first LiDAR frame and odometry arrive before the RT groups begin.
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    setup = rt_exec.start();
    if (!setup.warnings.empty()) std::fprintf(stderr, "irbl-flight: warning: %s", setup.warnings.c_str());
  }
  // systemd Type=notify readiness + watchdog (no-op without $NOTIFY_SOCKET).
  app::SdNotifier notifier(fc.failsafe.hover_before_land_ns + fc.failsafe.land_duration_ns);
  notifier.ready("flying: " + std::to_string(exec.group_count()) + " rate groups running");
  const auto t_start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] {
    return lockstep ? 1e-9 * static_cast<double>(clock.now_ns() - start_ns)
                    : std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  };
  const std::int64_t end_ns = start_ns + static_cast<std::int64_t>(duration * 1e9);
  while (elapsed_s() < duration && !backend->finished()) {
    if (lockstep) {
      hal::alloc::mark_rt_thread();  // the groups run on this thread: count their allocations
      lockstep_exec.run_until(std::min(end_ns, clock.now_ns() + 20'000'000));
      hal::alloc::unmark_rt_thread();
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      injector.update(clock.now_ns());
    }
    notifier.tick(clock.now_ns(), fs.mode.load(std::memory_order_relaxed) == pipeline::VehicleMode::kNominal,
                  fs.heartbeat.load(std::memory_order_relaxed));
  }
  notifier.stopping();
  hog.join();
  rt_exec.stop();
  backend->stop();
  if (!log_path.empty()) logw.stop();
  const std::uint64_t rt_allocs = hal::alloc::rt_allocations();
  const auto wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  for (const FaultInjector::Event& e : injector.events()) {
    std::fprintf(stderr, "irbl-flight: %.3f s: fault %s %s%s\n", e.t_s, faults[e.fault].text.c_str(),
                 e.active ? "on" : "off", e.applied ? "" : " (this backend cannot inject it)");
  }

  // ---- report ----------------------------------------------------------------------------------
  nlohmann::json rep;
  rep["build"] = identity;
  rep["hal"] = hal_name;
  rep["vehicle"] = backend->vehicle();
  rep["duration_s"] = duration;
  rep["clock_start_ns"] = start_ns;  // HAL clock at the start of the run (event times are relative to it)
  rep["executive"] = lockstep ? "lockstep" : "rt";
  rep["wall_time_s"] = wall_s;
  nlohmann::json fault_events = nlohmann::json::array();
  for (const FaultInjector::Event& e : injector.events()) {
    fault_events.push_back({{"t_s", e.t_s}, {"fault", faults[e.fault].text}, {"active", e.active}, {"applied", e.applied}});
  }
  rep["fault_events"] = fault_events;
  rep["rt"] = {{"memory_locked", setup.memory_locked},
               {"groups_fifo", setup.groups_fifo},
               {"groups_pinned", setup.groups_pinned},
               {"warnings", setup.warnings}};
  rep["allocations_after_init"] = rt_allocs;
  nlohmann::json tasks = nlohmann::json::array();
  nlohmann::json groups = nlohmann::json::array();
  for (std::size_t g = 0; g < exec.group_count(); ++g) {
    nlohmann::json gj = perf_json(exec.group_perf(g));
    gj["deadline_misses"] = exec.deadline_misses(g);
    gj["max_consecutive_misses"] = exec.max_consecutive_misses(g);
    groups.push_back(gj);
    for (std::size_t t = 0; t < exec.task_count(g); ++t) tasks.push_back(perf_json(exec.task_perf(g, t)));
  }
  rep["tasks"] = tasks;
  rep["groups"] = groups;
  nlohmann::json events = nlohmann::json::array();
  const pipeline::FailsafeMonitor& failsafe = stack->failsafe();
  for (std::size_t i = 0; i < failsafe.events().size(); ++i) {
    const auto* e = failsafe.events().at(i);
    events.push_back({{"t_s", 1e-9 * static_cast<double>(e->stamp_ns - start_ns)},
                      {"mode", pipeline::to_string(e->mode)},
                      {"reason", pipeline::to_string(e->reason)}});
  }
  rep["failsafe_events"] = events;
  rep["max_consecutive_misses_limit"] = fc.failsafe.max_consecutive_misses;  // the deadline rule's threshold
  if (cpu_hog) {
    const CpuHogReport& h = hog.report();
    rep["cpu_hog"] = {{"started", h.started},
                      {"fifo", h.fifo},
                      {"pinned", h.pinned},
                      {"cpu", h.cpu},
                      {"priority", h.priority},
                      {"spun_ms", h.spun_ms},
                      {"t_s", h.start_s - 1e-9 * static_cast<double>(start_ns)}};
  }
  rep["final_mode"] = pipeline::to_string(failsafe.mode());
  rep["esc_commands_rejected"] = stack->esc_commands_rejected();
  backend->report(rep);
  rep["log_records"] = logw.written();
  rep["log_dropped"] = logw.dropped();  // full rings: the writer fell behind
  rep["log_disk_dropped"] = logw.disk_dropped();  // failed writes: full disk, size limit, I/O error
  rep["log_write_errors"] = logw.write_errors();
  rep["log_last_write_error"] = logw.last_write_errno() != 0 ? std::strerror(logw.last_write_errno()) : "";
  rep["log_sync_errors"] = logw.sync_errors();
  rep["systemd"] = {{"notify", notifier.enabled()},
                    {"watchdog_us", notifier.watchdog_ns() / 1000},
                    {"watchdog_feeds", notifier.feeds()},
                    {"watchdog_extended", notifier.extended()}};
  // Ordered: the build identity heads the report, then the rest.
  nlohmann::ordered_json ordered;
  ordered["build"] = rep["build"];
  for (auto it = rep.begin(); it != rep.end(); ++it) {
    if (it.key() != "build") ordered[it.key()] = it.value();
  }
  const std::string text = ordered.dump(2);
  if (!report_path.empty()) {
    std::ofstream(report_path) << text << "\n";
  }
  std::fprintf(stderr, "irbl-flight: %.1f s, allocations after init %llu, final mode %s\n", duration,
               static_cast<unsigned long long>(rt_allocs), pipeline::to_string(failsafe.mode()));
  if (!log_path.empty()) {
    std::fprintf(stderr, "irbl-flight: log %s: %llu records written, %llu dropped (ring full), %llu dropped (write failed%s%s)\n",
                 log_path.c_str(), static_cast<unsigned long long>(logw.written()),
                 static_cast<unsigned long long>(logw.dropped()), static_cast<unsigned long long>(logw.disk_dropped()),
                 logw.last_write_errno() != 0 ? ": " : "",
                 logw.last_write_errno() != 0 ? std::strerror(logw.last_write_errno()) : "");
  }
  for (const auto& t : tasks) {
    std::fprintf(stderr,
                 "  %-9s runs %6llu  p50 %8.1f us  p99 %8.1f us  max %8.1f us  budget %8.1f us  overruns %llu\n",
                 t["name"].get<std::string>().c_str(), static_cast<unsigned long long>(t["runs"].get<std::uint64_t>()),
                 t["p50_us"].get<double>(), t["p99_us"].get<double>(), t["max_us"].get<double>(),
                 t["budget_us"].get<double>(), static_cast<unsigned long long>(t["overruns"].get<std::uint64_t>()));
  }
  return 0;
}
