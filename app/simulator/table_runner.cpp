#include "table_runner.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "build_info.hpp"
#include "paper_tables.hpp"

namespace fs = std::filesystem;

namespace irbl::simulator {
namespace {
// A Markdown table cell holding '|' (the paper's SR triples): escaped, so the row keeps its columns.
std::string md_cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

struct Job {
  const PaperTable* table = nullptr;
  std::size_t row = 0;
  std::string dir;
  std::string cmd;
};

double num(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nan("");
  return j[key].get<double>();
}

/// Sum of an "overflows" object of metrics.json (0 when absent).
// Mean over the run's robots of their v_max (NaN without robots).
double mean_v_max(const nlohmann::json& m) {
  if (!m.contains("per_robot") || !m["per_robot"].is_array() || m["per_robot"].empty()) return std::nan("");
  double sum = 0.0;
  for (const nlohmann::json& r : m["per_robot"]) sum += num(r, "v_max");
  return sum / static_cast<double>(m["per_robot"].size());
}

std::uint64_t overflow_sum(const nlohmann::json& j) {
  std::uint64_t n = 0;
  if (j.contains("overflows") && j["overflows"].is_object()) {
    for (const auto& item : j["overflows"].items()) n += item.value().get<std::uint64_t>();
  }
  return n;
}

std::string fmt(double v, int prec = 2) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", prec, v);
  return b;
}

struct Agg {
  double sum_l = 0, sum_t = 0, sum_v = 0, sum_d = 0, sum_vmax = 0;
  int n_reached_runs = 0, runs = 0, n_d = 0;
  double sr[3] = {0, 0, 0};
  std::uint64_t collisions = 0, overflows = 0;
  double tau_sum = 0;
  int tau_n = 0;
};

/// Reads the runs of one table and writes DIR/tableK.md and .csv; the markdown also goes to stdout.
void write_table(const TableArgs& a, const PaperTable& table, const std::vector<Job>& jobs, bool some_failed) {
  std::vector<Agg> agg(table.rows.size());
  for (const Job& j : jobs) {
    if (j.table != &table) continue;
    std::ifstream in(j.dir + "/metrics.json");
    if (!in) continue;
    nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
    if (m.is_discarded()) continue;
    Agg& g = agg[j.row];
    const nlohmann::json& s = m["summary"];
    ++g.runs;
    if (std::isfinite(num(m, "tau"))) {
      g.tau_sum += num(m, "tau");
      ++g.tau_n;
    }
    for (int i = 0; i < 3; ++i) g.sr[i] += s["sr"][static_cast<std::size_t>(i)].get<double>();
    g.collisions += s.value("collisions", 0ull);
    g.overflows += overflow_sum(s);
    const double d = table.number == 1 ? num(s, "d_obs_min") : num(s, "d_min");
    if (std::isfinite(d)) {
      g.sum_d += d;
      ++g.n_d;
    }
    if (std::isfinite(num(s, "t"))) {
      g.sum_l += num(s, "l");
      g.sum_t += num(s, "t");
      g.sum_v += num(s, "v_mean");
      g.sum_vmax += mean_v_max(m);
      ++g.n_reached_runs;
    }
  }

  std::ostringstream md, csv;
  const char* dname = table.number == 1 ? "d^o_min" : "d_min";
  md << "# Table " << table.number << ": " << table.title << "\n\n"
     << app::provenance_line() << settings_sentence(a.sets) << " Each cell: ours / paper. " << a.repeats
     << " run(s) per row (seeds 1.." << a.repeats
     << "); l, t, v_mean are means over the runs where every robot reached its goal (radius 0.5 m); SR = "
        "[no acceleration-limit violation | reached goal | d^o_min >= delta and no robot contact] over robot-runs; "
        "overflows: steps with a capacity overflow, summed over robots and runs.\n\n";
  const bool field = table.number == 5;  // Table V: one row per experiment, v_max, no published d_min
  if (field) {
    md << "| scenario | N | tau target (m) | tau ours (m) | l (m) | t (s) | v_mean (m/s) | v_max (m/s) | d_min (m) "
          "| SR | collisions | overflows |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  } else {
    md << "| method | FoV | delta (m) | tau target (m) | tau ours (m) | l (m) | t (s) | v_mean (m/s) | " << dname
       << " (m) | SR | collisions | overflows |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  }
  csv << "method,fov,delta,tau_target,tau_ours,l,l_paper,t,t_paper,v_mean,v_mean_paper,"
      << "d,d_paper,sr_acc,sr_goal,sr_safe,sr_paper,runs,collisions,overflows"
      << (field ? ",robots,v_max,v_max_paper\n" : "\n");
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const PaperRow& p = table.rows[r];
    const Agg& g = agg[r];
    const double n = g.n_reached_runs ? g.n_reached_runs : std::nan("");
    const double l = g.sum_l / n, t = g.sum_t / n, v = g.sum_v / n;
    const double d = g.n_d ? g.sum_d / g.n_d : std::nan("");
    const double tau_ours = g.tau_n ? g.tau_sum / g.tau_n : std::nan("");
    const double runs = g.runs ? g.runs : std::nan("");
    const double sr0 = g.sr[0] / runs, sr1 = g.sr[1] / runs, sr2 = g.sr[2] / runs;
    const double vmax = g.sum_vmax / n;
    if (field) {
      md << "| " << p.label << " | " << row_robots(table, p) << " | " << fmt(p.tau, 3) << " | " << fmt(tau_ours, 3)
         << " | " << fmt(l) << " / " << fmt(p.l) << " | " << fmt(t) << " / " << fmt(p.t) << " | " << fmt(v) << " / "
         << fmt(p.v_mean) << " | " << fmt(vmax) << " / " << fmt(p.v_max) << " | " << fmt(d, 3) << " | " << fmt(sr0, 1)
         << "\\|" << fmt(sr1, 1) << "\\|" << fmt(sr2, 1) << " | " << g.collisions << " | " << g.overflows << " |\n";
    } else {
      md << "| " << (p.method == "rbl" ? "RBL" : "iRBL") << " | " << p.fov << " | " << fmt(p.delta, 1) << " | "
         << fmt(p.tau, 3) << " | " << fmt(tau_ours, 3) << " | " << fmt(l) << " / " << fmt(p.l) << " | " << fmt(t)
         << " / " << fmt(p.t) << " | " << fmt(v) << " / " << fmt(p.v_mean) << " | " << fmt(d, 3) << " / "
         << fmt(p.d_min, 3) << " | " << fmt(sr0, 1) << "\\|" << fmt(sr1, 1) << "\\|" << fmt(sr2, 1)
         << (p.sr.empty() ? "" : " / " + md_cell(p.sr)) << " | " << g.collisions << " | " << g.overflows << " |\n";
    }
    csv << p.method << "," << p.fov << "," << p.delta << "," << fmt(p.tau, 3) << "," << fmt(tau_ours, 3) << ","
        << fmt(l) << "," << fmt(p.l) << "," << fmt(t) << "," << fmt(p.t) << "," << fmt(v) << "," << fmt(p.v_mean) << ","
        << fmt(d, 3) << "," << fmt(p.d_min, 3) << "," << fmt(sr0, 2) << "," << fmt(sr1, 2) << "," << fmt(sr2, 2) << ","
        << p.sr << "," << g.runs << "," << g.collisions << "," << g.overflows;
    if (field) csv << "," << row_robots(table, p) << "," << fmt(vmax) << "," << fmt(p.v_max);
    csv << "\n";
  }
  const std::string base = a.out + "/table" + std::to_string(table.number);
  std::ofstream(base + ".md") << md.str();
  std::ofstream(base + ".csv") << csv.str();
  publish_report(a, "table" + std::to_string(table.number), md.str(), csv.str());
  std::printf("%s\nwritten: %s.md, %s.csv%s\n", md.str().c_str(), base.c_str(), base.c_str(),
              some_failed ? " (some runs failed: see their .log)" : "");
}

}  // namespace

std::string paper_run_command(const TableArgs& a, const PaperTable& table, const PaperRow& row, int k,
                              const std::string& dir) {
  std::ostringstream c;
  c << "'" << a.self << "' run --scenario " << table.scenario << " --robots " << row_robots(table, row) << " --fov "
    << row.fov << " --delta " << row.delta << " --method " << row.method << " --seed " << (k + 1);
  if (std::isfinite(row.tau)) c << " --tau " << row.tau;
  if (std::isfinite(row.path_length)) c << " --path-length " << row.path_length;
  if (!row.run_options.empty()) c << " " << row.run_options;
  c << " --max-time " << a.max_time << " --threads 1 --quiet --no-plot --deterministic";
  if (a.perfect_sensing) c << " --perfect-sensing";
  if (a.lidar_mount != "upright" && row.run_options.find("--lidar-mount") == std::string::npos) {
    c << " --lidar-mount " << a.lidar_mount;  // a row's platform (Table V) keeps its own mount
  }
  if (!a.sensor_band) c << " --no-sensor-band";
  // The rows of one delta and seed (every FoV, both methods) fly the same world: tune it once.
  c << run_command_tail(a) << " --out '" << dir << "'";
  return c.str();
}

std::string run_command_tail(const TableArgs& a) {
  std::ostringstream c;
  for (const std::string& kv : a.sets) c << " --set '" << kv << "'";
  c << " --world-cache '" << (a.world_cache.empty() ? a.out + "/runs/worlds" : a.world_cache) << "'";
  return c.str();
}

void publish_report(const TableArgs& a, const std::string& stem, const std::string& md, const std::string& csv) {
  if (a.results.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(a.results, ec);
  const std::string pub = a.results + "/" + stem;
  std::ofstream(pub + ".md") << md;
  std::ofstream(pub + ".csv") << csv;
  std::printf("written: %s.md, %s.csv\n", pub.c_str(), pub.c_str());
}

std::string settings_sentence(const std::vector<std::string>& sets) {
  if (sets.empty()) return "";
  std::string s = " Settings:";
  for (std::size_t i = 0; i < sets.size(); ++i) s += (i == 0 ? " " : ", ") + sets[i];
  return s + ".";
}

bool parse_int_list(const std::string& text, int lo, int hi, std::vector<int>* out, std::string* err) {
  const auto fail = [&](const std::string& why) {
    *err = "'" + text + "': " + why + " (want K, K..L or K,L,... with K in " + std::to_string(lo) + ".." +
           std::to_string(hi) + ")";
    return false;
  };
  const auto number = [&](const std::string& s, int* v) {
    if (s.empty() || s.size() > 9 || (s.size() > 1 && s[0] == '0') ||
        !std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      return false;
    *v = std::stoi(s);
    return *v >= lo && *v <= hi;
  };
  std::vector<int> got;
  if (const auto dots = text.find(".."); dots != std::string::npos) {
    int a = 0, b = 0;
    if (!number(text.substr(0, dots), &a) || !number(text.substr(dots + 2), &b)) return fail("bad range");
    if (a > b) return fail("empty range");
    for (int k = a; k <= b; ++k) got.push_back(k);
  } else {
    std::size_t from = 0;
    for (;;) {
      const std::size_t comma = text.find(',', from);
      int k = 0;
      if (!number(text.substr(from, comma == std::string::npos ? std::string::npos : comma - from), &k)) {
        return fail("bad number");
      }
      if (std::find(got.begin(), got.end(), k) != got.end()) return fail(std::to_string(k) + " twice");
      got.push_back(k);
      if (comma == std::string::npos) break;
      from = comma + 1;
    }
  }
  *out = got;
  return true;
}

bool parse_table_list(const std::string& text, std::vector<int>* out, std::string* err) {
  return parse_int_list(text, 1, kPaperTables, out, err);
}

double estimated_run_cost(const PaperTable& table, const PaperRow& row, double max_time) {
  // CPU per robot and simulated second, relative to the crossing with obstacles (measured
  // profiles: a forest robot costs 1.7x, its LiDAR walks more canopy and A* expands ~40x more).
  double per_robot = 1.0;
  if (table.scenario == "forest") per_robot = 1.7;
  if (table.scenario == "crossing") per_robot = 0.8;
  // Simulated time: the row means grew with delta (crossing 33-44 s, forest 43-142 s), and
  // the RBL-2D baseline among obstacles mostly deadlocks until the time limit.
  double sim = 35.0 + 45.0 * row.delta;
  if (table.scenario != "crossing") sim += 25.0;
  if (row.method == "rbl" && table.scenario != "crossing" && (row.delta >= 0.5 || table.robots == 1)) sim = max_time;
  // Plus the start (maps and planner tables per robot, about 3 simulated seconds' worth).
  if (std::isfinite(row.path_length)) sim *= row.path_length / 35.0;
  return static_cast<double>(row_robots(table, row)) * per_robot * (std::min(sim, max_time) + 3.0);
}

std::vector<std::size_t> drop_finished_runs(std::vector<PoolJob>& jobs, std::vector<double>& costs) {
  std::vector<std::size_t> kept;
  std::size_t n = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (fs::exists(jobs[i].dir + "/metrics.json")) continue;
    jobs[n] = std::move(jobs[i]);
    costs[n] = costs[i];
    ++n;
    kept.push_back(i);
  }
  jobs.resize(n);
  costs.resize(n);
  return kept;
}

std::vector<std::size_t> longest_first(std::span<const double> costs) {
  std::vector<std::size_t> order(costs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return costs[x] > costs[y]; });
  return order;
}

std::vector<char> run_pool(std::span<const PoolJob> jobs, std::span<const double> costs, int workers) {
  const std::vector<std::size_t> order = longest_first(costs);
  std::atomic<std::size_t> next{0};
  std::mutex io;
  std::vector<char> failed(jobs.size(), 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, workers); ++t) {
    pool.emplace_back([&] {
      for (std::size_t n = next++; n < order.size(); n = next++) {
        const PoolJob& j = jobs[order[n]];
        const int rc = std::system((j.cmd + " 2> '" + j.dir + ".log'").c_str());
        std::lock_guard<std::mutex> lk(io);
        std::fprintf(stderr, "%s: run %zu/%zu %s%s\n", j.label.c_str(), n + 1, jobs.size(), j.dir.c_str(),
                     rc == 0 ? "" : " FAILED");
        if (rc != 0) failed[order[n]] = 1;
      }
    });
  }
  for (auto& th : pool) th.join();
  return failed;
}

int run_table(const TableArgs& a) {
  std::vector<const PaperTable*> tables;
  for (const int k : a.papers) {
    const PaperTable* t = paper_table(k);
    if (!t) {
      std::fprintf(stderr, "irbl-sim table: no table %d (1..%d)\n", k, kPaperTables);
      return 2;
    }
    tables.push_back(t);
  }
  std::vector<Job> jobs;
  std::vector<double> costs;
  for (const PaperTable* table : tables) {
    for (std::size_t r = 0; r < table->rows.size(); ++r) {
      for (int k = 0; k < a.repeats; ++k) {
        Job j;
        j.table = table;
        j.row = r;
        j.dir = a.out + "/runs/t" + std::to_string(table->number) + "_r" + std::to_string(r) + "_k" + std::to_string(k);
        j.cmd = paper_run_command(a, *table, table->rows[r], k, j.dir);
        jobs.push_back(j);
        costs.push_back(estimated_run_cost(*table, table->rows[r], a.max_time));
      }
    }
  }
  if (a.list) {
    for (const Job& j : jobs) std::printf("%s\n", j.cmd.c_str());
    return 0;
  }
  std::error_code ec;
  if (!a.resume) fs::remove_all(a.out + "/runs/worlds", ec);  // never a world of an older build
  fs::create_directories(a.out + "/runs", ec);
  if (ec) {
    std::fprintf(stderr, "irbl-sim table: cannot create %s/runs: %s\n", a.out.c_str(), ec.message().c_str());
    return 1;
  }
  // One pool for every table, longest runs first: the last runs are short, so no worker idles
  // behind a long one at a table's end (10-repeat tables 1-4 in one call: see the README).
  std::vector<PoolJob> pool_jobs;
  for (const Job& j : jobs) pool_jobs.push_back({j.cmd, j.dir, "table " + std::to_string(j.table->number)});
  std::vector<double> pool_costs = costs;
  std::vector<std::size_t> pool_of(jobs.size());  // pool index -> job index
  for (std::size_t i = 0; i < pool_of.size(); ++i) pool_of[i] = i;
  if (a.resume) {
    pool_of = drop_finished_runs(pool_jobs, pool_costs);
    std::printf("irbl-sim table: resuming, %zu of %zu runs left\n", pool_jobs.size(), jobs.size());
  }
  const std::vector<char> pool_failed = run_pool(pool_jobs, pool_costs, a.jobs);
  std::vector<char> failed(jobs.size(), 0);
  for (std::size_t k = 0; k < pool_of.size(); ++k) failed[pool_of[k]] = pool_failed[k];

  bool any_failed = false;
  for (const PaperTable* table : tables) {
    bool table_failed = false;
    for (std::size_t i = 0; i < jobs.size(); ++i) table_failed |= jobs[i].table == table && failed[i] != 0;
    write_table(a, *table, jobs, table_failed);
    any_failed |= table_failed;
  }
  return any_failed ? 1 : 0;
}

std::string summary_table_from_metrics(const std::string& text) {
  nlohmann::json m = nlohmann::json::parse(text, nullptr, false);
  if (m.is_discarded()) return "(metrics.json unreadable)";
  std::ostringstream o;
  o << "robot |    l (m) |    t (s) | v_mean | v_max | d_min (m) | d_obs_min (m) | reached | acc_ok | safe | "
       "overflows\n";
  std::size_t i = 0;
  for (const auto& r : m["per_robot"]) {
    char line[256];
    std::snprintf(line, sizeof(line), "%5zu | %8s | %8s | %6s | %5s | %9s | %13s | %7s | %6s | %4s | %9llu\n", i++,
                  fmt(num(r, "l")).c_str(), fmt(num(r, "t")).c_str(), fmt(num(r, "v_mean")).c_str(),
                  fmt(num(r, "v_max")).c_str(), fmt(num(r, "d_min"), 3).c_str(), fmt(num(r, "d_obs_min"), 3).c_str(),
                  r.value("reached", false) ? "yes" : "no", r.value("acc_ok", false) ? "yes" : "no",
                  r.value("safe", false) ? "yes" : "no", static_cast<unsigned long long>(overflow_sum(r)));
    o << line;
  }
  const auto& s = m["summary"];
  o << "summary: l " << fmt(num(s, "l")) << " m, t " << fmt(num(s, "t")) << " s, v_mean " << fmt(num(s, "v_mean"))
    << " m/s, d_min " << fmt(num(s, "d_min"), 3) << " m, d_obs_min " << fmt(num(s, "d_obs_min"), 3) << " m, SR "
    << fmt(s["sr"][0].get<double>(), 2) << "|" << fmt(s["sr"][1].get<double>(), 2) << "|"
    << fmt(s["sr"][2].get<double>(), 2) << ", collisions " << s.value("collisions", 0ull) << ", overflows "
    << overflow_sum(s) << ", sim/wall " << fmt(num(m, "realtime_factor"), 1) << "x";
  return o.str();
}

}  // namespace irbl::simulator
