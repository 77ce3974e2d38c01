#pragma once
// `irbl-sim ablate`: one change judged on many seeds, never on one run. The rows of the chosen
// paper tables are flown twice on the same seeds and worlds, once as the base (`--base-set`, by
// default the defaults) and once with the change (`--set`), and each row gets the paired
// difference (change - base) of t, v_mean, l, SR goal and d_min with a bootstrap 95 % interval
// (sim/paired_difference.hpp), and both configurations' contact runs. DIR/ablation.md and .csv.
#include <string>
#include <vector>

#include "table_runner.hpp"

namespace irbl::simulator {

struct AblationArgs {
  TableArgs table;                     ///< tables, repeats, jobs, out, sensing options (no sets)
  std::vector<std::string> change;     ///< KEY=VALUE of the variant
  std::vector<std::string> base;       ///< KEY=VALUE of the base (empty: the defaults)
  bool all_methods = false;            ///< false: iRBL rows only (the baseline's rows run only when asked)
  /// Runs whose directory already holds metrics.json are not flown again, and the world cache is
  /// kept: an interrupted ablation continues (same binary and settings: the caller's promise).
  bool resume = false;
};

int run_ablation(const AblationArgs& args);

}  // namespace irbl::simulator
