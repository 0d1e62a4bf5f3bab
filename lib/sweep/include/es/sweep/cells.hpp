#pragma once
// A sweep over draws, cell by cell: each (sequence, cell)'s draws, the median of the grid's metric
// and of yaw with their bootstrap intervals, and the best set (statistics.hpp). Written as
// cells.csv.
//
// Racing (grid `race: true | pooled`, F-Race, Birattari et al. 2002): the draws are run in rounds.
// Round 1 is draws 0-2 of every cell; then, after each round, the cells significantly worse than
// the best on their common draws (the best-set test) are dropped, and every surviving cell runs
// the next draw, until one survives or all the grid's draws are run. Per sequence by default, as
// the paper's Table 2 is; pooled chooses one setting for all sequences, with (sequence, draw) as
// the blocks. The race has no state of its own: which runs a round needs is a pure function of
// the finished runs' records, so a killed race continues where it stopped, and every shard of a
// round (es-sweep run DIR --shard K/N, GNU parallel, Slurm) sees the same round.
#include <optional>
#include <string>
#include <vector>

#include "es/sweep/results.hpp"
#include "es/sweep/statistics.hpp"

namespace es::sweep {

struct CellSummary {
  std::string sequence;
  std::size_t cell = 0;  ///< RunSpec::cell
  std::vector<std::pair<std::string, std::string>> swept;
  std::vector<std::size_t> runs;  ///< plan indices of its draws, by draw
  std::size_t draws = 0;          ///< draws finished (ok or failed)
  /// Per metric (the grid's, then yaw): median and interval over the draws run, a failure +inf.
  double metric_median = 0;
  Interval metric_ci;
  double yaw_median = 0;
  Interval yaw_ci;
  std::vector<double> metric_values;  ///< the finished draws' values (failures left out), by draw
  bool in_best_set = false;
  bool best = false;
  std::optional<std::size_t> eliminated_after;  ///< racing: the draws after which it was dropped
};

struct SweepAnalysis {
  std::vector<CellSummary> cells;  ///< sequence by sequence, cell by cell
  /// The runs still to run: every unfinished run without a race; a race's current round.
  std::vector<std::size_t> pending;
  bool race_finished = false;      ///< a race with no round left
  std::size_t runs_finished = 0;  ///< finished runs in the sweep directory
  /// The finished runs the analysis stands on: a race's cells' draws up to their drop (or the
  /// race's end); runs_finished without racing.
  std::size_t runs_used = 0;
  std::size_t runs_planned = 0;    ///< the full grid: sequences x cells x draws
  /// Each sequence's best cell, into `cells`, in sequence order (absent when no draw finished).
  std::vector<std::size_t> best;
};

/// The analysis of `results` by the plan's metric (a race replayed from its records). Without
/// `intervals` the bootstrap intervals are left at 0 (what planning a round needs is cheaper).
SweepAnalysis analyze(const Results& results, double alpha = 0.05, bool intervals = true);

/// cells.csv: sequence, axis values, draws, metric_median, metric_ci_low, metric_ci_high,
/// yaw_median, yaw_ci_low, yaw_ci_high, in_best_set, best, eliminated_after.
TextTable cells_table(const Results& results, const SweepAnalysis& analysis);

/// "k=v, k=v" of a cell's swept values ("(one cell)" without axes).
std::string cell_label(const CellSummary& cell);

}  // namespace es::sweep
