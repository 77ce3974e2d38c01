// irbl-sim: the multi-UAV simulator and the paper's experiments.
//   irbl-sim run   --scenario S --robots N --fov F --delta D --method M --seed S [--tau T]
//                  [--world FILE] --out DIR
//   irbl-sim table --paper {K|K..L|K,L} --repeats R --jobs J --out DIR [--list]
//   irbl-sim table --scale [--scenario S] [--robots LIST] [--fovs F,..] [--deltas D,..]
//                  [--seeds LIST | --repeats R] --jobs J --out DIR [--list | --collect]
//   irbl-sim ablate --paper {K|K..L|K,L} --set KEY=VALUE... [--base-set KEY=VALUE...] --repeats R
//   irbl-sim params
//   irbl-sim plot  --out DIR
//   irbl-sim demo  [--out DIR]
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ablation.hpp"
#include "build_info.hpp"
#include "irbl/models/world_generators.hpp"
#include "metrics.hpp"
#include "multi_robot_sim.hpp"
#include "paper_tables.hpp"
#include "pipeline_parameters.hpp"
#include "scale_table.hpp"
#include "table_runner.hpp"
#include "trace_recorder.hpp"
#ifdef IRBL_HAVE_ROS
#include "sim_bag_recorder.hpp"  // app/ros: linked in only when ROS 1 is found
#endif

namespace fs = std::filesystem;
using namespace irbl;

namespace {

bool parse_fov(const std::string& s, cell::FieldOfView& f) {
  if (s == "lim") f = cell::FieldOfView::lim();
  else if (s == "half") f = cell::FieldOfView::half();
  else if (s == "full") f = cell::FieldOfView::full();
  else if (s == "2d") f = cell::FieldOfView::planar_2d();
  else {
    double a = 0, b = 0, c = 0;
    char tail = 0;
    if (std::sscanf(s.c_str(), "%lf,%lf,%lf%c", &a, &b, &c, &tail) != 3) return false;
    f = cell::FieldOfView{a, b, c};
  }
  return true;
}

struct RunArgs {
  std::string scenario = "forest";
  int robots = 5;
  std::string fov = "half";
  double delta = 0.2;
  std::string method = "irbl";
  std::uint64_t seed = 1;
  double tau = std::nan("");
  double path_length = std::nan("");  ///< single/forest start-to-goal distance (NaN: the generator's 35 m)
  std::string world_file;
  std::string world_cache;  ///< directory of generated worlds shared by runs (see world_cache_path)
  std::string out = "build/sim/run";
  bool perfect_sensing = false;
  double max_time = 150.0;
  double lidar_pps = 40000.0;
  std::string lidar_mount = "upright";
  bool sensor_band = true;
  double blind_coast = std::nan("");
  bool symmetric_slab = false;
  int threads = 2;
  double sample_spacing = 0.2;
  bool plot = true;
  bool quiet = false;
  bool deterministic = false;
  std::string vehicle = "quadrotor";
  double mpc_qv = std::nan("");
  double lookahead = std::nan("");
  std::string bag;    ///< rosbag output (ROS builds only)
  std::string trace;  ///< per-window decision trace (CSV)
  std::vector<std::string> sets;  ///< --set KEY=VALUE (pipeline_parameters.hpp)
};

/// CLI validator of one KEY=VALUE (the key known, the value parsed and in range).
std::string check_assignment(const std::string& kv) {
  if (kv.find('\'') != std::string::npos) return "'" + kv + "': no quotes";
  pipeline::PipelineConfig pc;
  return app::set_pipeline_parameter(pc, kv);
}

void add_run_options(CLI::App* c, RunArgs& a) {
  c->add_option("--scenario", a.scenario,
                "single | crossing | crossing-obstacles | forest | swarm | swarm-forest | swap | swap-forest (scale "
                "scenarios: starts 10.68 m apart whatever N, the crossing's spacing at N = 10)");
  c->add_option("--robots", a.robots, "number of robots N")
      ->check(CLI::Range(1, static_cast<int>(simulator::kMaxRobots)));
  c->add_option("--fov", a.fov, "lim | half | full | 2d | fx,fz,fa (degrees)");
  c->add_option("--delta", a.delta, "robot radius delta (m)")->check(CLI::Range(0.05, 2.0));
  c->add_option("--method", a.method, "irbl | rbl")->check(CLI::IsMember({"irbl", "rbl"}));
  c->add_option("--seed", a.seed, "seed of the world, sensors and noise");
  c->add_option("--tau", a.tau, "target traversability tau (m); default: the scenario's paper value");
  c->add_option("--path-length", a.path_length, "single, forest: start-to-goal distance (m); default 35")
      ->check(CLI::Range(5.0, 90.0));
  c->add_option("--world", a.world_file, "load the world from this JSON instead of generating it");
  c->add_option("--world-cache", a.world_cache,
                "reuse the generated world from this directory (same scenario, robots, seed, delta, tau), else "
                "generate and store it there; the table runner uses it so a world is tuned once for all FoV rows");
  c->add_option("--out", a.out, "output directory");
  c->add_flag("--perfect-sensing", a.perfect_sensing, "ground-truth neighbours, odometry and LiDAR (ablation)");
  c->add_option("--max-time", a.max_time, "simulated time limit (s); robots not at the goal by then timed out");
  c->add_option("--lidar-pps", a.lidar_pps, "simulated LiDAR points per second per robot (MID-360: 200000)");
  c->add_option("--lidar-mount", a.lidar_mount,
                "upright (-7..52 deg, blind below) | inverted (-52..7 deg, the paper's platforms, blind above)")
      ->check(CLI::IsMember({"upright", "inverted"}));
  c->add_flag("!--no-sensor-band", a.sensor_band,
              "let W reach elevations the LiDAR does not see (the FoV preset alone; ablation)");
  c->add_option("--blind-coast", a.blind_coast,
                "hold a neighbour track lost outside the LiDAR's vertical window this long (s; default 2; 1 = off)")
      ->check(CLI::Range(1.0, 30.0));
  c->add_flag("--symmetric-cell-slab", a.symmetric_slab,
              "cut the cell's geofence slab to p.z +- (distance to the floor or ceiling) so B's centroid is level "
              "with the robot (ablation)");
  c->add_option("--threads", a.threads, "robots stepped in parallel (results do not depend on it)");
  c->add_option("--sample-spacing", a.sample_spacing, "cell sample spacing h (m)");
  c->add_flag("!--no-plot", a.plot, "do not render top.png");
  c->add_flag("--quiet", a.quiet, "no progress on stderr");
  c->add_flag("--deterministic", a.deterministic, "write wall time as null so equal seeds give equal files");
  c->add_option("--vehicle", a.vehicle, "quadrotor (rigid body + SE(3) + mixer) | reference (flies the MPC reference)")
      ->check(CLI::IsMember({"quadrotor", "reference"}));
  c->add_option("--mpc-velocity-weight", a.mpc_qv, "MPC q_v on x, y, z (default: the core's)")->check(CLI::Range(0.0, 100.0));
  c->add_option("--waypoint-lookahead", a.lookahead, "moving-waypoint look-ahead on the A* path (m)")
      ->check(CLI::Range(0.1, 20.0));
  auto* bag = c->add_option("--bag", a.bag, "also write a rosbag (odometry, clouds, Fig. 6 markers; needs a ROS build)");
  c->add_option("--trace", a.trace,
                "also write a CSV row per robot per 100 ms window: waypoint, A* path, c_B, proj_W(c_B), p^D, "
                "beta, p_bar, cell flags")
      ->excludes(bag);
  c->add_option("--set", a.sets, "KEY=VALUE: set a pipeline parameter (irbl-sim params lists them); repeatable, the last wins")
      ->check(check_assignment)
      ->take_all();
}

/// The cache file of the world a run would generate, "" without --world-cache. The key is every
/// generator input; the table runner empties the cache when it starts, so a changed generator is
/// never read from an older build's file.
std::string world_cache_path(const RunArgs& a) {
  if (a.world_cache.empty()) return "";
  char key[256];
  char length[32] = "";
  if (std::isfinite(a.path_length)) std::snprintf(length, sizeof(length), "_L%.6g", a.path_length);
  std::snprintf(key, sizeof(key), "%s_n%d_s%llu_d%.6g_t%.6g%s.json", a.scenario.c_str(), a.robots,
                static_cast<unsigned long long>(a.seed), a.delta, a.tau, length);
  return a.world_cache + "/" + key;
}

std::string plot_script() {
  if (const char* env = std::getenv("IRBL_PLOT_SCRIPT")) return env;
  return IRBL_PLOT_SCRIPT;
}

int render_plot(const std::string& dir) {
  // Debian's interpreter: it has python3-matplotlib (another python3 may come first on PATH).
  const char* py = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = std::string(py) + " '" + plot_script() + "' --csv '" + dir + "/trajectories.csv' --world '" + dir +
                          "/world.json' --out '" + dir + "/top.png'";
  return std::system(cmd.c_str());
}

int do_run(const RunArgs& a) {
  models::Scenario sc{};
  if (!models::parse_scenario(a.scenario, &sc)) {
    std::fprintf(stderr, "irbl-sim: unknown scenario '%s'\n", a.scenario.c_str());
    return 2;
  }
  simulator::SimOptions opt;
  if (!parse_fov(a.fov, opt.fov)) {
    std::fprintf(stderr, "irbl-sim: bad --fov '%s' (lim, half, full, 2d or fx,fz,fa)\n", a.fov.c_str());
    return 2;
  }
  opt.method = a.method == "rbl" ? simulator::Method::kRbl : simulator::Method::kIrbl;
  if (opt.method == simulator::Method::kRbl) opt.fov = cell::FieldOfView::planar_2d();
  opt.delta = a.delta;
  opt.seed = a.seed;
  opt.perfect_sensing = a.perfect_sensing;
  opt.max_time_s = a.max_time;
  opt.lidar_points_per_second = a.lidar_pps;
  opt.lidar_mount = a.lidar_mount == "inverted" ? simulator::LidarMount::kInverted : simulator::LidarMount::kUpright;
  opt.sensor_band = a.sensor_band;
  opt.blind_coast_s = a.blind_coast;
  opt.symmetric_cell_slab = a.symmetric_slab;
  opt.threads = a.threads;
  opt.cell_sample_spacing = a.sample_spacing;
  opt.progress = !a.quiet;
  opt.mpc_velocity_weight = a.mpc_qv;
  opt.waypoint_lookahead = a.lookahead;
  opt.vehicle = a.vehicle == "reference" ? simulator::VehicleKind::kReference : simulator::VehicleKind::kQuadrotor;
  opt.overrides = a.sets;

  std::error_code ec;
  fs::create_directories(a.out, ec);
  models::World world;
  std::string err;
  if (!a.world_file.empty()) {
    if (!world.load(a.world_file, &err)) {
      std::fprintf(stderr, "irbl-sim: %s\n", err.c_str());
      return 1;
    }
  } else if (const std::string cached = world_cache_path(a); !cached.empty() && fs::exists(cached) &&
                                                               world.load(cached, &err)) {
    // Generated by an earlier run of the same sweep (the generator is deterministic).
  } else {
    models::GeneratorParams gp;
    gp.scenario = sc;
    gp.robots = static_cast<std::size_t>(a.robots);
    gp.seed = a.seed;
    gp.delta = a.delta;
    gp.target_tau = a.tau;
    if (std::isfinite(a.path_length)) gp.path_length = a.path_length;
    models::GeneratorInfo info;
    world = models::generate_world(gp, &info);
    if (!info.ok) {
      std::fprintf(stderr, "irbl-sim: world generation failed: %s\n", info.message.c_str());
      return 1;
    }
    if (!cached.empty()) {
      // Write then rename: a parallel run of the same sweep sees the whole file or none.
      std::error_code wec;
      fs::create_directories(a.world_cache, wec);
      const std::string tmp = cached + ".tmp" + std::to_string(::getpid());
      if (world.save(tmp, &err)) fs::rename(tmp, cached, wec);
      if (wec) fs::remove(tmp, wec);
      err.clear();
    }
  }
  if (!world.save(a.out + "/world.json", &err)) {
    std::fprintf(stderr, "irbl-sim: %s\n", err.c_str());
    return 1;
  }

  simulator::MultiRobotSim sim;
  err = sim.init(world, opt);
  if (!err.empty()) {
    std::fprintf(stderr, "irbl-sim: %s\n", err.c_str());
    return 1;
  }
  std::unique_ptr<simulator::StepRecorder> bag;
  if (!a.bag.empty()) {
#ifdef IRBL_HAVE_ROS
    bag = rosapp::make_sim_bag_recorder(a.bag, &err);
    if (!bag) {
      std::fprintf(stderr, "irbl-sim: %s\n", err.c_str());
      return 1;
    }
    sim.set_recorder(bag.get());
#else
    std::fprintf(stderr, "irbl-sim: --bag needs a build with ROS 1 (toolchain/install-deps.sh --ros, reconfigure)\n");
    return 2;
#endif
  }
  std::unique_ptr<simulator::TraceRecorder> trace;
  if (!a.trace.empty()) {
    trace = simulator::TraceRecorder::open(a.trace, &err);
    if (!trace) {
      std::fprintf(stderr, "irbl-sim: %s\n", err.c_str());
      return 1;
    }
    sim.set_recorder(trace.get());
  }
  std::vector<Vec3> goals;
  std::vector<double> deltas;
  for (const auto& t : world.tasks()) {
    goals.push_back(t.goal);
    deltas.push_back(a.delta);
  }
  sim::MetricsConfig mc;
  sim::MetricsRecorder rec(mc, goals, deltas, &world);
  if (!a.quiet) {
    std::fprintf(stderr, "irbl-sim: %s, %zu robots, fov {%g,%g,%g}, delta %.2f, %s, seed %llu, tau %.3f\n",
                 a.scenario.c_str(), goals.size(), opt.fov.fx_deg, opt.fov.fz_deg, opt.fov.fa_deg, a.delta,
                 a.method.c_str(), static_cast<unsigned long long>(a.seed), world.tau.value);
  }
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(rec);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (trace && !trace->finish(&err)) {
    std::fprintf(stderr, "irbl-sim: %s: %s\n", a.trace.c_str(), err.c_str());
    return 1;
  }

  sim::RunInfo ri;
  ri.scenario = a.scenario;
  ri.method = a.method;
  ri.robots = goals.size();
  ri.fov_deg = {opt.fov.fx_deg, opt.fov.fz_deg, opt.fov.fa_deg};
  ri.delta = a.delta;
  ri.tau = world.tau.value;
  ri.seed = a.seed;
  ri.wall_s = wall;
  ri.sim_s = sim.sim_time_s();
  ri.include_wall_time = !a.deterministic;
  ri.lidar_mount = a.lidar_mount;
  ri.perfect_sensing = a.perfect_sensing;
  if (const cell::SensorBand b = sim.sensor_band(); !b.unlimited()) {
    ri.band_deg = {b.elevation_min_deg, b.elevation_max_deg};
  }
  const sim::RunSummary sum = rec.summary();
  if (!sim::write_text_file(a.out + "/metrics.json", sim::metrics_json(ri, mc, rec.robots(), sum), &err) ||
      !sim::write_text_file(a.out + "/trajectories.csv", sim::trajectories_csv(rec.rows()), &err)) {
    std::fprintf(stderr, "irbl-sim: %s\n", err.c_str());
    return 1;
  }
  if (!a.quiet) {
    std::fprintf(stderr,
                 "irbl-sim: done: sim %.1f s in %.1f s wall (%.1fx real time); reached %zu/%zu, l %.2f m, t %.2f s, "
                 "v %.2f m/s, d_min %.3f m, d_obs_min %.3f m, collisions %llu\n",
                 ri.sim_s, wall, ri.sim_s / wall, sum.reached, sum.robots, sum.l, sum.t, sum.v_mean, sum.d_min,
                 sum.d_obs_min, static_cast<unsigned long long>(sum.collisions));
  }
  if (a.plot && render_plot(a.out) != 0) {
    std::fprintf(stderr, "irbl-sim: plotting failed (python3 + matplotlib needed); metrics are written\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"irbl-sim: communication-free multi-UAV simulator running the iRBL flight pipeline"};
  cli.require_subcommand(0, 1);
  bool version = false;
  cli.add_flag("--version", version, "print build identity and exit");

  RunArgs run_args;
  CLI::App* run = cli.add_subcommand("run", "one simulation run: metrics.json, trajectories.csv, top.png");
  add_run_options(run, run_args);

  simulator::TableArgs table_args;
  CLI::App* table = cli.add_subcommand(
      "table", "reproduce a table of the paper's section V (--paper), or run the scale sweep (--scale)");
  std::string table_list;
  auto* paper = table->add_option("--paper", table_list, "table number 1..5 (5: the field experiments), or several in one pool: 1..4 or 1,3")
                    ->check([](const std::string& s) {
                      std::vector<int> v;
                      std::string err;
                      return simulator::parse_table_list(s, &v, &err) ? std::string() : err;
                    });
  bool scale = false;
  simulator::ScaleArgs scale_args;
  std::string scale_robots, scale_seeds;
  auto* scale_flag = table->add_flag("--scale", scale,
                                     "the scale sweep instead of a paper table: N x FoV x delta x seeds runs of a "
                                     "scale scenario, written to DIR/scale.md and .csv")
                         ->excludes(paper);
  const auto int_list = [](int lo, int hi) {
    return [lo, hi](const std::string& s) {
      std::vector<int> v;
      std::string err;
      return simulator::parse_int_list(s, lo, hi, &v, &err) ? std::string() : err;
    };
  };
  table->add_option("--scenario", scale_args.scenario, "--scale: swarm (default) | swarm-forest | swap | swap-forest")
      ->check(CLI::IsMember({"swarm", "swarm-forest", "swap", "swap-forest"}))
      ->needs(scale_flag);
  table->add_option("--robots", scale_robots, "--scale: robot counts N (default 10,20,30,50)")
      ->check(int_list(1, static_cast<int>(simulator::kMaxRobots)))
      ->needs(scale_flag);
  table->add_option("--fovs", scale_args.fovs, "--scale: FoV presets (default full,half)")
      ->delimiter(',')
      ->check(CLI::IsMember({"lim", "half", "full"}))
      ->needs(scale_flag);
  table->add_option("--deltas", scale_args.deltas, "--scale: robot radii delta (m; default 0.2,0.3)")
      ->delimiter(',')
      ->check(CLI::Range(0.05, 2.0))
      ->needs(scale_flag);
  auto* repeats = table->add_option("--repeats", table_args.repeats,
                                    "runs per table cell (each its own seed); --scale: seeds 1..R (default 10)")
                     ->check(CLI::Range(1, 1000000));
  table->add_option("--seeds", scale_seeds, "--scale: the seeds, K..L or K,L,... (default 1..10)")
      ->check(int_list(1, 1000000))
      ->excludes(repeats)
      ->needs(scale_flag);
  table->add_flag("--collect", scale_args.collect,
                  "--scale: run nothing, write the table from the runs in DIR/runs (after running the --list "
                  "commands elsewhere)")
      ->needs(scale_flag);
  table->add_option("--jobs", table_args.jobs, "runs in parallel (independent processes)");
  auto* table_out =
      table->add_option("--out", table_args.out, "output directory (--scale default: build/tables/scale)");
  auto* table_max_time = table->add_option(
      "--max-time", table_args.max_time,
      "simulated time limit per run (s); --scale default: max(150, 60 + longest start-goal distance / 1 m/s)");
  table->add_flag("--list", table_args.list, "print the run commands (for GNU parallel / Slurm) and exit");
  table->add_flag("--resume", table_args.resume,
                  "continue an interrupted table in --out: runs that wrote metrics.json are kept, the worlds too");
  table->add_option("--results", table_args.results,
                    "also write the tables (.md, .csv) into this directory, e.g. docs/results");
  table->add_flag("--perfect-sensing", table_args.perfect_sensing, "ground-truth sensing in every run");
  table->add_option("--lidar-mount", table_args.lidar_mount, "upright | inverted, for every run")
      ->check(CLI::IsMember({"upright", "inverted"}));
  table->add_flag("!--no-sensor-band", table_args.sensor_band,
                  "let W reach elevations the LiDAR does not see, in every run (ablation)");

  table->add_option("--set", table_args.sets, "KEY=VALUE: a pipeline parameter for every run (repeatable)")
      ->check(check_assignment)
      ->take_all();

  simulator::AblationArgs ablate_args;
  ablate_args.table.out = "build/ablation";
  CLI::App* ablate = cli.add_subcommand(
      "ablate", "judge one change on many seeds: the paper rows flown with and without it, paired differences");
  std::string ablate_list;
  ablate->add_option("--paper", ablate_list, "table number 1..5, or several: 1..4 or 1,3")
      ->required()
      ->check([](const std::string& s) {
        std::vector<int> v;
        std::string err;
        return simulator::parse_table_list(s, &v, &err) ? std::string() : err;
      });
  ablate->add_option("--set", ablate_args.change, "KEY=VALUE of the change (repeatable)")
      ->required()
      ->check(check_assignment)
      ->take_all();
  ablate->add_option("--base-set", ablate_args.base, "KEY=VALUE for both arms (default: the defaults)")
      ->check(check_assignment)
      ->take_all();
  ablate->add_option("--repeats", ablate_args.table.repeats, "seeds per row (1..R)")->check(CLI::Range(1, 1000000));
  ablate->add_option("--jobs", ablate_args.table.jobs, "runs in parallel (independent processes)");
  ablate->add_option("--out", ablate_args.table.out, "output directory (DIR/ablation.md, .csv; runs in DIR/base, DIR/variant)");
  ablate->add_option("--max-time", ablate_args.table.max_time, "simulated time limit per run (s)");
  ablate->add_flag("--all-methods", ablate_args.all_methods, "the RBL-2D rows too (default: iRBL rows only)");
  ablate->add_flag("--resume", ablate_args.resume,
                   "continue an interrupted ablation in --out: runs that wrote metrics.json are kept, the worlds too");
  ablate->add_flag("--list", ablate_args.table.list, "print the run commands and exit");

  CLI::App* params = cli.add_subcommand("params", "list the pipeline parameters --set takes, with defaults and ranges");

  std::string plot_dir = "build/sim/run";
  CLI::App* plot = cli.add_subcommand("plot", "render top.png of a run directory (matplotlib)");
  plot->add_option("--out", plot_dir, "run directory");

  RunArgs demo_args;
  demo_args.scenario = "forest";
  demo_args.robots = 5;
  demo_args.fov = "half";
  demo_args.out = "build/demo";
  CLI::App* demo = cli.add_subcommand("demo", "the default demo: forest, N = 5, half FoV, delta = 0.2 m");
  demo->add_option("--out", demo_args.out, "output directory");
  demo->add_option("--seed", demo_args.seed, "seed");

  CLI11_PARSE(cli, argc, argv);
  if (version) {
    std::fputs(app::build_info_text("irbl-sim").c_str(), stdout);
    return 0;
  }
  table_args.self = argv[0];
  if (*table && scale) {
    std::string err;
    // Both were checked by the options' validators.
    const int max_robots = static_cast<int>(simulator::kMaxRobots);
    if (!scale_robots.empty()) (void)simulator::parse_int_list(scale_robots, 1, max_robots, &scale_args.robots, &err);
    if (!scale_seeds.empty()) (void)simulator::parse_int_list(scale_seeds, 1, 1000000, &scale_args.seeds, &err);
    if (*repeats) {
      scale_args.seeds.clear();
      for (int k = 1; k <= table_args.repeats; ++k) scale_args.seeds.push_back(k);
    }
    if (*table_max_time) scale_args.max_time = table_args.max_time;
    if (!*table_out) table_args.out += "/scale";
    return simulator::run_scale_table(table_args, scale_args);
  }
  if (*table) {
    std::string err;
    if (table_list.empty()) {
      std::fprintf(stderr, "irbl-sim table: --paper K or --scale is required\n");
      return 2;
    }
    if (!simulator::parse_table_list(table_list, &table_args.papers, &err)) {
      std::fprintf(stderr, "irbl-sim table: --paper %s\n", err.c_str());
      return 2;
    }
  }
  if (*ablate) {
    std::string err;
    (void)simulator::parse_table_list(ablate_list, &ablate_args.table.papers, &err);  // checked above
    ablate_args.table.self = argv[0];
    return simulator::run_ablation(ablate_args);
  }
  if (*params) {
    const pipeline::PipelineConfig defaults;
    for (const app::ParameterInfo& p : app::pipeline_parameters()) {
      std::printf("%-36s %-10s [%g, %g]  %s\n", p.name, app::get_pipeline_parameter(defaults, p.name).c_str(), p.min,
                  p.max, p.doc);
    }
    return 0;
  }
  if (*run) return do_run(run_args);
  if (*table) return simulator::run_table(table_args);
  if (*plot) return render_plot(plot_dir) == 0 ? 0 : 1;
  if (*demo) {
    const int rc = do_run(demo_args);
    if (rc != 0) return rc;
    std::ifstream in(demo_args.out + "/metrics.json");
    std::stringstream ss;
    ss << in.rdbuf();
    std::printf("%s\n", simulator::summary_table_from_metrics(ss.str()).c_str());
    std::printf("report: %s/metrics.json, trajectories: %s/trajectories.csv, plot: %s/top.png\n", demo_args.out.c_str(),
                demo_args.out.c_str(), demo_args.out.c_str());
    return 0;
  }
  std::fputs(cli.help().c_str(), stdout);
  return 0;
}
