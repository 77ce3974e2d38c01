#include "ablation.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "build_info.hpp"
#include "paired_difference.hpp"
#include "paper_tables.hpp"

namespace fs = std::filesystem;

namespace irbl::simulator {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// What one run contributes to a pair (NaN: not defined for the run, e.g. t when a robot timed out).
struct RunValues {
  double t = kNaN, v = kNaN, l = kNaN, sr_goal = kNaN, d = kNaN;
  bool present = false, contact = false;
};

double number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}

RunValues read_run(const std::string& dir, int table) {
  RunValues r;
  std::ifstream in(dir + "/metrics.json");
  if (!in) return r;
  const nlohmann::json m = nlohmann::json::parse(in, nullptr, false);
  if (m.is_discarded() || !m.contains("summary")) return r;
  const nlohmann::json& s = m["summary"];
  r.present = true;
  r.t = number(s, "t");
  r.v = number(s, "v_mean");
  r.l = number(s, "l");
  const double robots = number(m, "robots");
  r.sr_goal = robots > 0 ? number(s, "reached") / robots : kNaN;
  r.d = number(s, table == 1 ? "d_obs_min" : "d_min");
  r.contact = s.value("robot_collisions", 0) + s.value("obstacle_collisions", 0) > 0;
  return r;
}

std::string joined(const std::vector<std::string>& v) {
  if (v.empty()) return "(defaults)";
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

std::string cell(const sim::PairedDifference& d, int prec) {
  if (d.n == 0) return "-";
  char b[96];
  std::snprintf(b, sizeof(b), "%+.*f [%+.*f, %+.*f]", prec, d.mean, prec, d.lo, prec, d.hi);
  return b;
}

struct Pending {
  const PaperTable* table;
  std::size_t row;
  int k;
  std::string base_dir, variant_dir;
};

}  // namespace

int run_ablation(const AblationArgs& a) {
  TableArgs base = a.table;
  base.sets = a.base;
  base.out = a.table.out + "/base";
  base.world_cache = a.table.out + "/worlds";  // both arms fly the same worlds
  TableArgs variant = base;
  variant.sets = a.base;
  variant.sets.insert(variant.sets.end(), a.change.begin(), a.change.end());  // later --set wins
  variant.out = a.table.out + "/variant";

  std::vector<Pending> pend;
  std::vector<PoolJob> jobs;
  std::vector<double> costs;
  for (const int n : a.table.papers) {
    const PaperTable* t = paper_table(n);
    if (!t) {
      std::fprintf(stderr, "irbl-sim ablate: no table %d (1..%d)\n", n, kPaperTables);
      return 2;
    }
    for (std::size_t r = 0; r < t->rows.size(); ++r) {
      if (!a.all_methods && t->rows[r].method != "irbl") continue;
      for (int k = 0; k < a.table.repeats; ++k) {
        char name_buf[48];  // snprintf, not "t" + to_string(..): GCC 12's -Wrestrict misfires on that at -O3
        (void)std::snprintf(name_buf, sizeof(name_buf), "t%d_r%zu_k%d", n, r, k);
        const std::string name = name_buf;
        Pending p{t, r, k, base.out + "/runs/" + name, variant.out + "/runs/" + name};
        const double cost = estimated_run_cost(*t, t->rows[r], a.table.max_time);
        jobs.push_back({paper_run_command(base, *t, t->rows[r], k, p.base_dir), p.base_dir, "base " + name});
        jobs.push_back({paper_run_command(variant, *t, t->rows[r], k, p.variant_dir), p.variant_dir, "change " + name});
        costs.push_back(cost);
        costs.push_back(cost);
        pend.push_back(p);
      }
    }
  }
  if (a.table.list) {
    for (const PoolJob& j : jobs) std::printf("%s\n", j.cmd.c_str());
    return 0;
  }
  std::error_code ec;
  if (a.resume) {
    const std::size_t all = jobs.size();
    (void)drop_finished_runs(jobs, costs);
    std::printf("irbl-sim ablate: resuming, %zu of %zu runs left\n", jobs.size(), all);
  } else {
    fs::remove_all(base.world_cache, ec);  // never a world of an older build
  }
  for (const std::string& d : {base.out + "/runs", variant.out + "/runs", base.world_cache}) {
    fs::create_directories(d, ec);
    if (ec) {
      std::fprintf(stderr, "irbl-sim ablate: cannot create %s: %s\n", d.c_str(), ec.message().c_str());
      return 1;
    }
  }
  const std::vector<char> failed = run_pool(jobs, costs, a.table.jobs);
  bool any_failed = false;
  for (const char f : failed) any_failed |= f != 0;

  // Per row: the pairs in seed order.
  std::ostringstream md, csv;
  md << "# Ablation: " << joined(a.change) << "\n\n"
     << app::provenance_line() << " Base: " << joined(a.base) << ". "
     << a.table.repeats << " seed(s) per row (1.." << a.table.repeats
     << "), both arms on the same worlds and noise. Each cell: mean of the per-seed differences (change - base) "
        "[bootstrap 95 % interval]; t, v_mean, l over the seeds where every robot of both runs reached its goal; "
        "SR goal: fraction of robots at the goal; d: d^o_min in Table 1, robot d_min otherwise. Contacts: runs with "
        "a robot or obstacle contact, base -> change.\n\n"
     << "| table | method | FoV | delta | tau | pairs | dt (s) | dv_mean (m/s) | dl (m) | dSR goal | dd (m) | contacts |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "table,method,fov,delta,tau,pairs,metric,mean,lo,hi,n,contacts_base,contacts_change\n";
  std::size_t i = 0;
  while (i < pend.size()) {
    const PaperTable& t = *pend[i].table;
    const std::size_t row = pend[i].row;
    std::vector<double> b[5], v[5];
    int contacts_b = 0, contacts_v = 0, pairs = 0;
    for (; i < pend.size() && pend[i].table == &t && pend[i].row == row; ++i) {
      const RunValues rb = read_run(pend[i].base_dir, t.number);
      const RunValues rv = read_run(pend[i].variant_dir, t.number);
      if (!rb.present || !rv.present) continue;
      ++pairs;
      contacts_b += rb.contact ? 1 : 0;
      contacts_v += rv.contact ? 1 : 0;
      const double xb[5] = {rb.t, rb.v, rb.l, rb.sr_goal, rb.d};
      const double xv[5] = {rv.t, rv.v, rv.l, rv.sr_goal, rv.d};
      for (int m = 0; m < 5; ++m) {
        b[m].push_back(xb[m]);
        v[m].push_back(xv[m]);
      }
    }
    const PaperRow& p = t.rows[row];
    sim::PairedDifference d[5];
    for (int m = 0; m < 5; ++m) d[m] = sim::paired_difference(b[m], v[m]);
    char tau[32];
    std::snprintf(tau, sizeof(tau), "%.3g", p.tau);
    md << "| " << t.number << " | " << (p.method == "rbl" ? "RBL" : "iRBL") << " | " << p.fov << " | " << p.delta
       << " | " << (std::isfinite(p.tau) ? tau : "-") << " | " << pairs << " | " << cell(d[0], 1) << " | "
       << cell(d[1], 2) << " | " << cell(d[2], 1) << " | " << cell(d[3], 2) << " | " << cell(d[4], 3) << " | "
       << contacts_b << " -> " << contacts_v << " |\n";
    static const char* kNames[5] = {"t", "v_mean", "l", "sr_goal", "d"};
    for (int m = 0; m < 5; ++m) {
      csv << t.number << "," << p.method << "," << p.fov << "," << p.delta << "," << tau << "," << pairs << ","
          << kNames[m] << "," << d[m].mean << "," << d[m].lo << "," << d[m].hi << "," << d[m].n << "," << contacts_b
          << "," << contacts_v << "\n";
    }
  }
  std::ofstream(a.table.out + "/ablation.md") << md.str();
  std::ofstream(a.table.out + "/ablation.csv") << csv.str();
  std::printf("%s\nwritten: %s/ablation.md, %s/ablation.csv%s\n", md.str().c_str(), a.table.out.c_str(),
              a.table.out.c_str(), any_failed ? " (some runs failed: see their .log)" : "");
  return any_failed ? 1 : 0;
}

}  // namespace irbl::simulator
