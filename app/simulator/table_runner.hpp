#pragma once
// `irbl-sim table`: runs the paper's setting for one or more tables as independent `irbl-sim run`
// processes (one per cell and repeat, each with its own seed), then writes tableK.md / tableK.csv
// with our values beside the paper's.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace irbl::simulator {

struct PaperTable;
struct PaperRow;

struct TableArgs {
  std::vector<int> papers{1};  ///< tables to run (parse_table_list), all in one pool of jobs
  int repeats = 1;
  int jobs = 2;
  std::string out = "build/tables";
  double max_time = 150.0;
  bool list = false;
  /// Runs whose directory already holds metrics.json are not flown again and the world cache is
  /// kept: an interrupted table continues (same binary and settings: the caller's promise).
  bool resume = false;
  bool perfect_sensing = false;
  std::string lidar_mount = "upright";  ///< passed to every run (--lidar-mount)
  bool sensor_band = true;              ///< false: every run gets --no-sensor-band (ablation)
  std::string self;  ///< path of this executable (argv[0])
  /// "KEY=VALUE" pipeline parameters passed to every run (--set).
  std::vector<std::string> sets;
  /// Where runs share their generated worlds ("": OUT/runs/worlds).
  std::string world_cache;
  /// Also write the tables (.md, .csv) here, e.g. docs/results ("": only into OUT).
  std::string results;
};

/// The `irbl-sim run` command of repeat k (seed k + 1) of `row` in `table`, writing to `dir`.
std::string paper_run_command(const TableArgs& a, const PaperTable& table, const PaperRow& row, int k,
                              const std::string& dir);
/// The `--set KEY=VALUE ...` and `--world-cache` tail of a run command for these args.
std::string run_command_tail(const TableArgs& a);
/// Writes a report's .md and .csv as a.results/STEM.{md,csv} too (nothing when a.results is "").
void publish_report(const TableArgs& a, const std::string& stem, const std::string& md, const std::string& csv);
/// " Settings: K=V, K=V." for a report's header, or "" when the runs use the defaults.
std::string settings_sentence(const std::vector<std::string>& sets);

/// Parses "K", "K..L" or "K,L,..." of integers in [lo, hi], each at most once, in the given order
/// (no leading zeros). On failure returns false and says why in *err (out untouched).
bool parse_int_list(const std::string& text, int lo, int hi, std::vector<int>* out, std::string* err);
/// Parses `--paper`: parse_int_list with table numbers 1..4.
bool parse_table_list(const std::string& text, std::vector<int>* out, std::string* err);

/// Relative CPU cost of one run of `row` in `table`, for ordering the pool: robots x a per-robot
/// weight of the scenario x the simulated time the row tends to need (larger delta and the RBL-2D
/// baseline's deadlocks run longer, up to max_time). Only the order matters.
double estimated_run_cost(const PaperTable& table, const PaperRow& row, double max_time);

/// The order a pool of workers should start jobs in: costs descending, equal costs in input order
/// (Graham's longest-processing-time-first list scheduling: on m workers its makespan is at most
/// 4/3 - 1/(3m) times the optimum, so a long run never starts last and runs alone).
std::vector<std::size_t> longest_first(std::span<const double> costs);

/// One `irbl-sim run` of a pool: its shell command, its run directory (stderr goes to DIR.log) and
/// the label of its progress line.
struct PoolJob {
  std::string cmd, dir, label;
};
/// --resume: drops the jobs whose directory already holds metrics.json, with their costs, and
/// returns the original index of each job kept.
std::vector<std::size_t> drop_finished_runs(std::vector<PoolJob>& jobs, std::vector<double>& costs);
/// Runs the jobs on `workers` threads, longest first by `costs` (longest_first); returns, per job,
/// whether it failed (non-zero exit).
std::vector<char> run_pool(std::span<const PoolJob> jobs, std::span<const double> costs, int workers);

/// Runs every table of args.papers through one pool of args.jobs workers, longest runs first, then
/// writes each DIR/tableK.md and .csv. `--list` prints the run commands instead, table by table.
int run_table(const TableArgs& args);
/// A small text table of one metrics.json (for `irbl-sim demo`).
std::string summary_table_from_metrics(const std::string& metrics_json);

}  // namespace irbl::simulator
