#pragma once
// The settings and published values of the paper's tables (000_2232e17caafd70b0.txt: section V's
// Tables I-IV, and section VI's field experiments, Table V, flown in simulation), so every
// reproduced cell is printed beside the paper's.
#include <limits>
#include <string>
#include <vector>

namespace irbl::simulator {

struct PaperRow {
  std::string method;     ///< "irbl" or "rbl"
  std::string fov;        ///< preset name: lim, half, full, 2d
  double delta = 0.2;
  double tau = 0.0;       ///< target traversability (NaN: the scenario has no obstacles)
  // Published values (NaN where the paper prints "-").
  double l = 0, t = 0, v_mean = 0, d_min = 0;  ///< d_min: d^o_min for Table I, robot d_min otherwise
  std::string sr;         ///< Table I only: "acc|goal|safety"
  // Table V (field experiments) only: the row's own team and mission, and v_max.
  int robots = 0;         ///< 0: the table's
  double path_length = std::numeric_limits<double>::quiet_NaN();  ///< start-to-goal (m); NaN: default
  std::string run_options;  ///< extra `irbl-sim run` options (sensor mount, --set of the platform)
  double v_max = std::numeric_limits<double>::quiet_NaN();  ///< published mean of the UAVs' v_max
  std::string label;      ///< scenario name printed in the table
};

struct PaperTable {
  int number = 1;
  std::string scenario;   ///< single, crossing, crossing-obstacles, forest
  int robots = 1;
  std::string title;
  std::vector<PaperRow> rows;
};

inline constexpr int kPaperTables = 5;

/// Robots of a row's runs: the row's own team (Table V) or the table's.
inline int row_robots(const PaperTable& t, const PaperRow& r) { return r.robots > 0 ? r.robots : t.robots; }

/// Tables 1..kPaperTables; nullptr for other numbers.
const PaperTable* paper_table(int number);

}  // namespace irbl::simulator
