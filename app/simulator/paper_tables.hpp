#pragma once
// The settings and published values of the paper's section V tables (000_2232e17caafd70b0.txt,
// Tables I-IV), so every reproduced cell is printed beside the paper's.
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
};

struct PaperTable {
  int number = 1;
  std::string scenario;   ///< single, crossing, crossing-obstacles, forest
  int robots = 1;
  std::string title;
  std::vector<PaperRow> rows;
};

/// Tables 1..4; nullptr for other numbers.
const PaperTable* paper_table(int number);

}  // namespace irbl::simulator
