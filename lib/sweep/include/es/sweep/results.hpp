#pragma once
// Collecting a sweep: every run of the manifest with its record (or "missing"), written as
// results.csv in manifest order with fixed number formatting, so -j1, -j2, shards, GNU parallel and
// Slurm give byte-identical files apart from the last column, wall_s. Then each sequence's best
// run by the grid's metric as the paper's Table 2 (settings) and Table 1 (scores beside the paper).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "es/eval/tables.hpp"
#include "es/io/catalog.hpp"
#include "es/sweep/plan.hpp"
#include "es/sweep/run.hpp"
#include "es/sweep/table.hpp"

namespace es::sweep {

inline constexpr const char* kPositionMetric = "mean_position_error_pct";
inline constexpr const char* kYawMetric = "mean_yaw_error_deg_per_m";

struct Results {
  Plan plan;
  std::vector<RunRecord> records;         ///< one per plan run, same order; status "missing" if unfinished
  std::vector<std::string> metric_names;  ///< position, yaw, then every other metric by name
  std::size_t missing() const;
  std::size_t failed() const;
};

Results collect(const std::filesystem::path& sweep_dir, const Plan& plan);
/// Reads DIR/manifest.json and every run's record.
Results collect(const std::filesystem::path& sweep_dir);

/// sequence, swept keys..., draw, status, metrics..., reason, run_id, wall_s. A race's runs that
/// were never needed have status "eliminated" (their cell was dropped) or "skipped" (the race ended
/// before their draw); Results::missing() counts neither.
TextTable results_table(const Results& results);

/// Each sequence's best cell by `metric`: the lowest median over its draws (cells.hpp; the first
/// cell on ties), in the order sequences first appear; sequences with no successful run are absent.
struct BestRun {
  std::string sequence;
  std::size_t index;                 ///< into plan.runs / records: the cell's first draw
  std::vector<std::size_t> draws;    ///< the cell's runs, by draw
  std::vector<std::string> tied;     ///< the other cells of its best set, as "key=value, ..."
};
std::vector<BestRun> best_runs(const Results& results, const std::string& metric);

/// Table 2: the accumulator (and swept estimator) settings of each best cell; over several draws or
/// cells also the size of its best set and the cells tied with it.
TextTable settings_table(const Results& results, const std::vector<BestRun>& best);
/// Each best cell's mean position and yaw error (over draws: the median and the range), for Table 1
/// beside the paper's two columns (es::eval::table1_markdown / table1_csv mark the better value).
std::vector<eval::SequenceScore> best_scores(const Results& results, const std::vector<BestRun>& best);

/// Writes results.csv, cells.csv, best_table1.{md,csv} and best_table2.{md,csv} into the sweep directory.
void write_results(const std::filesystem::path& sweep_dir, const Results& results, const io::Catalog& catalog);

}  // namespace es::sweep
