#pragma once
// `irbl-sim table`: runs the paper's setting for one table as independent `irbl-sim run`
// processes (one per cell and repeat, each with its own seed), then writes tableK.md / tableK.csv
// with our values beside the paper's.
#include <string>

namespace irbl::simulator {

struct TableArgs {
  int paper = 1;
  int repeats = 1;
  int jobs = 2;
  std::string out = "build/tables";
  double max_time = 150.0;
  bool list = false;
  bool perfect_sensing = false;
  std::string lidar_mount = "upright";  ///< passed to every run (--lidar-mount)
  bool sensor_band = true;              ///< false: every run gets --no-sensor-band (ablation)
  std::string self;  ///< path of this executable (argv[0])
};

int run_table(const TableArgs& args);
/// A small text table of one metrics.json (for `irbl-sim demo`).
std::string summary_table_from_metrics(const std::string& metrics_json);

}  // namespace irbl::simulator
