#include "paper_tables.hpp"

#include <array>
#include <limits>
#include <vector>

namespace irbl::simulator {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

PaperRow row(const char* method, const char* fov, double delta, double tau, double l, double t, double v_mean,
             double d_min, const char* sr) {
  PaperRow r;
  r.method = method;
  r.fov = fov;
  r.delta = delta;
  r.tau = tau;
  r.l = l;
  r.t = t;
  r.v_mean = v_mean;
  r.d_min = d_min;
  r.sr = sr;
  return r;
}

PaperTable table1() {
  // Table I: N = 1, delta = 0.2 m, four environments; iRBL (full FoV) vs RBL (EGO2 not reproduced).
  PaperTable t{1, "single", 1, "Comparison with the state of the art (N = 1, delta = 0.2 m)", {}};
  const double taus[] = {3.566, 2.036, 1.142, 0.984};
  const double irbl[4][5] = {{33.08, 25.36, 1.33, 0.460, 0},
                             {36.54, 41.85, 0.90, 0.39, 0},
                             {39.03, 57.04, 0.699, 0.373, 0},
                             {42.68, 53.78, 0.81, 0.404, 0}};
  const double rbl[4][5] = {{36.31, 52.9, 0.68, 0.45, 0},
                            {34.56, 71.92, 0.48, 0.43, 0},
                            {kNaN, kNaN, kNaN, kNaN, 0},
                            {kNaN, kNaN, kNaN, kNaN, 0}};
  const char* irbl_sr[] = {"1|1|1", "1|1|1", "1|1|1", "1|1|1"};
  const char* rbl_sr[] = {"1|0.6|1", "1|0.4|1", "1|0|1", "1|0|1"};
  for (int i = 0; i < 4; ++i) {
    t.rows.push_back(row("irbl", "full", 0.2, taus[i], irbl[i][0], irbl[i][1], irbl[i][2], irbl[i][3], irbl_sr[i]));
  }
  for (int i = 0; i < 4; ++i) {
    t.rows.push_back(row("rbl", "2d", 0.2, taus[i], rbl[i][0], rbl[i][1], rbl[i][2], rbl[i][3], rbl_sr[i]));
  }
  return t;
}

// Tables II-IV: rows per FoV (lim, half, full, 2d) x delta (0.2, 0.5, 1.0): l, t, v_mean, d_min.
PaperTable multi(int number, const char* scenario, int robots, const char* title, const double taus[3],
                 const double v[4][3][4]) {
  PaperTable t{number, scenario, robots, title, {}};
  const char* fovs[] = {"lim", "half", "full", "2d"};
  const double deltas[] = {0.2, 0.5, 1.0};
  for (int f = 0; f < 4; ++f) {
    for (int d = 0; d < 3; ++d) {
      t.rows.push_back(row(f == 3 ? "rbl" : "irbl", fovs[f], deltas[d], taus[d], v[f][d][0], v[f][d][1], v[f][d][2],
                           v[f][d][3], ""));
    }
  }
  return t;
}

PaperTable table2() {
  const double taus[3] = {kNaN, kNaN, kNaN};
  const double v[4][3][4] = {{{33.14, 23.43, 1.41, 0.737}, {33.99, 26.72, 1.26, 1.155}, {35.51, 33.95, 1.04, 2.17}},
                             {{33.56, 22.14, 1.50, 0.729}, {34.30, 25.09, 1.35, 1.402}, {35.14, 27.62, 1.26, 2.092}},
                             {{34.30, 20.48, 1.67, 0.709}, {34.35, 24.95, 1.36, 1.176}, {35.62, 28.67, 1.23, 2.218}},
                             {{34.17, 41.58, 0.83, 0.827}, {36.67, 71.66, 0.51, 1.385}, {38.39, 65.58, 0.59, 2.373}}};
  return multi(2, "crossing", 10, "Crossing circle without obstacles (N = 10)", taus, v);
}

PaperTable table3() {
  const double taus[3] = {6.56, 4.60, 2.21};
  const double v[4][3][4] = {{{32.46, 23.24, 1.40, 0.661}, {35.83, 33.07, 1.08, 1.165}, {38.54, 55.06, 0.69, 2.199}},
                             {{32.70, 23.74, 1.37, 0.878}, {35.99, 34.47, 1.04, 1.178}, {38.17, 43.75, 0.86, 2.119}},
                             {{32.97, 23.91, 1.37, 0.791}, {35.38, 31.03, 1.14, 1.224}, {37.31, 38.36, 0.96, 2.074}},
                             {{33.60, 41.87, 0.80, 0.924}, {38.01, 58.86, 0.64, 1.329}, {kNaN, kNaN, kNaN, kNaN}}};
  return multi(3, "crossing-obstacles", 10, "Crossing circle with obstacles (N = 10)", taus, v);
}

PaperTable table4() {
  const double taus[3] = {8.67, 7.01, 4.17};
  const double v[4][3][4] = {{{34.58, 26.83, 1.28, 0.976}, {36.51, 30.94, 1.18, 1.723}, {39.60, 52.31, 0.76, 2.216}},
                             {{35.10, 26.52, 1.33, 1.151}, {36.94, 30.25, 1.22, 1.768}, {37.31, 34.77, 1.07, 2.235}},
                             {{35.49, 26.48, 1.33, 1.192}, {36.57, 25.66, 1.42, 1.492}, {38.90, 34.09, 1.14, 2.278}},
                             {{34.75, 38.03, 0.91, 1.372}, {39.29, 37.16, 0.95, 1.566}, {39.36, 74.05, 0.53, 2.321}}};
  return multi(4, "forest", 5, "Forest-like environment (N = 5)", taus, v);
}

// Table V: the field experiments (sec. VI) as simulated forests: the platforms' parameters
// (delta 0.7 m, d_u 0.5 m, FoV {180, 59, -20}, the MID-360 hung upside down), the team starting in
// a column 3 m apart with goals as close, along a 40 or 80 m mission at the measured tau. The
// paper's values are the means of its UAVs' rows (l, t, v_mean, v_max); its d_v = 0.1 m has no
// counterpart here. What the simulated worlds cannot reproduce: the real scenes' layout (an open
// area beside a forest, a backyard by a house), wind and Point-LIO's drift.
// One experiment of Table V: its mission and the paper's row per UAV (l, t, v_mean, v_max).
struct FieldExperiment {
  const char* label;
  double length, tau;
  std::vector<std::array<double, 4>> uavs;
};

PaperTable table5() {
  PaperTable t{5, "forest", 3, "Field experiments in simulation (delta = 0.7 m, lim FoV, LiDAR upside down)", {}};
  for (const FieldExperiment& e : {FieldExperiment{"#1 forest (40 m)", 40.0, 3.10, {{45.77, 23.00, 1.99, 2.60},
                                                                                   {41.98, 23.45, 1.79, 2.85}}},
                                    FieldExperiment{"#2 open (80 m)", 80.0, 16.02, {{86.97, 35.07, 2.48, 2.79},
                                                                                 {91.02, 45.51, 2.00, 2.69},
                                                                                 {94.34, 53.00, 1.78, 2.81}}},
                                    FieldExperiment{"#3 mixed (40 m)", 40.0, 6.73, {{46.06, 23.03, 2.00, 3.32},
                                                                                  {41.83, 29.25, 1.43, 2.90},
                                                                                  {46.21, 32.54, 1.42, 2.79}}}}) {
    double mean[4] = {0, 0, 0, 0};
    for (const auto& uav : e.uavs) {
      for (int m = 0; m < 4; ++m) mean[m] += uav[static_cast<std::size_t>(m)] / static_cast<double>(e.uavs.size());
    }
    PaperRow r = row("irbl", "lim", 0.7, e.tau, mean[0], mean[1], mean[2], kNaN, "");
    r.robots = static_cast<int>(e.uavs.size());
    r.path_length = e.length;
    r.v_max = mean[3];
    r.label = e.label;
    r.run_options = "--lidar-mount inverted --set 'cell.d_u=0.5'";
    t.rows.push_back(r);
  }
  return t;
}

}  // namespace

const PaperTable* paper_table(int number) {
  static const PaperTable tables[] = {table1(), table2(), table3(), table4(), table5()};
  if (number < 1 || number > kPaperTables) return nullptr;
  return &tables[number - 1];
}

}  // namespace irbl::simulator
