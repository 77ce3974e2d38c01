// irbl-flight: the flight binary. Wires a HAL backend to the per-robot pipeline under the RT
// executive (one periodic thread per rate group), watches deadlines and sensors with the failsafe
// monitor, and writes a timing report.
//   irbl-flight --hal sim --scenario forest --robots 1 --duration 20 --timing-report FILE
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "build_info.hpp"
#include "flight_config.hpp"
#include "irbl/hal/linux/file_log_writer.hpp"
#include "irbl/hal/linux/monotonic_clock.hpp"
#include "irbl/hal/linux/rt_executive.hpp"
#include "irbl/hal/sim/world_generators.hpp"
#include "irbl/pipeline/failsafe_monitor.hpp"
#include "irbl/pipeline/robot_pipeline.hpp"
#include "preflight/preflight.hpp"  // issue 10
#include "sd_notify.hpp"            // issue 10
#include "rt_alloc_counter.hpp"
#include "sitl_world.hpp"

using namespace irbl;
using hal::linux_backend::RtExecutive;
using hal::linux_backend::RtTask;

namespace {

pipeline::PoseEstimate pose_of(const hal::OdometrySample& o) {
  pipeline::PoseEstimate p;
  p.stamp_ns = o.stamp_ns;
  p.p = o.position;
  p.v = o.velocity;
  p.q = o.attitude;
  return p;
}

// Shared, written by the attitude group only (the failsafe authority); read by the others.
struct FlightState {
  std::atomic<pipeline::VehicleMode> mode{pipeline::VehicleMode::kNominal};
  std::atomic<std::uint64_t> heartbeat{0};  ///< attitude cycles (the systemd watchdog feeds on it)
};

struct MapTask final : RtTask {
  pipeline::RobotPipeline& pipe;
  hal::LidarSource& lidar;
  hal::OdometrySource& odom;
  hal::LogSink* log;
  hal::OdometrySample last{};
  StaticVector<estimation::ScanPoint, cap::kMaxScanPoints> points;
  std::uint32_t seq = 0;
  MapTask(pipeline::RobotPipeline& p, hal::LidarSource& l, hal::OdometrySource& o, hal::LogSink* lg)
      : pipe(p), lidar(l), odom(o), log(lg) {}
  void run(std::int64_t now) override {
    (void)odom.poll(last);
    const hal::LidarFrame* f = lidar.acquire_frame();
    if (!f) return;
    points.clear();
    for (std::uint32_t i = 0; i < f->count; ++i) {
      const hal::LidarPoint& lp = f->points[i];
      (void)points.push_back(estimation::ScanPoint{Vec3(lp.x, lp.y, lp.z), static_cast<double>(lp.reflectivity),
                                                   f->stamp_ns + lp.dt_ns});
    }
    lidar.release_frame(f);
    const pipeline::MapStepReport rep = pipe.step_map(now, points.span(), pose_of(last));
    if (log) {
      hal::LogRecord r;
      r.stamp_ns = now;
      r.kind = 1;  // map step
      r.seq = seq++;
      r.values[0] = rep.points_in;
      r.values[1] = rep.insert.hits;
      r.values[2] = static_cast<double>(rep.query.found);
      r.values[3] = rep.markers;
      (void)log->write(r);
    }
  }
};

struct PlanTask final : RtTask {
  pipeline::RobotPipeline& pipe;
  MapTask& map;  // same thread: reads the map task's latest pose
  PlanTask(pipeline::RobotPipeline& p, MapTask& m) : pipe(p), map(m) {}
  void run(std::int64_t now) override { (void)pipe.step_plan(now, pose_of(map.last)); }
};

struct CellTask final : RtTask {
  pipeline::RobotPipeline& pipe;
  hal::OdometrySource& odom;
  hal::LogSink* log;
  hal::OdometrySample last{};
  std::uint32_t seq = 0;
  CellTask(pipeline::RobotPipeline& p, hal::OdometrySource& o, hal::LogSink* lg) : pipe(p), odom(o), log(lg) {}
  void run(std::int64_t now) override {
    (void)odom.poll(last);
    const cell::CellStatus st = pipe.step_cell(now, pose_of(last));
    if (log) {
      const cell::CellOutput& o = pipe.last_cell_output();
      hal::LogRecord r;
      r.stamp_ns = now;
      r.kind = 2;  // cell step: c_B, proj_W, status, samples
      r.seq = seq++;
      r.values[0] = o.c_b.x();
      r.values[1] = o.c_b.y();
      r.values[2] = o.c_b.z();
      r.values[3] = o.proj_w.x();
      r.values[4] = o.proj_w.y();
      r.values[5] = o.proj_w.z();
      r.values[6] = static_cast<double>(st);
      r.values[7] = o.diag.sample_count;
      r.values[8] = o.beta;
      (void)log->write(r);
    }
  }
};

struct PositionTask final : RtTask {
  pipeline::RobotPipeline& pipe;
  hal::OdometrySource& odom;
  FlightState& fs;
  hal::OdometrySample last{};
  PositionTask(pipeline::RobotPipeline& p, hal::OdometrySource& o, FlightState& f) : pipe(p), odom(o), fs(f) {}
  void run(std::int64_t now) override {
    (void)odom.poll(last);
    (void)pipe.step_position(now, pose_of(last), fs.mode.load(std::memory_order_relaxed));
  }
};

struct AttitudeTask final : RtTask {
  pipeline::RobotPipeline& pipe;
  app::SitlWorld& world;
  hal::OdometrySource& odom;
  RtExecutive& exec;
  pipeline::FailsafeMonitor& failsafe;
  FlightState& fs;
  hal::LogSink* log;
  hal::OdometrySample last{};
  bool armed = false;
  std::uint32_t seq = 0;
  AttitudeTask(pipeline::RobotPipeline& p, app::SitlWorld& w, hal::OdometrySource& o, RtExecutive& e,
               pipeline::FailsafeMonitor& f, FlightState& s, hal::LogSink* lg)
      : pipe(p), world(w), odom(o), exec(e), failsafe(f), fs(s), log(lg) {}
  void run(std::int64_t now) override {
    fs.heartbeat.fetch_add(1, std::memory_order_relaxed);
    if (!armed) {
      failsafe.arm(now);
      armed = true;
    }
    if (odom.poll(last)) failsafe.on_sensor(pipeline::Sensor::kOdometry, last.stamp_ns);
    failsafe.on_sensor(pipeline::Sensor::kLidar, world.last_frame_ns());
    // SITL's reference vehicle has no IMU or ESC link to lose: they count as alive.
    failsafe.on_sensor(pipeline::Sensor::kImu, now);
    failsafe.on_sensor(pipeline::Sensor::kEsc, now);
    for (std::size_t g = 0; g < exec.group_count(); ++g) {
      failsafe.on_group_misses(g, exec.consecutive_misses(g), now);
    }
    const pipeline::VehicleMode before = fs.mode.load(std::memory_order_relaxed);
    const pipeline::VehicleMode mode = failsafe.update(now);
    fs.mode.store(mode, std::memory_order_relaxed);
    // The SE(3) attitude loop + mixer drive the ESCs here on the quadrotor; SITL's reference
    // vehicle takes the position reference directly.
    world.command(pipe.latest_reference());
    if (log && mode != before) {
      hal::LogRecord r;
      r.stamp_ns = now;
      r.kind = 3;  // mode change
      r.seq = seq++;
      r.values[0] = static_cast<double>(mode);
      (void)log->write(r);
    }
  }
};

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
  double duration = 20.0, stop_lidar_at = -1.0;
  std::uint64_t seed = 1;
  bool version = false;
  cli.add_flag("--version", version, "print build identity and capacities, then exit");
  cli.add_option("--hal", hal_name, "backend: sim (SITL), linux (real drivers), replay (captures)")
      ->check(CLI::IsMember({"sim", "linux", "replay"}));
  cli.add_option("--config", config_path, "flight configuration (TOML)");
  cli.add_option("--scenario", scenario, "sim: world generator (single, crossing, crossing-obstacles, forest)");
  cli.add_option("--world", world_file, "sim: load the world JSON instead");
  cli.add_option("--robots", robots, "sim: robots (SITL flies robot 0 under the executive)")->check(CLI::Range(1, 1));
  cli.add_option("--seed", seed, "sim: world seed");
  cli.add_option("--duration", duration, "seconds to run")->check(CLI::Range(0.5, 86400.0));
  cli.add_option("--timing-report", report_path, "write the JSON timing report here");
  cli.add_option("--log", log_path, "binary flight log (convert with irbl-logconv)");
  cli.add_option("--stop-lidar-at", stop_lidar_at, "sim: silence the LiDAR after this many seconds (failsafe test)");
  // ---- issue 10: preflight self-test ----
  bool preflight = false;
  std::string preflight_only, sys_root;
  cli.add_flag("--preflight", preflight, "check this machine against --config, print a PASS/WARN/FAIL table; exit 1 on FAIL");
  cli.add_option("--only", preflight_only, "preflight: comma-separated checks to run (default: all)");
  cli.add_option("--sys-root", sys_root, "preflight: read /sys from this prefix (tests with fake trees)");
  CLI11_PARSE(cli, argc, argv);
  const std::string identity = app::build_info_text("irbl-flight");
  if (version) {
    std::fputs(identity.c_str(), stdout);
    return 0;
  }
  if (preflight) return app::preflight::run_cli(config_path, log_path, preflight_only, sys_root);
  if (hal_name != "sim") {
    std::fprintf(stderr, "irbl-flight: --hal %s is not available in this build yet (drivers: later milestone)\n",
                 hal_name.c_str());
    return 2;
  }

  app::FlightConfig fc;
  if (!config_path.empty()) {
    const std::string err = app::load_flight_config(config_path, fc);
    if (!err.empty()) {
      std::fprintf(stderr, "irbl-flight: config error: %s\n", err.c_str());
      return 2;
    }
  }

  // ---- init: everything is allocated here, before the executive starts -----------------------
  hal::sim::World world;
  std::string err;
  if (!world_file.empty()) {
    if (!world.load(world_file, &err)) {
      std::fprintf(stderr, "irbl-flight: %s\n", err.c_str());
      return 1;
    }
  } else {
    hal::sim::GeneratorParams gp;
    if (!hal::sim::parse_scenario(scenario, &gp.scenario)) {
      std::fprintf(stderr, "irbl-flight: unknown scenario '%s'\n", scenario.c_str());
      return 2;
    }
    gp.robots = 1;
    gp.seed = seed;
    gp.delta = fc.cell_params.delta;
    hal::sim::GeneratorInfo info;
    world = hal::sim::generate_world(gp, &info);
    if (!info.ok) {
      std::fprintf(stderr, "irbl-flight: world: %s\n", info.message.c_str());
      return 1;
    }
  }
  const auto& task = world.tasks().at(0);
  pipeline::PipelineConfig pc;
  pc.cell = fc.cell_params;
  pc.goal = task.goal;
  pc.external_neighbours = true;  // SITL with one robot: nobody else to see
  pc.global_map.origin = Vec3(0.5 * (task.start.x() + task.goal.x()) - 50.0, 0.5 * (task.start.y() + task.goal.y()) - 50.0, -1.0);
  auto pipe = std::make_unique<pipeline::RobotPipeline>(pc, pipeline::SensorMount{});
  if (const char* e = pipe->configure_error()) {
    std::fprintf(stderr, "irbl-flight: pipeline: %s\n", e);
    return 2;
  }
  hal::linux_backend::MonotonicClock clock;
  simulator::VehicleState s0;
  s0.p = task.start;
  const Vec3 d = task.goal - task.start;
  s0.q = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Vec3::UnitZ()));
  hal::sim::LidarConfig lc;
  lc.seed = seed;
  auto sitl = std::make_unique<app::SitlWorld>(world, clock, s0, lc);

  hal::linux_backend::FileLogWriter logw;
  hal::LogSink* log_map = nullptr;
  hal::LogSink* log_cell = nullptr;
  hal::LogSink* log_att = nullptr;
  if (!log_path.empty()) {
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
  const int g_att = exec.add_group({"attitude", period(fc.attitude), ns(fc.attitude.budget_us), fc.attitude.priority, fc.attitude.cpu});
  const int g_pos = exec.add_group({"position", period(fc.position), ns(fc.position.budget_us), fc.position.priority, fc.position.cpu});
  const int g_cell = exec.add_group({"cell", period(fc.cell), ns(fc.cell.budget_us), fc.cell.priority, fc.cell.cpu});
  const int g_map = exec.add_group({"map", period(fc.map), ns(fc.map.budget_us + fc.planner.budget_us), fc.map.priority, fc.map.cpu});
  auto att = std::make_unique<AttitudeTask>(*pipe, *sitl, sitl->odometry(0), exec, failsafe, fs, log_att);
  auto pos = std::make_unique<PositionTask>(*pipe, sitl->odometry(1), fs);
  auto cel = std::make_unique<CellTask>(*pipe, sitl->odometry(2), log_cell);
  auto map = std::make_unique<MapTask>(*pipe, *sitl, sitl->odometry(3), log_map);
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
  sitl->start();
  // Let the first LiDAR frame and odometry arrive before the RT groups begin.
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  const hal::linux_backend::RtSetupReport setup = exec.start();
  if (!setup.warnings.empty()) std::fprintf(stderr, "irbl-flight: warning: %s", setup.warnings.c_str());
  // issue 10: systemd Type=notify readiness + watchdog (no-op without $NOTIFY_SOCKET).
  app::SdNotifier notifier(fc.failsafe.hover_before_land_ns + fc.failsafe.land_duration_ns);
  notifier.ready("flying: " + std::to_string(exec.group_count()) + " rate groups running");
  const auto t_start = std::chrono::steady_clock::now();
  const std::int64_t start_ns = clock.now_ns();
  bool lidar_stopped = false;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() < duration) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    notifier.tick(clock.now_ns(), fs.mode.load(std::memory_order_relaxed) == pipeline::VehicleMode::kNominal,
                  fs.heartbeat.load(std::memory_order_relaxed));
    if (!lidar_stopped && stop_lidar_at >= 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count() >= stop_lidar_at) {
      sitl->stop_lidar();
      lidar_stopped = true;
      std::fprintf(stderr, "irbl-flight: LiDAR stopped (test)\n");
    }
  }
  notifier.stopping();
  exec.stop();
  sitl->stop();
  if (!log_path.empty()) logw.stop();
  const std::uint64_t rt_allocs = app::rt_allocations();

  // ---- report ----------------------------------------------------------------------------------
  nlohmann::ordered_json rep;  // ordered: the build identity heads the report
  rep["build"] = identity;
  rep["hal"] = hal_name;
  rep["vehicle"] = "reference";
  rep["duration_s"] = duration;
  rep["rt"] = {{"memory_locked", setup.memory_locked}, {"groups_fifo", setup.groups_fifo},
               {"groups_pinned", setup.groups_pinned}, {"warnings", setup.warnings}};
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
    events.push_back({{"t_s", 1e-9 * static_cast<double>(e->stamp_ns - start_ns)}, {"mode", pipeline::to_string(e->mode)},
                      {"reason", pipeline::to_string(e->reason)}});
  }
  rep["failsafe_events"] = events;
  rep["final_mode"] = pipeline::to_string(failsafe.mode());
  const auto& truth = sitl->truth();
  rep["final_position"] = {truth.p.x(), truth.p.y(), truth.p.z()};
  rep["goal"] = {task.goal.x(), task.goal.y(), task.goal.z()};
  rep["lidar_frames_dropped"] = sitl->frames_dropped();
  rep["log_records"] = logw.written();
  rep["log_dropped"] = logw.dropped();
  rep["systemd"] = {{"notify", notifier.enabled()}, {"watchdog_us", notifier.watchdog_ns() / 1000},
                    {"watchdog_feeds", notifier.feeds()}, {"watchdog_extended", notifier.extended()}};
  const std::string text = rep.dump(2);
  if (!report_path.empty()) {
    std::ofstream(report_path) << text << "\n";
  }
  std::fprintf(stderr, "irbl-flight: %.1f s, allocations after init %llu, final mode %s\n", duration,
               static_cast<unsigned long long>(rt_allocs), pipeline::to_string(failsafe.mode()));
  for (const auto& t : tasks) {
    std::fprintf(stderr, "  %-9s runs %6llu  p50 %8.1f us  p99 %8.1f us  max %8.1f us  budget %8.1f us  overruns %llu\n",
                 t["name"].get<std::string>().c_str(), static_cast<unsigned long long>(t["runs"].get<std::uint64_t>()),
                 t["p50_us"].get<double>(), t["p99_us"].get<double>(), t["max_us"].get<double>(),
                 t["budget_us"].get<double>(), static_cast<unsigned long long>(t["overruns"].get<std::uint64_t>()));
  }
  return 0;
}
