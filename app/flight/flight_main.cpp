// irbl-flight: the flight binary. Wires a HAL backend to the per-robot pipeline under the RT
// executive (one periodic thread per rate group), watches deadlines and sensors with the failsafe
// monitor, and writes a timing report.
//   irbl-flight --hal sim --scenario forest --robots 1 --duration 20 --timing-report FILE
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
#include "flight_backend.hpp"
#include "flight_config.hpp"
#include "flight_tasks.hpp"
#include "irbl/hal/linux/file_log_writer.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
#include "irbl/hal/linux/rt_executive.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"
#include "preflight/preflight.hpp"
#include "rt_alloc_counter.hpp"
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
          {"max_jitter_us", static_cast<double>(pc.max_jitter_ns()) / 1e3}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"irbl-flight: the iRBL flight binary (RT executive + pipeline on a HAL backend)"};
  std::string hal_name = "sim", config_path, scenario = "forest", report_path, log_path, world_file;
  int robots = 1;
  double duration = 20.0, stop_lidar_at = -1.0, stop_esc_at = -1.0, odometry_fault_at = -1.0;
  std::uint64_t seed = 1;
  bool version = false;
  std::string vehicle = "quadrotor";
  cli.add_flag("--version", version, "print build identity and capacities, then exit");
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
  cli.add_option("--stop-lidar-at", stop_lidar_at, "sim: silence the LiDAR after this many seconds (failsafe test)");
  cli.add_option("--stop-esc-at", stop_esc_at, "sim: the ESCs stop reporting after this many seconds (failsafe test)");
  cli.add_option("--odometry-fault-at", odometry_fault_at,
                 "sim: the odometry reports an integrity fault (NaN/jump) after this many seconds (failsafe test)");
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
  std::string odom_bind = "127.0.0.1";
  int odom_port = 5600;
  bool no_lidar_setup = false;
  cli.add_option("--odom-bind", odom_bind, "linux: address the external odometry messages arrive on");
  cli.add_option("--odom-port", odom_port, "linux: UDP port of the external odometry messages")
      ->check(CLI::Range(1, 65535));
  cli.add_flag("--no-lidar-setup", no_lidar_setup, "linux: the MID-360 is already configured and streaming to us");
  CLI11_PARSE(cli, argc, argv);
  const std::string identity = app::build_info_text("irbl-flight");
  if (version) {
    std::fputs(identity.c_str(), stdout);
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

  // ---- init: everything is allocated here, before the executive starts -----------------------
  hal::linux_backend::MonotonicClock clock;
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
      lo.odom_bind = odom_bind;
      lo.odom_port = odom_port;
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
  const FlightMission mission = backend->mission();
  pipeline::PipelineConfig pc = pipeline_config(fc, mission.goal);
  pc.external_neighbours = mission.external_neighbours;
  pc.global_map.origin = mission.global_map_origin;
  auto pipe = std::make_unique<pipeline::RobotPipeline>(pc, sensor_mount(fc.lidar));
  if (const char* e = pipe->configure_error()) {
    std::fprintf(stderr, "irbl-flight: pipeline: %s\n", e);
    return 2;
  }
  pipe->commit_memory();  // every page written before the RT groups start, mlockall() or not

  hal::linux_backend::FileLogWriter logw;
  hal::LogSink* log_map = nullptr;
  hal::LogSink* log_cell = nullptr;
  hal::LogSink* log_att = nullptr;
  if (!log_path.empty()) {
    // A file size limit (RLIMIT_FSIZE) must fail the log's writes (EFBIG, counted), not kill the flight.
    std::signal(SIGXFSZ, SIG_IGN);
    err = logw.open(log_path, identity);
    if (!err.empty()) {
      std::fprintf(stderr, "irbl-flight: log: %s\n", err.c_str());
      return 1;
    }
    log_map = logw.add_channel();
    log_cell = logw.add_channel();
    log_att = logw.add_channel();
  }

  pipeline::FailsafeMonitor failsafe(fc.failsafe);
  FlightState fs;
  RtExecutive exec;
  auto ns = [](double us) { return static_cast<std::int64_t>(us * 1e3); };
  auto period = [](const app::RateGroupSpec& g) { return static_cast<std::int64_t>(1e9 / g.rate_hz); };
  const int g_att = exec.add_group(
      {"attitude", period(fc.attitude), ns(fc.attitude.budget_us), fc.attitude.priority, fc.attitude.cpu});
  const int g_pos = exec.add_group(
      {"position", period(fc.position), ns(fc.position.budget_us), fc.position.priority, fc.position.cpu});
  const int g_cell = exec.add_group({"cell", period(fc.cell), ns(fc.cell.budget_us), fc.cell.priority, fc.cell.cpu});
  const int g_map =
      exec.add_group({"map", period(fc.map), ns(fc.map.budget_us + fc.planner.budget_us), fc.map.priority, fc.map.cpu});
  // A motor command older than one attitude period plus the ESC bus latency is stale.
  const std::int64_t esc_deadline_ns = 2 * period(fc.attitude);
  auto att = std::make_unique<AttitudeTask>(*pipe, *backend, backend->odometry(0), exec, failsafe, fs, log_att,
                                            esc_deadline_ns);
  auto pos = std::make_unique<PositionTask>(*pipe, backend->odometry(1), fs);
  auto cel = std::make_unique<CellTask>(*pipe, backend->odometry(2), log_cell);
  auto map = std::make_unique<MapTask>(*pipe, backend->lidar(), backend->odometry(3), log_map);
  auto plan = std::make_unique<PlanTask>(*pipe, *map);
  const auto planner_divider = static_cast<std::uint32_t>(std::lround(fc.map.rate_hz / fc.planner.rate_hz));
  bool ok = exec.add_task(g_att, *att, "attitude", 1, ns(fc.attitude.budget_us)) &&
            exec.add_task(g_pos, *pos, "position", 1, ns(fc.position.budget_us)) &&
            exec.add_task(g_cell, *cel, "cell", 1, ns(fc.cell.budget_us)) &&
            exec.add_task(g_map, *map, "map", 1, ns(fc.map.budget_us)) &&
            exec.add_task(g_map, *plan, "planner", planner_divider < 1 ? 1 : planner_divider, ns(fc.planner.budget_us));
  if (!ok) {
    std::fprintf(stderr, "irbl-flight: executive setup failed\n");
    return 1;
  }
  exec.set_thread_start_hook(&app::mark_rt_thread);

  // ---- run ---------------------------------------------------------------------------------------
  std::fputs(identity.c_str(), stderr);
  if (!log_path.empty()) logw.start();
  backend->start();
  // Let the first LiDAR frame and odometry arrive before the RT groups begin.
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const hal::linux_backend::RtSetupReport setup = exec.start();
  if (!setup.warnings.empty()) std::fprintf(stderr, "irbl-flight: warning: %s", setup.warnings.c_str());
  // systemd Type=notify readiness + watchdog (no-op without $NOTIFY_SOCKET).
  app::SdNotifier notifier(fc.failsafe.hover_before_land_ns + fc.failsafe.land_duration_ns);
  notifier.ready("flying: " + std::to_string(exec.group_count()) + " rate groups running");
  const auto t_start = std::chrono::steady_clock::now();
  const std::int64_t start_ns = clock.now_ns();
  // Failsafe-test fault injections (SITL): each fires once, at its time after the start.
  struct Injection {
    double at_s;
    bool (FlightBackend::*inject)();
    const char* done;
    const char* option;
    const char* cannot;
    bool fired = false;
  };
  std::array<Injection, 3> injections{{
      {stop_esc_at, &FlightBackend::silence_esc, "ESCs silenced", "--stop-esc-at", "silence its ESCs"},
      {odometry_fault_at, &FlightBackend::inject_odometry_fault, "odometry integrity fault injected",
       "--odometry-fault-at", "inject one"},
      {stop_lidar_at, &FlightBackend::silence_lidar, "LiDAR stopped", "--stop-lidar-at", "silence its LiDAR"},
  }};
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  };
  while (elapsed_s() < duration && !backend->finished()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    notifier.tick(clock.now_ns(), fs.mode.load(std::memory_order_relaxed) == pipeline::VehicleMode::kNominal,
                  fs.heartbeat.load(std::memory_order_relaxed));
    for (Injection& inj : injections) {
      if (inj.fired || inj.at_s < 0 || elapsed_s() < inj.at_s) continue;
      inj.fired = true;
      if ((backend.get()->*inj.inject)()) {
        std::fprintf(stderr, "irbl-flight: %s (test)\n", inj.done);
      } else {
        std::fprintf(stderr, "irbl-flight: %s: backend %s cannot %s\n", inj.option, backend->name(), inj.cannot);
      }
    }
  }
  notifier.stopping();
  exec.stop();
  backend->stop();
  if (!log_path.empty()) logw.stop();
  const std::uint64_t rt_allocs = app::rt_allocations();

  // ---- report ----------------------------------------------------------------------------------
  nlohmann::json rep;
  rep["build"] = identity;
  rep["hal"] = hal_name;
  rep["vehicle"] = backend->vehicle();
  rep["duration_s"] = duration;
  rep["clock_start_ns"] = start_ns;  // HAL clock at the start of the run (event times are relative to it)
  rep["rt"] = {{"memory_locked", setup.memory_locked},
               {"groups_fifo", setup.groups_fifo},
               {"groups_pinned", setup.groups_pinned},
               {"warnings", setup.warnings}};
  rep["allocations_after_init"] = rt_allocs;
  nlohmann::json tasks = nlohmann::json::array();
  nlohmann::json groups = nlohmann::json::array();
  for (std::size_t g = 0; g < exec.group_count(); ++g) {
    groups.push_back(perf_json(exec.group(g).perf));
    for (const auto& slot : exec.group(g).tasks) tasks.push_back(perf_json(slot.perf));
  }
  rep["tasks"] = tasks;
  rep["groups"] = groups;
  nlohmann::json events = nlohmann::json::array();
  for (std::size_t i = 0; i < failsafe.events().size(); ++i) {
    const auto* e = failsafe.events().at(i);
    events.push_back({{"t_s", 1e-9 * static_cast<double>(e->stamp_ns - start_ns)},
                      {"mode", pipeline::to_string(e->mode)},
                      {"reason", pipeline::to_string(e->reason)}});
  }
  rep["failsafe_events"] = events;
  rep["final_mode"] = pipeline::to_string(failsafe.mode());
  rep["esc_commands_rejected"] = att->esc_rejected;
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
