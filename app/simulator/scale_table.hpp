#pragma once
// `irbl-sim table --scale`: the scale sweep. N x FoV x delta x seeds runs of a scale scenario
// (swarm by default; world_generators.hpp) as independent `irbl-sim run` processes in the table
// runner's pool, then DIR/scale.md and DIR/scale.csv: one row per (N, FoV, delta), the runs of its
// seeds aggregated by sim::aggregate_runs (means of the defined per-run values, SR averaged,
// contacts and overflows summed).
#include <limits>
#include <string>
#include <vector>

#include "table_runner.hpp"

namespace irbl::simulator {

struct ScaleArgs {
  std::string scenario = "swarm";  ///< swarm | swarm-forest | swap | swap-forest
  std::vector<int> robots{10, 20, 30, 50};
  std::vector<std::string> fovs{"full", "half"};
  std::vector<double> deltas{0.2, 0.3};
  std::vector<int> seeds{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  /// Simulated time limit per run (s); NaN: scale_time_limit of the row.
  double max_time = std::numeric_limits<double>::quiet_NaN();
  bool collect = false;  ///< only write the table from the runs already in DIR/runs
};

/// The default time limit of an N-robot run of `scenario`: 60 s plus the longest start-goal
/// distance of the layout at 1 m/s (swarm: the diameter; swap: the grid's diagonal), at least the
/// paper tables' 150 s. A crossing at N = 10 takes 20-40 s for 34 m; the 50-robot swarm flies 170 m.
double scale_time_limit(const std::string& scenario, int robots);

/// The run directory of one cell and seed, under DIR/runs.
std::string scale_run_dir(const std::string& out, const std::string& scenario, int robots, const std::string& fov,
                          double delta, int seed);

/// Runs the sweep (or prints its commands with args.list, or only writes the table with
/// scale.collect) and writes DIR/scale.md and .csv. Non-zero when a run failed.
int run_scale_table(const TableArgs& args, const ScaleArgs& scale);

}  // namespace irbl::simulator
