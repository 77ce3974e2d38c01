#include "scale_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "build_info.hpp"
#include "irbl/models/scale_layout.hpp"
#include "metrics.hpp"

namespace fs = std::filesystem;

namespace irbl::simulator {
namespace {

struct Cell {
  int robots = 0;
  std::string fov;
  double delta = 0.0;
  double max_time = 0.0;
};

struct Run {
  std::size_t cell = 0;
  int seed = 0;
  std::string dir, cmd;
};

bool is_forest(const std::string& scenario) { return scenario.find("forest") != std::string::npos; }

double num(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nan("");
  return j[key].get<double>();
}

std::string fmt(double v, int prec) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", prec, v);
  return b;
}

/// A run's summary as metrics.json wrote it (null: NaN), for sim::aggregate_runs.
sim::RunSummary summary_of(const nlohmann::json& m) {
  const nlohmann::json& s = m["summary"];
  sim::RunSummary r;
  r.l = num(s, "l");
  r.t = num(s, "t");
  r.v_mean = num(s, "v_mean");
  r.v_max = num(s, "v_max");
  r.d_min = num(s, "d_min");
  r.d_obs_min = num(s, "d_obs_min");
  for (std::size_t k = 0; k < 3; ++k) r.sr[k] = s["sr"][k].get<double>();
  r.collisions = s.value("collisions", std::uint64_t{0});
  r.robot_collisions = s.value("robot_collisions", std::uint64_t{0});
  r.obstacle_collisions = s.value("obstacle_collisions", std::uint64_t{0});
  for (std::size_t c = 0; c < pipeline::kCapacityCount; ++c) {
    const char* name = pipeline::to_string(static_cast<pipeline::Capacity>(c));
    if (s.contains("overflows") && s["overflows"].contains(name))
      r.overflows[c] = s["overflows"][name].get<std::uint64_t>();
  }
  r.robots = m.value("robots", std::size_t{0});
  r.reached = s.value("reached", std::size_t{0});
  return r;
}

std::string run_command(const TableArgs& a, const ScaleArgs& sc, const Cell& c, int seed, const std::string& dir) {
  std::ostringstream o;
  o << "'" << a.self << "' run --scenario " << sc.scenario << " --robots " << c.robots << " --fov " << c.fov
    << " --delta " << c.delta << " --method irbl --seed " << seed << " --max-time " << c.max_time
    << " --threads 1 --quiet --no-plot --deterministic";
  if (a.perfect_sensing) o << " --perfect-sensing";
  if (a.lidar_mount != "upright") o << " --lidar-mount " << a.lidar_mount;
  if (!a.sensor_band) o << " --no-sensor-band";
  // The FoV rows of one N, delta and seed fly the same world: a forest is tuned once.
  o << run_command_tail(a) << " --out '" << dir << "'";
  return o.str();
}

void write_scale_table(const TableArgs& a, const ScaleArgs& sc, const std::vector<Cell>& cells,
                       const std::vector<Run>& runs, bool some_failed) {
  std::vector<std::vector<sim::RunSummary>> per_cell(cells.size());
  std::vector<double> tau_sum(cells.size(), 0.0);
  std::vector<int> tau_n(cells.size(), 0);
  for (const Run& r : runs) {
    std::ifstream in(r.dir + "/metrics.json");
    if (!in) continue;
    const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
    if (m.is_discarded() || !m.contains("summary")) continue;
    per_cell[r.cell].push_back(summary_of(m));
    if (std::isfinite(num(m, "tau"))) {
      tau_sum[r.cell] += num(m, "tau");
      ++tau_n[r.cell];
    }
  }
  std::ostringstream md, csv;
  md << "# Scale sweep: " << sc.scenario << "\n\n"
     << app::provenance_line() << settings_sentence(a.sets) << " iRBL, starts " << fmt(models::kScaleSpacing, 2)
     << " m apart for every N. " << sc.seeds.size()
     << " seed(s) per row. l, t, v_mean, d_min, d_obs_min: means over the runs of the per-run values (l, t, v_mean: "
        "over the robots at the goal, radius 0.5 m); SR = [no acceleration-limit violation | reached goal | "
        "d^o_min >= delta and no robot contact] over robot-runs; contacts: onsets of robot-robot + robot-obstacle "
        "contact, summed over the runs; overflows: steps with a capacity overflow, summed over robots and runs.\n\n"
     << "| N | FoV | delta (m) | runs | time limit (s) | tau (m) | l (m) | t (s) | v_mean (m/s) | d_min (m) | "
        "d_obs_min (m) | SR | contacts (robot + obstacle) | overflows |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "scenario,robots,fov,delta,runs,max_time,tau,l,t,v_mean,v_max,d_min,d_obs_min,sr_acc,sr_goal,sr_safe,"
         "contacts,robot_contacts,obstacle_contacts,overflows";
  for (std::size_t c = 0; c < pipeline::kCapacityCount; ++c)
    csv << ",overflows_" << pipeline::to_string(static_cast<pipeline::Capacity>(c));
  csv << "\n";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Cell& c = cells[i];
    const std::size_t n = per_cell[i].size();
    const sim::RunSummary g = sim::aggregate_runs(per_cell[i]);
    const double tau = tau_n[i] ? tau_sum[i] / tau_n[i] : std::nan("");
    const double sr0 = n ? g.sr[0] : std::nan(""), sr1 = n ? g.sr[1] : std::nan(""), sr2 = n ? g.sr[2] : std::nan("");
    md << "| " << c.robots << " | " << c.fov << " | " << c.delta << " | " << n << " | " << fmt(c.max_time, 0) << " | "
       << fmt(tau, 2) << " | " << fmt(g.l, 2) << " | " << fmt(g.t, 2) << " | " << fmt(g.v_mean, 2) << " | "
       << fmt(g.d_min, 3) << " | " << fmt(g.d_obs_min, 3) << " | " << fmt(sr0, 2) << "\\|" << fmt(sr1, 2) << "\\|"
       << fmt(sr2, 2) << " | " << g.collisions << " (" << g.robot_collisions << " + " << g.obstacle_collisions << ") | "
       << g.overflow_total() << " |\n";
    csv << sc.scenario << "," << c.robots << "," << c.fov << "," << c.delta << "," << n << "," << c.max_time << ","
        << fmt(tau, 4) << "," << fmt(g.l, 4) << "," << fmt(g.t, 4) << "," << fmt(g.v_mean, 4) << "," << fmt(g.v_max, 4)
        << "," << fmt(g.d_min, 4) << "," << fmt(g.d_obs_min, 4) << "," << fmt(sr0, 4) << "," << fmt(sr1, 4) << ","
        << fmt(sr2, 4) << "," << g.collisions << "," << g.robot_collisions << "," << g.obstacle_collisions << ","
        << g.overflow_total();
    for (const std::uint64_t v : g.overflows) csv << "," << v;
    csv << "\n";
  }
  const std::string base = a.out + "/scale";
  std::ofstream(base + ".md") << md.str();
  std::ofstream(base + ".csv") << csv.str();
  publish_report(a, "scale_" + sc.scenario, md.str(), csv.str());
  std::printf("%s\nwritten: %s.md, %s.csv%s\n", md.str().c_str(), base.c_str(), base.c_str(),
              some_failed ? " (some runs failed: see their .log)" : "");
}

}  // namespace

double scale_time_limit(const std::string& scenario, int robots) {
  const auto n = static_cast<std::size_t>(std::max(robots, 1));
  double longest = 0.0;
  if (scenario.rfind("swap", 0) == 0) {
    const models::SwapGrid g = models::swap_grid(n);
    longest = g.spacing * std::hypot(static_cast<double>(g.columns - 1), static_cast<double>(g.rows - 1));
  } else {
    longest = 2.0 * models::swarm_radius(n);
  }
  return std::max(150.0, std::ceil(60.0 + longest / 1.0 - 1e-9));  // whole seconds; 170.0000001 m is 170
}

std::string scale_run_dir(const std::string& out, const std::string& scenario, int robots, const std::string& fov,
                          double delta, int seed) {
  char b[128];
  std::snprintf(b, sizeof(b), "/runs/%s_n%d_%s_d%g_s%d", scenario.c_str(), robots, fov.c_str(), delta, seed);
  return out + b;
}

int run_scale_table(const TableArgs& a, const ScaleArgs& sc) {
  std::vector<Cell> cells;
  for (const int n : sc.robots)
    for (const std::string& f : sc.fovs)
      for (const double d : sc.deltas) {
        cells.push_back({n, f, d, std::isfinite(sc.max_time) ? sc.max_time : scale_time_limit(sc.scenario, n)});
      }
  std::vector<Run> runs;
  std::vector<PoolJob> jobs;
  std::vector<double> costs;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    for (const int seed : sc.seeds) {
      Run r;
      r.cell = i;
      r.seed = seed;
      r.dir = scale_run_dir(a.out, sc.scenario, cells[i].robots, cells[i].fov, cells[i].delta, seed);
      r.cmd = run_command(a, sc, cells[i], seed, r.dir);
      runs.push_back(r);
      jobs.push_back({r.cmd, r.dir, "scale"});
      // CPU grows with N (pipelines) and N^2 (every robot's LiDAR traces every other robot).
      const double n = cells[i].robots;
      costs.push_back(n * (1.0 + n / 32.0) * cells[i].max_time * (is_forest(sc.scenario) ? 1.7 : 1.0));
    }
  }
  if (a.list) {
    for (const Run& r : runs) std::printf("%s\n", r.cmd.c_str());
    return 0;
  }
  bool failed = false;
  if (!sc.collect) {
    std::error_code ec;
    fs::remove_all(a.out + "/runs/worlds", ec);  // never a world of an older build
    fs::create_directories(a.out + "/runs", ec);
    if (ec) {
      std::fprintf(stderr, "irbl-sim table: cannot create %s/runs: %s\n", a.out.c_str(), ec.message().c_str());
      return 1;
    }
    const std::vector<char> f = run_pool(jobs, costs, a.jobs);
    failed = std::any_of(f.begin(), f.end(), [](char x) { return x != 0; });
  } else {
    for (const Run& r : runs) failed |= !fs::exists(r.dir + "/metrics.json");
  }
  write_scale_table(a, sc, cells, runs, failed);
  return failed ? 1 : 0;
}

}  // namespace irbl::simulator
